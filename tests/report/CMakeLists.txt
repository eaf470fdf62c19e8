# Tests of the report stage; every test suite is named Report* (ctest -R Report).
sonarslam_add_test(report_tests
  SOURCES result_folder_fixture.cpp world_to_pixel_test.cpp input_files_test.cpp
          trajectory_error_test.cpp report_writer_test.cpp scene_export_test.cpp
  LINK sonarslam::report mrpt::opengl mrpt::math ${OpenCV_LIBS})
