# Tests of the slam stage (names prefixed Slam) and the filter-step benchmark (not in ctest).
sonarslam_add_test(slam_tests
  SOURCES observation_models_test.cpp jcbb_test.cpp ekf_slam_filter_test.cpp line_extent_test.cpp
          slam_options_test.cpp
  LINK sonarslam::slam mrpt::config)
