# The simulator: world model, sonar echo physics, waypoint path, odometry errors, scenarios.
sonarslam_add_stage(sim
  SOURCES world.cpp corner_derivation.cpp sonar_physics.cpp physics_options.cpp waypoint_path.cpp odometry_model.cpp
          number_lists.cpp scenario.cpp simulate.cpp
  LINK sonarslam::core mrpt::config)
