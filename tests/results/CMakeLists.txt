sonarslam_add_test(results_tests
  SOURCES landmark_test.cpp
  LINK sonarslam::results)
