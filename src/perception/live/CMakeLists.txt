# Live perception: the procedure on a live arm through ius-control (moves on its command socket,
# frame poses from its robot-state channel), with simulated or V4L2 frames.
ius_add_library(ius_perception_live
  SOURCES state_history.cpp robot_link.cpp arm_motion.cpp sim_frame_capture.cpp
          v4l2_frame_capture.cpp live_scan.cpp live_outputs.cpp gated_robot_link.cpp
  PUBLIC_LIBS ius_perception_pipeline ius_perception_views ius_board ius_ipc ius_orchestrator ius_camera
              ius_move_timing)
