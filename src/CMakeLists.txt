# Each part of the system is a folder; each module in it is a library the processes and tests link.
# A module is added when its folder has a CMakeLists.txt, so parts can land independently.
set(IUS_MODULES
    common
    board
    geometry
    control/model
    control/surface
    control/controller
    control/safety
    control/runtime
    control/core
    control/scan_plan
    drivers/can
    drivers/canopen
    drivers/ft
    drivers/emulators
    drivers/camera
    ipc
    sim
    perception
    ultrasound
    apps
    orchestrator
    harness)
foreach(module ${IUS_MODULES})
  if(IUS_ONLY AND NOT module IN_LIST IUS_ONLY)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
