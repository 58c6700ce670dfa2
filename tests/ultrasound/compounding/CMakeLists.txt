# 3D compounding: geometry against hand-computed voxels, accuracy on a synthetic tracked sweep
# (synthetic_sweep.hpp), and ITK (Debian libinsighttoolkit5-dev) as the independent reader.
ius_add_test(test_us_compounding_geometry SOURCES test_compounding_geometry.cpp
             LIBS ius_us_compounding)
ius_add_test(test_us_compounding_accuracy SOURCES test_compounding_accuracy.cpp
             LIBS ius_us_compounding ius_us_recording)

find_package(ITK 5 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOMeta ITKIONRRD)
ius_add_test(test_us_volume_file_itk SOURCES test_volume_file_itk.cpp
             LIBS ius_us_compounding ${ITK_LIBRARIES})
target_include_directories(test_us_volume_file_itk SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
