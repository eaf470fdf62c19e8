# The Ceres offline smoother: factors, problem, covariance recovery, the oracle (true
# associations from a simulated log's scenario), and the slam folder it reads and writes
# (ekf.tum, map.json, associations.csv, metrics.json). Ceres stays private: no public
# header includes it.
sonarslam_add_stage(smooth
  SOURCES
    line_geometry.cpp whitening.cpp smoother_options.cpp
    smoother.cpp
    oracle_association.cpp run_input.cpp slam_folder.cpp odometry_calibration.cpp
    residual_calibration.cpp
  LINK sonarslam::core sonarslam::io sonarslam::sim sonarslam::eval sonarslam::results sonarslam::slam Eigen3::Eigen mrpt::config nlohmann_json::nlohmann_json
  PRIVATE_LINK Ceres::ceres)
