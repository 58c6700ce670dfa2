# Camera sources: V4L2 capture (D435 colour YUYV/MJPG and depth Z16 without librealsense), the
# pixel-format codecs and negotiation, and the recorded-sequence (TUM layout) source.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# The sensors' frame type (header only): perception links it, the drivers never link perception.
add_library(ius_camera_frame INTERFACE)
target_include_directories(ius_camera_frame INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(ius_camera_frame SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ius_camera_frame INTERFACE Eigen3::Eigen opencv_core)

ius_add_library(ius_camera
  SOURCES frame_codecs.cpp recorded_sequence.cpp v4l2_format.cpp v4l2_capture.cpp
  PUBLIC_LIBS ius_camera_frame ${OpenCV_LIBS})
