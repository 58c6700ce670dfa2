# Ultrasound (issue 12): the phantom's ground truth, the B-mode simulator, confidence, the frame
# grabber and image-guided contact; the recording and compounding tests have their own folders.
# IUS_BINARY_DIR: where the tests write the pictures (build/ultrasound_images/*.png).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
function(ius_us_test name)
  ius_add_test(${name} ${ARGN})
  target_compile_definitions(${name} PRIVATE IUS_BINARY_DIR="${CMAKE_BINARY_DIR}")
endfunction()

ius_us_test(test_us_phantom SOURCES test_phantom.cpp LIBS ius_us_phantom)
ius_us_test(test_us_bmode SOURCES test_bmode.cpp LIBS ius_ultrasound_sim ${OpenCV_LIBS})
ius_us_test(test_us_grabber SOURCES test_grabber.cpp
            LIBS ius_us_grabber ius_ultrasound_sim ${OpenCV_LIBS})
ius_us_test(test_us_confidence SOURCES test_confidence.cpp LIBS ius_us_confidence ius_ultrasound_sim)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/recording/CMakeLists.txt)
  add_subdirectory(recording)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/compounding/CMakeLists.txt)
  add_subdirectory(compounding)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/contact/CMakeLists.txt)
  add_subdirectory(contact)
endif()
# The raster sweep over the dome scored against the phantom (tools/bench/ultrasound/accuracy_bench.cpp).
ius_us_test(test_us_dome_sweep_accuracy SOURCES accuracy/test_dome_sweep_accuracy.cpp
            LIBS ius_ultrasound_sim ius_us_compounding LABELS integration)
