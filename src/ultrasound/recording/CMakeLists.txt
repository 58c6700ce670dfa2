# Tracked recording: frame poses from the robot's FK (interpolated to the frame's time), and
# PLUS / 3D Slicer sequence files (.mha).
ius_add_library(ius_us_recording
  SOURCES pose_track.cpp probe_calibration.cpp fk_probe_pose.cpp tracked_recorder.cpp
          sequence_file.cpp
  PUBLIC_LIBS Eigen3::Eigen ius_model ius_board)
