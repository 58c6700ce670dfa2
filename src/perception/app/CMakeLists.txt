# ius-handeye: hand-eye calibration of the flange camera, printing the board.yaml camera frame.
# A commissioning tool (OpenCV contrib's ArUco): it ships in the -tools package.
add_executable(ius-handeye handeye_main.cpp)
target_link_libraries(ius-handeye PRIVATE ius_perception_calib ius_camera ius_board ius_common)
install(TARGETS ius-handeye RUNTIME DESTINATION bin COMPONENT tools)

# ius-perception: the perception process (sim scan or, with --control-socket, the live scan
# through ius-control; mesh to PLY and the shared-memory mesh channel).
add_executable(ius-perception ius_perception_main.cpp)
target_link_libraries(ius-perception PRIVATE ius_perception_pipeline ius_perception_live ius_ipc
                                             ius_board ius_geometry ius_common ius_startup_checks)
