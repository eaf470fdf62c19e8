# EKF-SLAM with point and line landmarks (paper section IV), JCBB data association, and the
# stock MRPT EKF-SLAM peer.
file(GLOB SONARSLAM_SLAM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
set(slam_links sonarslam::core sonarslam::results mrpt::bayes mrpt::config Eigen3::Eigen)
if(TARGET sonarslam_detect)
  list(APPEND slam_links sonarslam::detect)
endif()
sonarslam_add_stage(slam
  SOURCES ${SONARSLAM_SLAM_SOURCES}
  LINK ${slam_links}
  PRIVATE_LINK mrpt::slam mrpt::obs mrpt::poses nlohmann_json::nlohmann_json
    Ceres::ceres)  # ceres/jet.h only: the Jacobians of the measurement models
