#pragma once
/// What the robot should measure of a landmark, and the landmark a measurement implies, with
/// the Jacobians the EKF needs. The models themselves are core/measurement_models.h (shared
/// with the smoother's factors); this file evaluates them in double and differentiates them
/// with ceres::Jet, so the EKF's Jacobians are those of the same code.
///
/// Robot pose x = (x, y, theta) in the world frame. Measurements are in the robot frame:
/// a point as its (x, y) coordinates, a line as (rho, alpha) with rho >= 0 (the detectors'
/// convention). Landmarks are in the world frame: a point (x, y), a line (rho, alpha).

#include <Eigen/Core>

namespace sonarslam::slam
{
using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix2 = Eigen::Matrix2d;
using Matrix2x3 = Eigen::Matrix<double, 2, 3>;

/// A predicted measurement h(x, y) with dh/dx (robot) and dh/dy (landmark).
struct PredictedMeasurement
{
  Vector2 h = Vector2::Zero();
  Matrix2x3 dhByRobot = Matrix2x3::Zero();
  Matrix2 dhByLandmark = Matrix2::Zero();
};

/// A landmark initialised from a measurement: y = g(x, z) with dg/dx and dg/dz.
struct InitialisedLandmark
{
  Vector2 y = Vector2::Zero();
  Matrix2x3 dgByRobot = Matrix2x3::Zero();
  Matrix2 dgByMeasurement = Matrix2::Zero();
};

/// The world point `landmark` seen from `robot` (models::observePoint): R(theta)^T (p - t).
PredictedMeasurement predictPoint(const Vector3& robot, const Vector2& landmark);

/// The world line `landmark` seen from `robot` (models::observeLine):
/// (rho - x cos(alpha) - y sin(alpha), alpha - theta), flipped to rho >= 0
/// (rho -> -rho, alpha -> alpha + pi) when the robot is on the far side. The predicted alpha is
/// wrapped into (-pi, pi].
PredictedMeasurement predictLine(const Vector3& robot, const Vector2& landmark);

/// h at (robot, landmark) with the Jacobians evaluated at another linearisation point
/// (first-estimates Jacobians: the point of linearisation is the first estimate of the
/// landmark and of the robot pose). For lines the sign of the Jacobian's rho row follows h's
/// side of the line, so it is the derivative of the writing h is in.
PredictedMeasurement predictPointLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                              const Vector3& linearisationRobot,
                                              const Vector2& linearisationLandmark);
PredictedMeasurement predictLineLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                             const Vector3& linearisationRobot,
                                             const Vector2& linearisationLandmark);

/// The cylinder of centre `centre` and radius `radius` seen from `robot`
/// (models::observeCylinderPoint): the surface point facing the robot, in the robot frame. The
/// radius is a constant here (no Jacobian: the EKF keeps it beside the state); radius 0 is
/// predictPoint.
/// The surface point faces the viewpoint at `viewOffset` in the robot frame.
PredictedMeasurement predictCylinderPoint(const Vector3& robot, const Vector2& centre, double radius,
                                          const Vector2& viewOffset);
/// predictCylinderPoint with the Jacobians at another linearisation point (first estimates).
PredictedMeasurement predictCylinderPointLinearisedAt(const Vector3& robot, const Vector2& centre,
                                                      double radius, const Vector2& viewOffset,
                                                      const Vector3& linearisationRobot,
                                                      const Vector2& linearisationCentre);

/// A predicted range reading h(x, y) with dh/dx (robot) and dh/dy (landmark).
struct PredictedRange
{
  double h = 0;
  Eigen::RowVector3d dhByRobot = Eigen::RowVector3d::Zero();
  Eigen::RowVector2d dhByLandmark = Eigen::RowVector2d::Zero();
  /// By the range scale error k of the filter's state (EkfSlamFilter: a reading is d (1 + k));
  /// 0 from the geometric models here.
  double dhByRangeScale = 0;
};

/// The range from the transducer mounted at `mount` (robot frame) on `robot` to the surface of
/// the point landmark `landmark` of radius `radius` (models::observeRange), with its Jacobians
/// at `linearisationRobot` and `linearisationLandmark` (the same point for the standard EKF).
PredictedRange predictRange(const Vector3& robot, const Vector2& landmark, const Vector2& mount,
                            double radius);
PredictedRange predictRangeLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                        const Vector2& mount, double radius,
                                        const Vector3& linearisationRobot,
                                        const Vector2& linearisationLandmark);

/// The range from the transducer mounted at `mount` on `robot` to the wall `line` (world
/// rho, alpha; models::observeWallRange), with its Jacobians at `linearisationRobot` and
/// `linearisationLine` (the same point for the standard EKF; either writing of a line gives
/// the same range, and the Jacobians are taken in the writing of `line`).
PredictedRange predictWallRange(const Vector3& robot, const Vector2& line, const Vector2& mount);
PredictedRange predictWallRangeLinearisedAt(const Vector3& robot, const Vector2& line, const Vector2& mount,
                                            const Vector3& linearisationRobot,
                                            const Vector2& linearisationLine);

/// The world point at robot-frame position `measurement` (models::pointFromMeasurement):
/// t + R(theta) z.
InitialisedLandmark pointFromMeasurement(const Vector3& robot, const Vector2& measurement);

/// The world line of the robot-frame line `measurement` (models::lineFromMeasurement),
/// normalised to rho >= 0 and alpha in (-pi, pi].
InitialisedLandmark lineFromMeasurement(const Vector3& robot, const Vector2& measurement);

/// z - h with the angle of a line measurement wrapped into (-pi, pi].
Vector2 innovation(bool isLine, const Vector2& z, const Vector2& h);

}  // namespace sonarslam::slam
