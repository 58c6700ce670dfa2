# ius-handeye: hand-eye calibration of the flange camera, printing the board.yaml camera frame.
add_executable(ius-handeye handeye_main.cpp)
target_link_libraries(ius-handeye PRIVATE ius_perception_calib ius_camera ius_board)
install(TARGETS ius-handeye RUNTIME DESTINATION bin COMPONENT runtime)

