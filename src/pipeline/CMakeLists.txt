# The pipeline: detect, slam, smooth and report on one rawlog in one process, results passed
# in memory (pipeline::run), and the stage calls the subcommands are thin shells over.
file(GLOB SONARSLAM_PIPELINE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
sonarslam_add_stage(pipeline
  SOURCES ${SONARSLAM_PIPELINE_SOURCES}
  LINK sonarslam::core sonarslam::io sonarslam::sim sonarslam::detect sonarslam::eval
       sonarslam::results sonarslam::slam sonarslam::smooth sonarslam::report
       nlohmann_json::nlohmann_json
  PRIVATE_LINK mrpt::config mrpt::system)
