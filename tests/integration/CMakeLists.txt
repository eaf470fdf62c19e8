# The library used as a robot program would use it (the README's integration example).
sonarslam_add_test(integration_tests
  SOURCES live_robot_test.cpp
  LINK sonarslam::io sonarslam::detect sonarslam::slam mrpt::obs mrpt::io mrpt::serialization)
