#pragma once
/// Trajectory error against ground truth: the paper's final pose error, ATE and RPE.
///
/// Every function takes two trajectories already associated pose by pose (estimate[i] and
/// truth[i] are the same instant); throws std::invalid_argument when the lengths differ or a
/// trajectory is empty.

#include <sonarslam/core/pose.h>

#include <vector>

namespace sonarslam::eval
{
/// |x|, |y| and |theta| of the final pose error, as in the paper's Table I.
struct FinalPoseError
{
  double xMm = 0;
  double yMm = 0;
  double thetaDeg = 0;
};

/// The error of the last estimated pose against the last true pose, after expressing the
/// estimate in the truth's frame by anchoring the first poses together (the paper reports the
/// error "with respect to the initial pose"; both trajectories start at the same place when a
/// simulator made the log, and then the anchoring changes nothing).
FinalPoseError finalPoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

/// The rigid motion (rotation about z and translation, no scale) that best maps the estimated
/// positions onto the true ones in the least-squares sense: Horn's / Umeyama's closed form
/// restricted to SE(2), as evo's `--align` without `--correct_scale`.
Pose2 alignPositions(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

/// Absolute trajectory error: RMSE of the position differences after alignPositions (m).
double absoluteTrajectoryRmse(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

/// Relative pose error per metre driven, as the TUM benchmark and evo define it with
/// delta = `segmentLength` metres: for every pose i, j is the first later pose whose path
/// length (along the truth) from i reaches the segment length; the error of the pair is
/// (T_i^-1 T_j)^-1 (E_i^-1 E_j) with T the truth and E the estimate. Reports the RMSE of the
/// translational parts (m per segment, i.e. m/m for 1 m) and of the rotational parts (deg).
struct RelativePoseError
{
  double translationRmse = 0;   ///< metres of drift per `segmentLength`
  double rotationRmseDeg = 0;   ///< degrees of drift per `segmentLength`
  std::size_t pairs = 0;        ///< pairs evaluated (0 when the path is shorter than a segment)
};
RelativePoseError relativePoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth,
                                    double segmentLength = 1.0);

/// Every figure of one estimated trajectory against the truth, as metrics.json reports it.
struct TrajectoryFigures
{
  FinalPoseError finalError;
  double ateRmse = 0;           ///< absoluteTrajectoryRmse (m).
  RelativePoseError rpe;        ///< Over 1 m segments.
};

/// finalPoseError, absoluteTrajectoryRmse and relativePoseError (1 m) of `estimate`.
TrajectoryFigures trajectoryFigures(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

}  // namespace sonarslam::eval
