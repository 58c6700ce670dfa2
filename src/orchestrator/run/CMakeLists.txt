# `ius run`'s procedure: phases over ius-sim, ius-control and ius-perception, the ultrasound
# acquisition on the simulated board, the figures against the ground truth, the run folder.
find_package(nlohmann_json REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
ius_add_library(ius_run_procedure
  SOURCES procedure.cpp control_link.cpp phase_progress.cpp run_record.cpp scan_truth.cpp
          telemetry_table.cpp us_acquisition.cpp
  PUBLIC_LIBS ius_orchestrator ius_board ius_us_phantom ius_ultrasound_sim ius_us_compounding
              ius_us_recording ius_us_contact ius_scan_plan ius_igtl ius_geometry ius_ipc ius_model
              ius_bus_sim ius_move_timing
  PRIVATE_LIBS nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(ius_run_procedure SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
