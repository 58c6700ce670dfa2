ius_add_test(test_camera_sources SOURCES test_camera_sources.cpp LIBS ius_camera)
ius_add_test(test_camera_v4l2 SOURCES test_v4l2.cpp LIBS ius_camera)
