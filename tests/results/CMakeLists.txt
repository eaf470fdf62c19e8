sonarslam_add_test(results_tests
  SOURCES landmark_test.cpp tum_test.cpp codecs_test.cpp
  LINK sonarslam::results)
