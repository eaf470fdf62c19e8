# pipeline::run against the four subcommands one after the other, and concurrent runs.
sonarslam_add_test(pipeline_tests
  SOURCES pipeline_test.cpp enum_names_test.cpp
  LINK sonarslam::pipeline nlohmann_json::nlohmann_json)
add_dependencies(pipeline_tests sonarslam)
