# Tests of the smooth stage. They include the private factor headers of src/smooth, so they
# link Ceres themselves.
sonarslam_add_test(smooth_tests
  SOURCES whitening_test.cpp factors_test.cpp smoother_test.cpp oracle_test.cpp
          slam_files_test.cpp options_test.cpp odometry_calibration_test.cpp
          residual_calibration_test.cpp
  LINK sonarslam::smooth Ceres::ceres mrpt::config)
target_include_directories(smooth_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/smooth")

# `sonarslam smooth` run as a user would (needs the program and the io stage to write its input).
sonarslam_add_test(smooth_command_tests
  SOURCES smooth_command_test.cpp
  LINK sonarslam::smooth sonarslam::io nlohmann_json::nlohmann_json)
add_dependencies(smooth_command_tests sonarslam)

# The scenario's true features for tools/association_audit.py (not a ctest test).
if(TARGET sonarslam_sim)
  add_executable(true_features_dump true_features_dump.cpp)
  target_link_libraries(true_features_dump PRIVATE sonarslam::sim)
endif()
