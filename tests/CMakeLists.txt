add_subdirectory(support)
# Test folders mirror src/; each is added when it has a CMakeLists.txt.
set(IUS_TEST_DIRS board geometry model surface controller control/scan_plan safety runtime can canopen ft camera ipc sim perception ultrasound
                  apps integration harness regression)
foreach(dir ${IUS_TEST_DIRS})
  if(IUS_ONLY_TESTS AND NOT dir IN_LIST IUS_ONLY_TESTS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
