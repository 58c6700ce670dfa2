# Helpers shared by every module's CMakeLists.txt.

# ius_add_library(<name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A static library whose headers are included as "<area>/<module>/<file>.hpp" relative to src/.
function(ius_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
endfunction()

# ius_add_test(<name> SOURCES ... LIBS ... [LABELS ...])
# A Catch2 v2 test executable; each TEST_CASE becomes one ctest test. `--warn NoTests` makes an
# entry whose name matches no test case fail (exit 2) instead of passing with nothing run, e.g.
# a name that discovery split at a ';' (tools/ci/check_catch_entries.cmake checks both).
function(ius_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ius_test_support ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE IUS_BOARDS_DIR="${IUS_BOARDS_DIR}"
                                             IUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Sources of the RT control step (FK, dynamics, surface query, law, safety monitor): -O3 in
# Release, where unrolling and vectorising their fixed-size loops cut control_step by ~10% on
# these machines (still no -march: the binary runs on any x86-64). GCC 12 at -O3 reports a false
# -Wrestrict inside std::string (GCC bug 105329), so that warning is off for them. Call it in the
# directory that adds the sources (source properties are per directory).
function(ius_rt_hot_path)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS
    "$<$<CONFIG:Release>:-O3>;$<$<CONFIG:Release>:-Wno-restrict>")
endfunction()
