#pragma once
/// Least-squares lines in (rho, alpha) form: through points (the centreline model) or tangent
/// to range circles (specular echoes from the perpendicular foot).

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace sonarslam::detect
{
/// The line of points p with p.x cos(alpha) + p.y sin(alpha) = rho, rho >= 0, in the frame of
/// its inputs, with the covariance of (rho, alpha) and how well the readings agree with it.
struct FittedLine
{
  double rho = 0;
  double alpha = 0;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  /// Sum of the squared residuals, each divided by its reading's variance: chi-square with
  /// `residualDof` degrees of freedom when the fitted model is the readings' true model.
  double residualChiSquare = 0;
  int residualDof = 0;  ///< Readings minus the two line parameters.
};

/// Weighted orthogonal (total) least squares through `points` with standard deviations
/// `sigmas` (perpendicular to the line). Covariance: (J^T W J)^-1, scaled up by the residual
/// when the points disagree more than their sigmas say (the centreline model is not how a
/// wall echoes, so its residuals measure the model's error, not the range noise). Empty for
/// fewer than two points or coincident points.
std::optional<FittedLine> fitLineThroughPoints(const std::vector<Point2>& points,
                                               const std::vector<double>& sigmas);

/// The line tangent to the circles (centre c_k, radius r_k) with every centre on the same
/// side as the frame origin: rho - n(alpha).c_k = r_k in the least-squares sense, Gauss-Newton
/// from `initialAlpha` (the middle beam's heading). A specular wall returns the perpendicular
/// distance from each transducer, so this is the wall's exact line when the ranges are exact.
/// Covariance: the range noise propagated through the fit, (J^T W J)^-1 at the solution. It is
/// not scaled by the residuals: with three readings they have one degree of freedom, too few
/// to estimate a variance, and readings that disagree with the model are rejected by testing
/// `residualChiSquare` instead (LineDetector). Empty when the geometry leaves the line
/// unobservable.
std::optional<FittedLine> fitLineTangentToCircles(const std::vector<Point2>& centres,
                                                  const std::vector<double>& radii,
                                                  const std::vector<double>& sigmas,
                                                  double initialAlpha);

/// The hybrid of the two: the direction of the centreline fit through `axisPoints` (the
/// bearings of the three beams pin it down well; range noise over the 0.15 m baseline of the
/// side sonars makes the tangent fit's direction noisy) and, for that direction, the offset
/// that makes the line tangent to the range circles (free of the centreline's bias):
/// rho = weighted mean of n(alpha).c_k + r_k. Covariance: alpha's variance from the
/// centreline fit, propagated into rho, plus rho's own variance from the ranges. Residuals:
/// those of the tangent model, rho - n(alpha).c_k - r_k.
std::optional<FittedLine> fitLineHybrid(const std::vector<Point2>& axisPoints,
                                        const std::vector<Point2>& centres,
                                        const std::vector<double>& radii,
                                        const std::vector<double>& sigmas);

/// Where the ray from `origin` along `bearing` meets the line; empty when the ray runs
/// parallel to the line or away from it.
std::optional<Point2> rayMeetsLine(const Point2& origin, double bearing, double rho,
                                   double alpha);

}  // namespace sonarslam::detect
