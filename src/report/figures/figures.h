#pragma once
/// The report's figures, one per source file. Each draws its PNG into the result folder when
/// the files it needs are there, and otherwise says which are missing.

#include <sonarslam/report/figure.h>
#include <sonarslam/report/result_folder.h>
#include <sonarslam/report/true_world.h>

#include <string>

namespace sonarslam::report
{
/// What a figure may draw on: the folder's files and the true world when it is known.
struct FigureContext
{
  const ResultFolder& folder;
  const TrueWorld* world;           ///< Null when unknown.
  std::string worldUnknownBecause;  ///< Why, for the caption.

  /// Path of a file in the result folder.
  std::string outputPath(const std::string& file) const;
  /// The earliest time stamp of the run's files (trajectories, truth, innovations, covariance),
  /// so that time axes read "seconds since the start", not seconds since 1970; 0 without any.
  double runStartTime() const;
};

/// map.png: true walls and reflectors, the EKF's and the smoother's landmarks with their
/// 2-sigma ellipses and line extents, a scale bar and a legend.
FigureOutcome drawMapFigure(const FigureContext& context);
/// trajectories.png: odometry, EKF, smoother and true trajectories over the true walls.
FigureOutcome drawTrajectoriesFigure(const FigureContext& context);
/// innovations.png: every innovation component over time with its 2-sigma bounds (Fig. 8b).
FigureOutcome drawInnovationsFigure(const FigureContext& context);
/// pose_error.png: x, y and heading errors against truth over time, with the EKF's 2-sigma.
FigureOutcome drawPoseErrorFigure(const FigureContext& context);
/// detections.png: the detector's point and line features in the world frame over the true map.
FigureOutcome drawDetectionsFigure(const FigureContext& context);

}  // namespace sonarslam::report
