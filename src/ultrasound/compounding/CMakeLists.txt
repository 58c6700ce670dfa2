# 3D compounding of tracked sweeps (PLUS-style splatting, hole filling), volume files, and the
# inclusion scores against a ground truth.
ius_add_library(ius_us_compounding
  SOURCES volume_grid.cpp volume_compounder.cpp volume_file.cpp inclusion_metrics.cpp
  PUBLIC_LIBS Eigen3::Eigen)
# The splatting loop is the hot path (us_compound_frames_per_s): -O3 for its fixed loops.
set_source_files_properties(volume_compounder.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CONFIG:Release>:-O3>")
