# detect: arc intersection, sliding window, TBF point detector, adjacent-triplet classifier,
# line detector, and their MRPT observation-processor adapters.
sonarslam_add_stage(detect
  SOURCES
    arc_intersection.cpp arc_window.cpp triplet_classifier.cpp point_estimate.cpp
    tbf_options.cpp tbf_point_detector.cpp line_fit.cpp line_detector.cpp
    motion_line_detector.cpp feature_detector.cpp observation_processors.cpp
    bearing_range_export.cpp chi_square_quantiles.cpp
  LINK sonarslam::core Eigen3::Eigen mrpt::config mrpt::obs mrpt::poses
  PRIVATE_LINK mrpt::io mrpt::serialization)
