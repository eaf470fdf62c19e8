# End-to-end tests of the sonarslam program, run as a user would run it.
file(GLOB SONARSLAM_CLI_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
sonarslam_add_test(cli_tests
  SOURCES ${SONARSLAM_CLI_TEST_SOURCES} cli_runner.cpp
  LINK sonarslam::io sonarslam_cli_support mrpt::config z)
add_dependencies(cli_tests sonarslam)
