# Tests of the slam stage (names prefixed Slam) and the filter-step benchmark (not in ctest).
sonarslam_add_test(slam_tests
  SOURCES observation_models_test.cpp jcbb_test.cpp ekf_slam_filter_test.cpp line_extent_test.cpp
          slam_options_test.cpp divergence_guard_test.cpp output_pose_test.cpp cylinder_test.cpp
          record_files_test.cpp
  LINK sonarslam::slam mrpt::config)

# The whole chain on a short simulated run (needs the simulator and the detectors).
if(TARGET sonarslam_sim AND TARGET sonarslam_detect)
  sonarslam_add_test(slam_scenario_tests SOURCES scenario_run_test.cpp
    LINK sonarslam::slam sonarslam::sim sonarslam::detect)
  # The command's output contract; runs the sonarslam program, so it is built first.
  sonarslam_add_test(slam_command_tests SOURCES command_outputs_test.cpp
    LINK sonarslam::slam mrpt::config nlohmann_json::nlohmann_json)
  add_dependencies(slam_command_tests sonarslam)
endif()

# Google Benchmark of one filter step against the map size (not a ctest test).
add_executable(bench_filter_step bench_filter_step.cpp)
target_link_libraries(bench_filter_step PRIVATE sonarslam::slam benchmark::benchmark)

# The ten-hour soak run (issue 11; not a ctest test: it takes minutes).
if(TARGET sonarslam_sim AND TARGET sonarslam_detect)
  add_executable(soak_slam soak.cpp)
  target_link_libraries(soak_slam PRIVATE sonarslam::slam sonarslam::sim sonarslam::detect
                                          sonarslam::report ${OpenCV_LIBS})
  # The plot is drawn with the report stage's private plotting layer (src/report/plot).
  target_include_directories(soak_slam PRIVATE "${PROJECT_SOURCE_DIR}/src/report")
  target_compile_definitions(soak_slam PRIVATE SONARSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
