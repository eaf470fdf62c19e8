# The facade a robot program uses (include/sonarslam/sonarslam.h): detectors and EKF-SLAM fed
# with MRPT observations. Exported as sonarslam::sonarslam, the one target a robot links.
sonarslam_add_stage(facade
  SOURCES sonarslam.cpp map_file.cpp
  LINK sonarslam::core sonarslam::results mrpt::obs mrpt::poses mrpt::config Eigen3::Eigen
  PRIVATE_LINK sonarslam::detect sonarslam::slam mrpt::opengl)
set_target_properties(sonarslam_facade PROPERTIES EXPORT_NAME sonarslam)
add_library(sonarslam::sonarslam ALIAS sonarslam_facade)
target_include_directories(sonarslam_facade PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
