# Tests of the report stage; every test suite is named Report* (ctest -R Report).
sonarslam_add_test(report_tests
  SOURCES result_folder_fixture.cpp world_to_pixel_test.cpp input_files_test.cpp
          trajectory_error_test.cpp report_writer_test.cpp scene_export_test.cpp
          estimate_comparison_test.cpp comparison_verdict_test.cpp quantity_test.cpp
  LINK sonarslam::report mrpt::opengl mrpt::math ${OpenCV_LIBS})
# quantity_test.cpp tests the report's private number formatter.
target_include_directories(report_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/report")

# The `sonarslam report` command run as a user runs it (needs the program built).
if(TARGET sonarslam_sim)
  sonarslam_add_test(report_command_tests
    SOURCES report_command_test.cpp result_folder_fixture.cpp
            "${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp"
    LINK sonarslam::report sonarslam::io sonarslam::sim)
  target_include_directories(report_command_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/cli")
  add_dependencies(report_command_tests sonarslam)
endif()
