# Camera sources: V4L2 capture (D435 colour YUYV/MJPG and depth Z16 without librealsense), the
# pixel-format codecs and negotiation, and the recorded-sequence (TUM layout) source.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
ius_add_library(ius_camera
  SOURCES frame_codecs.cpp recorded_sequence.cpp v4l2_format.cpp v4l2_capture.cpp
  PUBLIC_LIBS ius_perception ${OpenCV_LIBS})
