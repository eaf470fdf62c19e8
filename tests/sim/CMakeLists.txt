sonarslam_add_test(sim_tests
  SOURCES world_test.cpp sonar_physics_test.cpp path_odometry_test.cpp scenario_test.cpp
          home_like_test.cpp determinism_test.cpp options_test.cpp ring_timing_test.cpp
  LINK sonarslam::sim)
