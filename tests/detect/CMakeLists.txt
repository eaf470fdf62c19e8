# Unit tests of the detect stage (names prefixed Detect), the scenario-level figures, the
# kf-slam interoperability check, and the per-scan benchmark (not a ctest).
sonarslam_add_test(detect_tests
  SOURCES
    arc_intersection_test.cpp arc_window_test.cpp triplet_classifier_test.cpp
    tbf_point_detector_test.cpp line_detector_test.cpp detector_options_test.cpp
    observation_processors_test.cpp motion_line_detector_test.cpp ring_aware_test.cpp
  LINK sonarslam::detect mrpt::config mrpt::obs mrpt::poses)

add_executable(bench_detectors bench_detectors.cpp)
target_link_libraries(bench_detectors PRIVATE sonarslam::detect benchmark::benchmark)
if(TARGET sonarslam_sim)
  target_link_libraries(bench_detectors PRIVATE sonarslam::sim)
  target_compile_definitions(bench_detectors PRIVATE SONARSLAM_BENCH_WITH_SIM
                             SONARSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Scenario-level figures (committed rawlogs) and the kf-slam check need io, sim and scoring.
if(TARGET sonarslam_sim AND TARGET sonarslam_eval AND TARGET sonarslam_io)
  sonarslam_add_test(detect_scenario_tests
    SOURCES scenario_figures_test.cpp kf_slam_interop_test.cpp tbf_crossing_equivalence_test.cpp
    LINK sonarslam::detect sonarslam::sim sonarslam::eval sonarslam::io mrpt::config)
endif()

# `sonarslam detect` end to end (runs the program, so it must be built first).
if(TARGET sonarslam_sim AND TARGET sonarslam_eval AND TARGET sonarslam_io)
  sonarslam_add_test(detect_command_tests
    SOURCES detect_command_test.cpp
    LINK sonarslam::detect sonarslam::sim sonarslam::eval sonarslam::io nlohmann_json::nlohmann_json)
  add_dependencies(detect_command_tests sonarslam)
endif()

# The whole pipeline per step on home_like: decode only, + detect, + EKF (Google Benchmark, not
# a ctest; issue 9's goal decode + detect + EKF <= 3x decode-only).
if(TARGET sonarslam_io AND TARGET sonarslam_slam)
  add_executable(bench_pipeline bench_pipeline.cpp)
  target_link_libraries(bench_pipeline PRIVATE sonarslam::detect sonarslam::io sonarslam::slam
                        mrpt::config benchmark::benchmark)
  target_compile_definitions(bench_pipeline PRIVATE SONARSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The process-level reference: a program that only decodes a rawlog (time it with
  # /usr/bin/time against `sonarslam slam`; goal <= 2x).
  add_executable(decode_only decode_only.cpp)
  target_link_libraries(decode_only PRIVATE sonarslam::io)
endif()
