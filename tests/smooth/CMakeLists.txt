# Tests of the smooth stage. They include the private factor headers of src/smooth, so they
# link Ceres themselves.
sonarslam_add_test(smooth_tests
  SOURCES whitening_test.cpp factors_test.cpp smoother_test.cpp oracle_test.cpp
          slam_files_test.cpp options_test.cpp
  LINK sonarslam::smooth Ceres::ceres mrpt::config)
target_include_directories(smooth_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/smooth")
