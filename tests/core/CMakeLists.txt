sonarslam_add_test(core_tests
  SOURCES sonar_ring_test.cpp sonar_arc_test.cpp observation_conversion_test.cpp angle_test.cpp option_reader_test.cpp number_text_test.cpp sonar_readings_test.cpp range_noise_test.cpp
  LINK sonarslam::core mrpt::obs mrpt::config)
