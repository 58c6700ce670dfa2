# Camera sources: V4L2 pixel-format codecs and the recorded-sequence (TUM layout) source.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
ius_add_library(ius_camera
  SOURCES frame_codecs.cpp recorded_sequence.cpp
  PUBLIC_LIBS ius_perception ${OpenCV_LIBS})
