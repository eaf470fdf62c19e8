sonarslam_add_stage(io
  SOURCES allocation_limit.cpp rawlog_reader.cpp rawlog_writer.cpp scenario_comment.cpp text_log_import.cpp
  LINK sonarslam::core
  PRIVATE_LINK mrpt::obs mrpt::io mrpt::serialization mrpt::config)
