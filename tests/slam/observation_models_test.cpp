// The analytic Jacobians of every observation model against central differences.

#include <sonarslam/core/angle.h>
#include "slam/observation_models.h"

#include <gtest/gtest.h>

#include <functional>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
// Central-difference Jacobian of f at x; angles in the output are differenced wrapped.
template <int N>
Eigen::Matrix<double, 2, N> numericJacobian(const std::function<Vector2(const Eigen::Matrix<double, N, 1>&)>& f,
                                            const Eigen::Matrix<double, N, 1>& x, bool wrapSecond)
{
  const double h = 1e-6;
  Eigen::Matrix<double, 2, N> J;
  for (int k = 0; k < N; ++k)
  {
    Eigen::Matrix<double, N, 1> plus = x, minus = x;
    plus[k] += h;
    minus[k] -= h;
    Vector2 d = f(plus) - f(minus);
    if (wrapSecond) d.y() = wrapToPi(d.y());
    J.col(k) = d / (2 * h);
  }
  return J;
}

const Vector3 kRobots[] = {{0.3, -0.2, 0.4}, {-1.5, 2.0, -2.9}, {2.0, 1.0, 3.1}};
}  // namespace

TEST(SlamObservationModels, PointJacobiansMatchNumeric)
{
  const Vector2 landmark(1.7, 0.9);
  for (const auto& robot : kRobots)
  {
    const PredictedMeasurement p = predictPoint(robot, landmark);
    const auto byRobot = numericJacobian<3>([&](const Vector3& r) { return predictPoint(r, landmark).h; },
                                            robot, false);
    const auto byLandmark = numericJacobian<2>([&](const Vector2& l) { return predictPoint(robot, l).h; },
                                               landmark, false);
    EXPECT_LT((p.dhByRobot - byRobot).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((p.dhByLandmark - byLandmark).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(SlamObservationModels, LineJacobiansMatchNumericOnBothSides)
{
  // rho = 1.2 at alpha = 0.3: the first robot is on the origin's side, the third beyond the
  // line (its prediction is flipped to rho >= 0), so both branches are checked.
  const Vector2 landmark(1.2, 0.3);
  for (const auto& robot : kRobots)
  {
    const PredictedMeasurement p = predictLine(robot, landmark);
    EXPECT_GE(p.h.x(), 0.0);
    const auto byRobot = numericJacobian<3>([&](const Vector3& r) { return predictLine(r, landmark).h; },
                                            robot, true);
    const auto byLandmark = numericJacobian<2>([&](const Vector2& l) { return predictLine(robot, l).h; },
                                               landmark, true);
    EXPECT_LT((p.dhByRobot - byRobot).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((p.dhByLandmark - byLandmark).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(SlamObservationModels, InverseModelsInvertAndTheirJacobiansMatchNumeric)
{
  const Vector2 pointZ(1.1, -0.4), lineZ(0.8, 2.5);
  for (const auto& robot : kRobots)
  {
    const InitialisedLandmark point = pointFromMeasurement(robot, pointZ);
    EXPECT_LT((predictPoint(robot, point.y).h - pointZ).norm(), 1e-12);
    const auto pr = numericJacobian<3>([&](const Vector3& r) { return pointFromMeasurement(r, pointZ).y; },
                                       robot, false);
    const auto pz = numericJacobian<2>([&](const Vector2& z) { return pointFromMeasurement(robot, z).y; },
                                       pointZ, false);
    EXPECT_LT((point.dgByRobot - pr).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((point.dgByMeasurement - pz).cwiseAbs().maxCoeff(), 1e-7);

    const InitialisedLandmark line = lineFromMeasurement(robot, lineZ);
    EXPECT_GE(line.y.x(), 0.0);
    const Vector2 back = predictLine(robot, line.y).h;
    EXPECT_NEAR(back.x(), lineZ.x(), 1e-12);
    EXPECT_NEAR(angleDifference(back.y(), lineZ.y()), 0.0, 1e-12);
    const auto lr = numericJacobian<3>([&](const Vector3& r) { return lineFromMeasurement(r, lineZ).y; },
                                       robot, true);
    const auto lz = numericJacobian<2>([&](const Vector2& z) { return lineFromMeasurement(robot, z).y; },
                                       lineZ, true);
    EXPECT_LT((line.dgByRobot - lr).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((line.dgByMeasurement - lz).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(SlamObservationModels, LineInnovationWrapsTheAngle)
{
  // 179 deg measured against -179 deg predicted is a 2 degree difference, not 358.
  const Vector2 nu = innovation(true, Vector2(1.0, degToRad(179)), Vector2(1.0, degToRad(-179)));
  EXPECT_NEAR(nu.y(), degToRad(-2), 1e-12);
  const Vector2 pointNu = innovation(false, Vector2(3.0, 3.0), Vector2(-3.0, -3.0));
  EXPECT_DOUBLE_EQ(pointNu.y(), 6.0);  // points are never wrapped
}
