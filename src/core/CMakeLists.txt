sonarslam_add_stage(core
  SOURCES pose.cpp sonar_ring.cpp sonar_arc.cpp sonar_scan.cpp observation_conversion.cpp option_reader.cpp atomic_file.cpp number_text.cpp ring_timing.cpp sonar_readings.cpp
  LINK mrpt::math
  PRIVATE_LINK mrpt::obs mrpt::config)
