# Perception: simulated RGB-D scene, ArUco plane localisation, TSDF fusion to a mesh, view planning.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(Threads REQUIRED)

ius_add_library(ius_perception
  SOURCES core/camera_intrinsics.cpp core/aruco_dictionary.cpp
          scene/triangle_bvh.cpp scene/sim_scene.cpp scene/rgbd_renderer.cpp
          localise/plane_fit.cpp localise/marker_detector.cpp localise/marker_plane.cpp
          fusion/tsdf_volume.cpp fusion/marching_cubes.cpp fusion/mesh_cleaning.cpp
          fusion/mesh_error.cpp fusion/fusion_roi.cpp fusion/coloured_mesh.cpp scene/sim_work_cell.cpp
          calib/aruco_grid_board.cpp calib/hand_eye.cpp
  PUBLIC_LIBS ius_geometry ius_camera_frame Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads)
target_include_directories(ius_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# View planning needs the robot model.
ius_add_library(ius_perception_views
  SOURCES views/view_planner.cpp
  PUBLIC_LIBS ius_perception ius_model)

# Hand-eye capture on the sim work cell (IK on the robot model, rendering, board pose).
ius_add_library(ius_perception_calib
  SOURCES calib/sim_hand_eye.cpp
  PUBLIC_LIBS ius_perception_views ius_board)

# The sim scan procedure ius-perception runs: survey, localise, plan, capture, fuse, clean.
ius_add_library(ius_perception_pipeline
  SOURCES pipeline/sim_scan.cpp pipeline/scan_setup.cpp
  PUBLIC_LIBS ius_perception_views ius_board)

# The procedure on a live arm through ius-control (ius-perception --control-socket).
add_subdirectory(live)

# The process mains (thin wrappers over the libraries).
add_subdirectory(app)
