# libFuzzer targets (issue 11 item 5): built only with -DIUS_FUZZ=ON and clang (`make fuzz`), never
# in the default build. The libraries get -fsanitize=fuzzer-no-link,address,undefined from the top
# level; each target here links libFuzzer's main. tools/fuzz/run-fuzzers runs them on
# tests/fuzz/corpus/<target>.
set(IUS_FUZZ_TARGETS "")
function(ius_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(target ius-fuzz-${name})
  add_executable(${target} ${name}_fuzz.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE IUS_BOARDS_DIR="${IUS_BOARDS_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(IUS_FUZZ_TARGETS ${IUS_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

ius_add_fuzzer(command_parser LIBS ius_runtime ius_board)
ius_add_fuzzer(board_yaml LIBS ius_board)
ius_add_fuzzer(urdf_model LIBS ius_model ius_board)
ius_add_fuzzer(mesh_channel LIBS ius_ipc ius_geometry)
ius_add_fuzzer(ply_reader LIBS ius_geometry)
ius_add_fuzzer(canopen_frames LIBS ius_canopen)
ius_add_fuzzer(canopen_master LIBS ius_canopen ius_device_emulators)
ius_add_fuzzer(ft_frames LIBS ius_ft ius_board)
ius_add_fuzzer(candump_line LIBS ius_can)
add_custom_target(ius_fuzz_targets DEPENDS ${IUS_FUZZ_TARGETS})
