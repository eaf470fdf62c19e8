#pragma once
/// Private to the slam stage: the radius of a cylinder landmark (a pole, a table leg, a
/// column) from its sightings.
///
/// TBF finds the surface point of a cylinder that faces the robot: seen from position t, a
/// cylinder of centre c and radius r gives q = c + r u with u = (t - c) / |t - c|
/// (models::cylinderSurfacePoint). Sightings from view directions u_k fit (c, r) by linear
/// least squares, sum_k |q_k - c - r u_k|^2, with the u_k taken at the current centre and
/// iterated. The radius is told apart from the centre only by how the surface point moves
/// tangentially as the view direction turns (r per radian): from one direction c + r u is all
/// that is seen, so a fit is trusted only once the directions span enough of a turn.

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace sonarslam::slam
{
/// One sighting of a cylinder: the surface point seen and where the robot was (world frame).
struct CylinderView
{
  Eigen::Vector2d surface = Eigen::Vector2d::Zero();
  Eigen::Vector2d viewpoint = Eigen::Vector2d::Zero();
  double travel = 0;    ///< The robot's odometry travel when it was seen (m).
  double variance = 0;  ///< Of its measurement noise, per axis (m^2).
};

/// The fit of fitCylinder.
struct CylinderFit
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;  ///< In [0, the maximum asked for].
  /// Standard deviation of the radius for sightings of `pointSigma` standard deviation per
  /// axis, independent (infinite with fewer than two directions).
  double radiusSigma = 0;
  /// The turn the view directions span (radians, in [0, 2 pi)): the smallest arc of directions
  /// that holds them all.
  double span = 0;
  /// The mean view direction (not normalised: its length is 1 for one direction, less the
  /// more they spread).
  Eigen::Vector2d meanDirection = Eigen::Vector2d::Zero();
  /// Whether the radius is determined: at least three sightings spanning at least minSpan.
  bool trusted = false;
};

/// Fits the cylinder to `views` (at least one), starting from `centreGuess` (the u_k are
/// taken there first). The radius is clamped to [0, maxRadius] (a negative least-squares
/// radius: the centre then is the mean of what was seen, minus maxRadius times the mean view
/// direction when clamped above). Viewpoints at the centre are skipped in the direction
/// count.
CylinderFit fitCylinder(const std::vector<CylinderView>& views, const Eigen::Vector2d& centreGuess,
                        double pointSigma, double minSpan, double maxRadius);

/// One range reading of a cylinder (point_updates = readings): where the transducer was
/// (world frame, from the state before the reading's update) and the geometric range it
/// read to the surface (the range scale error divided out), |c - viewpoint| - r.
struct CylinderRange
{
  Eigen::Vector2d viewpoint = Eigen::Vector2d::Zero();
  double range = 0;
  double travel = 0;    ///< The robot's odometry travel when it fired (m).
  double variance = 0;  ///< Of the range (m^2).
};

/// Fits the cylinder (c, r) to range readings by weighted least squares with a prior on r,
/// sum_k (|c - t_k| - r - z_k)^2 / sigma_k^2 + r^2 / radiusPriorSigma^2 (Gauss-Newton from
/// `centreGuess`, r from 0).
/// A range tells r apart from the centre only as the directions turn (from one direction
/// c + r u is all that is seen), so the fit is trusted as fitCylinder's, at least three
/// readings whose directions span minSpan, and when it tells the radius: radiusSigma at most
/// maxTrustedSigma. r is clamped to [0, maxRadius] (the centre then refitted with r at the
/// bound); radiusSigma is r's marginal standard deviation from the readings' variances;
/// meanDirection the mean of (t_k - c) / |t_k - c| at the fit.
CylinderFit fitCylinderToRanges(const std::vector<CylinderRange>& ranges,
                                const Eigen::Vector2d& centreGuess, double radiusPriorSigma,
                                double minSpan, double maxRadius,
                                double maxTrustedSigma = std::numeric_limits<double>::infinity());

/// The smallest arc of directions (radians, [0, 2 pi)) that holds every unit vector of
/// `directions` (0 for none or one).
double directionSpan(const std::vector<Eigen::Vector2d>& directions);

}  // namespace sonarslam::slam
