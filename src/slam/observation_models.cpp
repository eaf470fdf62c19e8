// The EKF's view of the shared measurement models: values in double, Jacobians by forward-mode
// automatic differentiation (ceres::Jet) of the same templates the smoother's factors use.
#include <sonarslam/core/measurement_models.h>
#include "slam/observation_models.h"

#include <ceres/jet.h>

#include <type_traits>

namespace sonarslam::slam
{
namespace
{
/// Five derivative slots: the robot (x, y, theta) then the second argument (landmark or
/// measurement).
using Jet = ceres::Jet<double, 5>;

/// The 2x5 Jacobian of model(robot, other) at (robot, other).
template <typename Model>
Eigen::Matrix<double, 2, 5> jacobian(const Model& model, const Vector3& robot, const Vector2& other)
{
  models::Vector3T<Jet> r;
  models::Vector2T<Jet> o;
  for (int k = 0; k < 3; ++k) r[k] = Jet(robot[k], k);
  for (int k = 0; k < 2; ++k) o[k] = Jet(other[k], 3 + k);
  const models::Vector2T<Jet> h = model(r, o);
  Eigen::Matrix<double, 2, 5> J;
  J.row(0) = h[0].v.transpose();
  J.row(1) = h[1].v.transpose();
  return J;
}

PredictedMeasurement predicted(const Vector2& h, const Eigen::Matrix<double, 2, 5>& J)
{
  PredictedMeasurement p;
  p.h = h;
  p.dhByRobot = J.leftCols<3>();
  p.dhByLandmark = J.rightCols<2>();
  return p;
}

InitialisedLandmark initialised(const Vector2& y, const Eigen::Matrix<double, 2, 5>& J)
{
  InitialisedLandmark l;
  l.y = y;
  l.dgByRobot = J.leftCols<3>();
  l.dgByMeasurement = J.rightCols<2>();
  return l;
}

const auto kPointModel = [](const auto& robot, const auto& point) {
  return models::observePoint(robot, point);
};
// The line in the robot frame with its own sign of rho; observeLine flips it to rho >= 0,
// which negates the rho row of the Jacobian (the flip adds pi to the angle: its row is kept).
const auto kRawLineModel = [](const auto& robot, const auto& line) {
  return models::lineInRobotFrame(robot, line);
};
}  // namespace

PredictedMeasurement predictPoint(const Vector3& robot, const Vector2& landmark)
{
  return predictPointLinearisedAt(robot, landmark, robot, landmark);
}

PredictedMeasurement predictLine(const Vector3& robot, const Vector2& landmark)
{
  return predictLineLinearisedAt(robot, landmark, robot, landmark);
}

PredictedMeasurement predictPointLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                              const Vector3& linearisationRobot,
                                              const Vector2& linearisationLandmark)
{
  return predicted(models::observePoint<double>(robot, landmark),
                   jacobian(kPointModel, linearisationRobot, linearisationLandmark));
}

PredictedMeasurement predictLineLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                             const Vector3& linearisationRobot,
                                             const Vector2& linearisationLandmark)
{
  const Vector2 raw = models::lineInRobotFrame<double>(robot, landmark);
  Eigen::Matrix<double, 2, 5> J = jacobian(kRawLineModel, linearisationRobot, linearisationLandmark);
  if (raw.x() < 0.0) J.row(0) *= -1.0;  // the writing observeLine chooses for this side
  return predicted(models::withNonNegativeRho(raw), J);
}

PredictedMeasurement predictCylinderPoint(const Vector3& robot, const Vector2& centre, double radius,
                                          const Vector2& viewOffset)
{
  return predictCylinderPointLinearisedAt(robot, centre, radius, viewOffset, robot, centre);
}

PredictedMeasurement predictCylinderPointLinearisedAt(const Vector3& robot, const Vector2& centre,
                                                      double radius, const Vector2& viewOffset,
                                                      const Vector3& linearisationRobot,
                                                      const Vector2& linearisationCentre)
{
  const auto model = [radius, &viewOffset](const auto& r, const auto& c) {
    using Scalar = typename std::decay_t<decltype(c)>::Scalar;
    return models::observeCylinderPoint(r, c, Scalar(radius), viewOffset);
  };
  return predicted(models::observeCylinderPoint<double>(robot, centre, radius, viewOffset),
                   jacobian(model, linearisationRobot, linearisationCentre));
}

PredictedRange predictRange(const Vector3& robot, const Vector2& landmark, const Vector2& mount,
                            double radius)
{
  return predictRangeLinearisedAt(robot, landmark, mount, radius, robot, landmark);
}

PredictedRange predictRangeLinearisedAt(const Vector3& robot, const Vector2& landmark,
                                        const Vector2& mount, double radius,
                                        const Vector3& linearisationRobot,
                                        const Vector2& linearisationLandmark)
{
  models::Vector3T<Jet> r;
  models::Vector2T<Jet> p;
  for (int k = 0; k < 3; ++k) r[k] = Jet(linearisationRobot[k], k);
  for (int k = 0; k < 2; ++k) p[k] = Jet(linearisationLandmark[k], 3 + k);
  const Jet h = models::observeRange(r, p, mount, Jet(radius));
  PredictedRange out;
  out.h = models::observeRange<double>(robot, landmark, mount, radius);
  out.dhByRobot = h.v.head<3>().transpose();
  out.dhByLandmark = h.v.tail<2>().transpose();
  return out;
}

PredictedRange predictWallRange(const Vector3& robot, const Vector2& line, const Vector2& mount)
{
  return predictWallRangeLinearisedAt(robot, line, mount, robot, line);
}

PredictedRange predictWallRangeLinearisedAt(const Vector3& robot, const Vector2& line, const Vector2& mount,
                                            const Vector3& linearisationRobot,
                                            const Vector2& linearisationLine)
{
  // The linearisation line in the writing of `line` ((rho, alpha) and (-rho, alpha + pi) are
  // one line, but the derivatives by rho and alpha are those of the writing the state holds).
  Vector2 at = linearisationLine;
  if (std::abs(wrapToPi(at.y() - line.y())) > 0.5 * kPi) at = Vector2(-at.x(), wrapToPi(at.y() + kPi));
  models::Vector3T<Jet> r;
  models::Vector2T<Jet> l;
  for (int k = 0; k < 3; ++k) r[k] = Jet(linearisationRobot[k], k);
  for (int k = 0; k < 2; ++k) l[k] = Jet(at[k], 3 + k);
  const Jet h = models::observeWallRange(r, l, mount);
  PredictedRange out;
  out.h = models::observeWallRange<double>(robot, line, mount);
  out.dhByRobot = h.v.head<3>().transpose();
  out.dhByLandmark = h.v.tail<2>().transpose();
  return out;
}

InitialisedLandmark pointFromMeasurement(const Vector3& robot, const Vector2& measurement)
{
  return initialised(models::pointFromMeasurement<double>(robot, measurement),
                     jacobian([](const auto& r, const auto& z) { return models::pointFromMeasurement(r, z); },
                              robot, measurement));
}

InitialisedLandmark lineFromMeasurement(const Vector3& robot, const Vector2& measurement)
{
  return initialised(models::lineFromMeasurement<double>(robot, measurement),
                     jacobian([](const auto& r, const auto& z) { return models::lineFromMeasurement(r, z); },
                              robot, measurement));
}

Vector2 innovation(bool isLine, const Vector2& z, const Vector2& h)
{
  Vector2 nu = z - h;
  if (isLine) nu.y() = models::wrapAngle(nu.y());
  return nu;
}

}  // namespace sonarslam::slam
