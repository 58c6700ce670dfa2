ius_add_test(test_board SOURCES test_board.cpp test_board_against_urdf.cpp LIBS ius_board yaml-cpp)
# The start-up checks of every process (issue 10 item 18): board, model, bus load, rt_cpu, RT.
ius_add_test(test_startup_checks SOURCES test_startup_checks.cpp LIBS ius_startup_checks)
