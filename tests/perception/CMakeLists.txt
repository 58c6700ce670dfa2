ius_add_test(test_perception_scene SOURCES test_scene_render.cpp LIBS ius_perception)
ius_add_test(test_perception_localise SOURCES test_localise.cpp LIBS ius_perception)
ius_add_test(test_perception_fusion SOURCES test_fusion.cpp LIBS ius_perception)
ius_add_test(test_perception_views SOURCES test_views.cpp LIBS ius_perception_views ius_board)
ius_add_test(test_perception_hand_eye SOURCES test_hand_eye.cpp LIBS ius_perception_calib ius_board)
ius_add_test(test_perception_pipeline SOURCES test_pipeline.cpp LIBS ius_perception_pipeline ius_ipc)
ius_add_test(test_perception_marching_cubes SOURCES test_marching_cubes.cpp LIBS ius_perception)
ius_add_test(test_perception_markers SOURCES test_markers.cpp LIBS ius_perception ius_board)
ius_add_test(test_perception_sparse_fusion SOURCES test_sparse_fusion.cpp LIBS ius_perception)
ius_add_test(test_perception_pipeline_default SOURCES test_pipeline_default.cpp
             LIBS ius_perception_pipeline LABELS integration)

# The live scan through ius-control (pose lookup, move timing, the process test).
add_subdirectory(live)
