sonarslam_add_test(io_tests
  SOURCES rawlog_round_trip_test.cpp rawlog_bad_input_test.cpp text_log_import_test.cpp
          partial_observation_test.cpp
          test_steps.cpp
  LINK sonarslam::io mrpt::obs mrpt::io mrpt::serialization mrpt::config z)
