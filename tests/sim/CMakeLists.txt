ius_add_test(test_sim_plant
  SOURCES test_plant_dynamics.cpp test_plant_behaviour.cpp test_friction.cpp test_contact.cpp
          test_lockstep_loop.cpp
  LIBS ius_lockstep ius_plant ius_model ius_board
  LABELS sim)

# Issue 10 items 11 and 12: the two sides losing each other (the controller's cycle trigger
# against a stopped simulator; a drive emulator whose master stopped).
ius_add_test(test_sim_master_loss
  SOURCES test_shared_clock_trigger.cpp test_drive_master_loss.cpp
  LIBS ius_control_app ius_device_emulators ius_can
  LABELS sim)

# Issue 14 item 2: the closed loop on the real cortex cap (data/cortex, shipped in the repo; the
# test skips with a message when the folder is missing).
ius_add_test(test_cortex_closed_loop
  SOURCES test_cortex_closed_loop.cpp
  LIBS ius_procedure ius_geometry
  LABELS integration)
target_compile_definitions(test_cortex_closed_loop PRIVATE
                           IUS_CORTEX_DATA_DIR="${CMAKE_SOURCE_DIR}/data/cortex")

# Issue 13 item 5 (ius-sim's speed): MeshTissue's per-sample warm start changes no contact.
ius_add_test(test_mesh_tissue_warm_start
  SOURCES test_mesh_tissue_warm_start.cpp
  LIBS ius_bus_sim ius_plant ius_board
  LABELS sim)
