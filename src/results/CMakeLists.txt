# The result model: the types every stage hands on (trajectory, landmarks, associations,
# innovations, features, metrics) and exactly one codec per result file (features.csv,
# map.json, associations.csv, innovations.csv, ekf_covariance.csv, TUM, metrics.json).
file(GLOB SONARSLAM_RESULTS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
sonarslam_add_stage(results
  SOURCES ${SONARSLAM_RESULTS_SOURCES}
  LINK sonarslam::core sonarslam::detect sonarslam::eval Eigen3::Eigen nlohmann_json::nlohmann_json)
