ius_add_test(test_mesh_distance SOURCES test_mesh_distance.cpp LIBS ius_control_app ius_surface ius_geometry)
ius_add_test(test_telemetry_writer SOURCES test_telemetry_writer.cpp LIBS ius_control_app)
ius_add_test(test_mesh_ingest SOURCES test_mesh_ingest.cpp test_surface_swap.cpp
             LIBS ius_control_app ius_surface ius_geometry ius_ipc ius_board)
if(TARGET ius_bus_sim)  # the dome exactly as ius-sim builds it
  target_link_libraries(test_mesh_ingest PRIVATE ius_bus_sim)
  target_compile_definitions(test_mesh_ingest PRIVATE IUS_HAVE_BUS_SIM)
endif()
# The real cortex meshes ship in data/cortex (see their README); the tests that read them are
# built only when present.
set(IUS_CORTEX_DATA_DIR "${CMAKE_SOURCE_DIR}/data/cortex" CACHE PATH "Directory of cortex_cap.ply and cortex_hemisphere.ply")
if(EXISTS "${IUS_CORTEX_DATA_DIR}/cortex_cap.ply")
  target_compile_definitions(test_mesh_ingest PRIVATE IUS_CORTEX_DATA_DIR="${IUS_CORTEX_DATA_DIR}")
endif()
if(TARGET ius-control)
  ius_add_test(test_mesh_ingest_process SOURCES test_mesh_ingest_process.cpp
               LIBS ius_orchestrator ius_ipc ius_geometry LABELS multiprocess)
  target_compile_definitions(test_mesh_ingest_process PRIVATE IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_mesh_ingest_process ius-control)
endif()

# Issue 13 item 5: the lockstep trigger's futex wait on a syscall-guarded thread (its own
# executable: the guarded thread is parked until the exit).
ius_add_test(test_shared_clock_trigger_futex SOURCES test_shared_clock_trigger_futex.cpp
             LIBS ius_control_app ius_can ius_syscall_guard)
