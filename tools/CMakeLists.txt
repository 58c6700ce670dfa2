# Checks CI runs as ctest entries (cheap, no build of their own; issue 10 item 25): no Catch2
# test case name contains ';', and a discovered entry that matches no test case fails.
add_test(NAME ius_check_test_names
         COMMAND ${CMAKE_COMMAND} -DTESTS_DIR=${PROJECT_SOURCE_DIR}/tests
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/ci/check_test_names.cmake)
add_test(NAME ius_check_catch_entries
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/ci/check_catch_entries.cmake)
set_tests_properties(ius_check_test_names ius_check_catch_entries PROPERTIES LABELS "ci")

# Each main's command line (issue 10 item 24): --help exits 0, an unknown option or a value that
# does not parse exits 2. Arguments after the binary: argument lists (':'-separated) that must
# exit 2.
function(ius_add_cli_check target)
  if(TARGET ${target})
    add_test(NAME ius_cli_${target}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ci/check_cli.sh $<TARGET_FILE:${target}> ${ARGN})
    set_tests_properties(ius_cli_${target} PROPERTIES LABELS "ci")
  endif()
endfunction()
ius_add_cli_check(ius-mesh-load --scale:abc --duration:x)
ius_add_cli_check(ius run:--views:abc run:--phase:bogus run:--overlap:2 run:--region)
ius_add_cli_check(ius-perception --views:abc --voxel-mm:1mm --budget:-5 --board)
ius_add_cli_check(ius-handeye --poses:abc --seed:x --method:bogus --grid:5by4
                  --mount-error:1,2,3)

# The sanitizer build exists to run the tests; benches and the demo are measured in Release only.
option(IUS_BUILD_TOOLS "Build ius-bench and ius-demo" ON)
if(NOT IUS_BUILD_TOOLS)
  return()
endif()
foreach(dir bench demo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(harness)
add_subdirectory(report)  # ius-report (python3-matplotlib) and its test, Release pass only
# ius-bench's main parses its arguments with ius::cli and finds its default board through
# common/board_path.hpp.
if(TARGET ius-bench)
  target_link_libraries(ius-bench PRIVATE ius_common)
endif()
ius_add_cli_check(ius-bench --only --board:a:b --only:no_such_bench --only:control_step,no_such_bench)
ius_add_cli_check(ius-demo --depth-mm:abc --depth-mm:50 --bin-dir)
