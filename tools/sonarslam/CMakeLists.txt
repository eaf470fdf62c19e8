# The sonarslam program. One file per subcommand (command_<name>.cpp), each registering itself
# (see command.h); what several commands share is in the small support library.
add_library(sonarslam_cli_support STATIC config_sections.cpp)
target_include_directories(sonarslam_cli_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sonarslam_cli_support
  PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE sonarslam::core mrpt::config)

file(GLOB SONARSLAM_COMMAND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/command_*.cpp")
add_executable(sonarslam main.cpp ${SONARSLAM_COMMAND_SOURCES})
target_link_libraries(sonarslam PRIVATE sonarslam_cli_support mrpt::config)
foreach(stage IN LISTS SONARSLAM_STAGES)
  if(TARGET sonarslam_${stage})
    target_link_libraries(sonarslam PRIVATE sonarslam::${stage})
  endif()
endforeach()
