# The simulator: the MuJoCo plant and the lockstep loop that closes it with a controller.
foreach(part plant lockstep bus_sim procedure)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
