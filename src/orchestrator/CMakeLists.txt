# Runs the system's processes (ius-sim, ius-control) as a session: spawn, talk, collect figures.
# Used by the multi-process integration test and ius-demo; the binaries' paths come from them.
ius_add_library(ius_orchestrator
  SOURCES process.cpp command_client.cpp figures.cpp scratch_space.cpp sim_session.cpp
          hold_contact_run.cpp sim_gate.cpp
  PUBLIC_LIBS ius_can ius_ipc)
add_subdirectory(run)
