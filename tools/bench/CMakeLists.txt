# One bench executable; each area adds its cases from tools/bench/<area>/CMakeLists.txt with
#   target_sources(ius-bench PRIVATE ...) and target_link_libraries(ius-bench PRIVATE ...).
add_executable(ius-bench bench_main.cpp bench_registry.cpp bench_selection.cpp)
target_include_directories(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ius-bench PRIVATE ius_board ius_alloc_counter)
foreach(area model surface peers controller can perception runtime ultrasound lockstep)
  if(IUS_ONLY_TESTS AND NOT area IN_LIST IUS_ONLY_TESTS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
