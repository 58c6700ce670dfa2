# OpenIGTLink streaming to 3D Slicer (Debian: libopenigtlink-dev). OpenIGTLink stays private:
# users of ius_igtl see Eigen and OpenCV's core only.
find_package(OpenIGTLink REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(Threads REQUIRED)
# The Debian config sets include dirs and a bare library name, no imported target.
add_library(ius_openigtlink INTERFACE)
target_include_directories(ius_openigtlink SYSTEM INTERFACE ${OpenIGTLink_INCLUDE_DIRS})
target_link_directories(ius_openigtlink INTERFACE ${OpenIGTLink_LIBRARY_DIRS})
target_link_libraries(ius_openigtlink INTERFACE ${OpenIGTLink_LIBRARIES})

ius_add_library(ius_igtl
  SOURCES igtl_messages.cpp igtl_server.cpp
  PUBLIC_LIBS Eigen3::Eigen opencv_core
  PRIVATE_LIBS ius_openigtlink Threads::Threads)
target_include_directories(ius_igtl SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
