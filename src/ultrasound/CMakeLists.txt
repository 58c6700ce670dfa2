# Ultrasound (issue 12). One library per concept:
#   ius_us_phantom      the board's phantom as ground-truth geometry (phantom/)
#   ius_ultrasound_sim  the convolution B-mode simulator (bmode/)
#   ius_us_confidence   Karamalis confidence maps and the scan-line measure (confidence/)
#   ius_us_grabber      a real machine's video output through V4L2 (grabber/)
#   ius_us_contact      image-guided contact: the per-image step function (contact/)
# The shared image type (us_frame.hpp) is header-only: ius_us_frame.
add_library(ius_us_frame INTERFACE)
target_include_directories(ius_us_frame INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ius_us_frame INTERFACE Eigen3::Eigen)

ius_add_library(ius_us_phantom
  SOURCES phantom/phantom.cpp phantom/probe_placement.cpp
  PUBLIC_LIBS ius_board ius_geometry)

ius_add_library(ius_ultrasound_sim
  SOURCES bmode/bmode_simulator.cpp bmode/coupled_crop.cpp bmode/simulated_sweep.cpp
  PUBLIC_LIBS ius_us_phantom ius_us_frame)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/confidence/confidence_map.cpp)
  ius_add_library(ius_us_confidence
    SOURCES confidence/confidence_map.cpp confidence/scan_line_measure.cpp
    PUBLIC_LIBS ius_us_frame ius_board)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/grabber/us_grabber.cpp)
  ius_add_library(ius_us_grabber
    SOURCES grabber/us_grabber.cpp
    PUBLIC_LIBS ius_us_frame ius_camera ius_board)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/contact/image_guided_contact.cpp)
  ius_add_library(ius_us_contact
    SOURCES contact/image_guided_contact.cpp contact/contact_measure.cpp
    PUBLIC_LIBS ius_board ius_us_confidence)
endif()

# The other parts of the module (tracked recording, 3D compounding) build with their own lists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/recording/CMakeLists.txt)
  add_subdirectory(recording)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/compounding/CMakeLists.txt)
  add_subdirectory(compounding)
endif()
