# ius-handeye: hand-eye calibration of the flange camera, printing the board.yaml camera frame.
add_executable(ius-handeye handeye_main.cpp)
target_link_libraries(ius-handeye PRIVATE ius_perception_calib ius_camera ius_board)
install(TARGETS ius-handeye RUNTIME DESTINATION bin COMPONENT runtime)

# ius-perception: the perception process (sim scan to mesh, PLY, shared-memory mesh channel).
add_executable(ius-perception ius_perception_main.cpp)
target_link_libraries(ius-perception PRIVATE ius_perception_pipeline ius_ipc ius_board ius_geometry)
