# Tracked recording: pose interpolation, the recorder on the sim robot, sequence files (ours and
# ITK's reader as the independent one; Debian libinsighttoolkit5-dev).
ius_add_test(test_us_pose_track SOURCES test_pose_track.cpp LIBS ius_us_recording)
ius_add_test(test_us_tracked_recorder SOURCES test_tracked_recorder.cpp
             LIBS ius_us_recording ius_board)
ius_add_test(test_us_sequence_file SOURCES test_sequence_file.cpp LIBS ius_us_recording)

find_package(ITK 5 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOMeta ITKIONRRD)
ius_add_test(test_us_sequence_itk SOURCES test_sequence_itk.cpp
             LIBS ius_us_recording ${ITK_LIBRARIES})
target_include_directories(test_us_sequence_itk SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
