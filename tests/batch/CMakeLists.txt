# Tests of the batch stage (Batch*): the library alone with stand-in job runners, and the
# `sonarslam batch` / `batch-merge` commands run as a user runs them on tiny simulated logs.
sonarslam_add_test(batch_tests
  SOURCES inputs_test.cpp configurations_test.cpp batch_run_test.cpp aggregate_test.cpp
  LINK sonarslam::batch nlohmann_json::nlohmann_json)

sonarslam_add_test(batch_command_tests
  SOURCES batch_command_test.cpp "${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp"
  LINK sonarslam::batch nlohmann_json::nlohmann_json)
target_include_directories(batch_command_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/cli")
add_dependencies(batch_command_tests sonarslam)
