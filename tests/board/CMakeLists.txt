ius_add_test(test_board SOURCES test_board.cpp LIBS ius_board yaml-cpp)
