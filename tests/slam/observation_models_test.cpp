// The Jacobians the EKF takes of the shared measurement models (automatic differentiation of
// core/measurement_models.h) against central differences, on hand-picked and on random states
// with both sides of a line, both writings of it and angles across the +-pi wrap.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include "slam/observation_models.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <functional>
#include <random>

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

namespace
{
/// Random states: robots anywhere in a 10 m square with any heading, landmarks likewise; line
/// landmarks with either sign of rho and any alpha, so the robot is on either side and the
/// predicted angle crosses +-pi.
struct RandomStates
{
  std::mt19937 rng{12};
  std::uniform_real_distribution<double> position{-5.0, 5.0};
  std::uniform_real_distribution<double> angle{-kPi, kPi};
  Vector3 robot() { return {position(rng), position(rng), angle(rng)}; }
  Vector2 point() { return {position(rng), position(rng)}; }
  Vector2 line() { return {position(rng), angle(rng)}; }
};

/// Whether a line's robot-frame rho is far enough from 0 for central differences not to
/// straddle the flip (the angle's wrap is handled by wrapped differences).
bool awayFromTheFlip(const Vector3& robot, const Vector2& line)
{
  const Vector2 raw = models::lineInRobotFrame<double>(robot, line);
  return std::abs(raw.x()) > 1e-3;
}
}  // namespace

TEST(SlamObservationModels, JacobiansMatchNumericAtRandomStates)
{
  RandomStates random;
  int flipped = 0, nearWrap = 0;
  for (int trial = 0; trial < 500; ++trial)
  {
    const Vector3 robot = random.robot();
    const Vector2 point = random.point(), line = random.line();
    const PredictedMeasurement p = predictPoint(robot, point);
    EXPECT_LT((p.h - models::observePoint<double>(robot, point)).norm(), 1e-15);
    EXPECT_LT((p.dhByRobot - numericJacobian<3>([&](const Vector3& r) { return predictPoint(r, point).h; },
                                                robot, false))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    EXPECT_LT((p.dhByLandmark - numericJacobian<2>([&](const Vector2& l) { return predictPoint(robot, l).h; },
                                                   point, false))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    if (!awayFromTheFlip(robot, line)) continue;
    const PredictedMeasurement q = predictLine(robot, line);
    EXPECT_GE(q.h.x(), 0.0);
    EXPECT_GT(q.h.y(), -kPi);
    EXPECT_LE(q.h.y(), kPi);
    flipped += models::lineInRobotFrame<double>(robot, line).x() < 0;
    nearWrap += std::abs(q.h.y()) > kPi - 0.3;
    EXPECT_LT((q.dhByRobot - numericJacobian<3>([&](const Vector3& r) { return predictLine(r, line).h; },
                                                robot, true))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6)
        << "robot " << robot.transpose() << " line " << line.transpose();
    EXPECT_LT((q.dhByLandmark - numericJacobian<2>([&](const Vector2& l) { return predictLine(robot, l).h; },
                                                   line, true))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6)
        << "robot " << robot.transpose() << " line " << line.transpose();
    // The other writing of the same line predicts the same measurement with the same robot
    // Jacobian (the landmark Jacobian is in the other writing's parameters).
    const Vector2 other(-line.x(), wrapToPi(line.y() + kPi));
    const PredictedMeasurement r = predictLine(robot, other);
    EXPECT_NEAR(r.h.x(), q.h.x(), 1e-12);
    EXPECT_NEAR(angleDifference(r.h.y(), q.h.y()), 0.0, 1e-12);
    EXPECT_LT((r.dhByRobot - q.dhByRobot).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Both branches of the flip and the wrap were exercised (about half of the lines are seen
  // from the far side; predicted angles within 0.3 rad of +-pi are about a tenth).
  EXPECT_GT(flipped, 150);
  EXPECT_GT(nearWrap, 20);
}

TEST(SlamObservationModels, InverseModelsInvertAndMatchNumericAtRandomStates)
{
  RandomStates random;
  for (int trial = 0; trial < 300; ++trial)
  {
    const Vector3 robot = random.robot();
    const Vector2 pointZ = random.point();
    const Vector2 lineZ(std::abs(random.position(random.rng)) + 0.01, random.angle(random.rng));
    const InitialisedLandmark point = pointFromMeasurement(robot, pointZ);
    EXPECT_LT((predictPoint(robot, point.y).h - pointZ).norm(), 1e-12);
    EXPECT_LT((point.dgByRobot - numericJacobian<3>([&](const Vector3& r) { return pointFromMeasurement(r, pointZ).y; },
                                                    robot, false))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    const InitialisedLandmark line = lineFromMeasurement(robot, lineZ);
    EXPECT_GE(line.y.x(), 0.0);
    const Vector2 back = predictLine(robot, line.y).h;
    EXPECT_NEAR(back.x(), lineZ.x(), 1e-9);
    EXPECT_NEAR(angleDifference(back.y(), lineZ.y()), 0.0, 1e-9);
    if (line.y.x() < 1e-3) continue;  // central differences would straddle the world flip
    EXPECT_LT((line.dgByRobot - numericJacobian<3>([&](const Vector3& r) { return lineFromMeasurement(r, lineZ).y; },
                                                   robot, true))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    EXPECT_LT((line.dgByMeasurement - numericJacobian<2>([&](const Vector2& z) { return lineFromMeasurement(robot, z).y; },
                                                         lineZ, true))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
  }
}

// First-estimates Jacobians: the prediction is the current one, the Jacobians those of the
// linearisation point; for a line the rho row has the sign of the side the robot is on now.
TEST(SlamObservationModels, LinearisedAtAnotherPointKeepsTheCurrentPrediction)
{
  const Vector3 robot(0.2, -0.1, 0.3), firstRobot(0.25, -0.05, 0.32);
  const Vector2 point(2.0, 1.0), firstPoint(2.1, 0.9);
  const PredictedMeasurement p = predictPointLinearisedAt(robot, point, firstRobot, firstPoint);
  const PredictedMeasurement atFirst = predictPoint(firstRobot, firstPoint);
  EXPECT_EQ(p.h, predictPoint(robot, point).h);
  EXPECT_EQ(p.dhByRobot, atFirst.dhByRobot);
  EXPECT_EQ(p.dhByLandmark, atFirst.dhByLandmark);

  // The wall x = 1 (rho 1, alpha 0), first estimated at (1.02, 0.01). From x = 0.2 its
  // robot-frame rho is 0.8 (no flip): d rho / dx = -cos(alpha) at the first estimate. From
  // x = 1.5 it is -0.5, flipped to 0.5: the rho row changes sign, d rho / dx = +cos(0.01).
  const Vector2 wall(1.0, 0.0), firstWall(1.02, 0.01);
  const PredictedMeasurement l = predictLineLinearisedAt(robot, wall, robot, firstWall);
  EXPECT_EQ(l.h, predictLine(robot, wall).h);
  EXPECT_NEAR(l.dhByRobot(0, 0), -std::cos(0.01), 1e-12);
  EXPECT_NEAR(l.dhByRobot(0, 1), -std::sin(0.01), 1e-12);
  const Vector3 beyond(1.5, 0.0, 0.0);
  const PredictedMeasurement b = predictLineLinearisedAt(beyond, wall, beyond, firstWall);
  EXPECT_NEAR(b.h.x(), 0.5, 1e-12);
  EXPECT_NEAR(b.dhByRobot(0, 0), std::cos(0.01), 1e-12);
  EXPECT_NEAR(l.dhByRobot(1, 2), -1.0, 1e-12);
}

TEST(SlamObservationModels, RangeModelValueAndJacobianMatchAHandComputedGeometry)
{
  // Robot at (1, 2) facing +y (theta = pi/2), transducer mounted 0.2 m ahead: it is at
  // (1, 2.2). A cylinder of radius 0.5 centred at (4, 6.2) lies (3, 4) away: 5 m to the
  // centre, 4.5 m to the surface. With u = (0.6, 0.8) the unit vector to the centre:
  // dz/dp = u, dz/dt = -u, dz/dtheta = -u . dR/dtheta m = -u . (-0.2, 0) = 0.12.
  const Vector3 robot(1.0, 2.0, kPi / 2);
  const Vector2 centre(4.0, 6.2), mount(0.2, 0.0);
  const PredictedRange p = predictRange(robot, centre, mount, 0.5);
  EXPECT_NEAR(p.h, 4.5, 1e-12);
  EXPECT_NEAR(models::observeRange<double>(robot, centre, mount, 0.5), 4.5, 1e-12);
  EXPECT_NEAR(p.dhByLandmark[0], 0.6, 1e-12);
  EXPECT_NEAR(p.dhByLandmark[1], 0.8, 1e-12);
  EXPECT_NEAR(p.dhByRobot[0], -0.6, 1e-12);
  EXPECT_NEAR(p.dhByRobot[1], -0.8, 1e-12);
  EXPECT_NEAR(p.dhByRobot[2], 0.12, 1e-12);
  // The radius shifts the value only.
  const PredictedRange bare = predictRange(robot, centre, mount, 0.0);
  EXPECT_NEAR(bare.h, 5.0, 1e-12);
  EXPECT_LT((bare.dhByRobot - p.dhByRobot).norm() + (bare.dhByLandmark - p.dhByLandmark).norm(), 1e-15);
}

TEST(SlamObservationModels, RangeJetJacobiansMatchTheAnalyticOnesAtRandomStates)
{
  // The analytic Jacobian of |p - s| - r with s = t + R(theta) m: u = (p - s) / |p - s|,
  // dz/dp = u, dz/dt = -u, dz/dtheta = -u . R'(theta) m; the EKF's come from ceres::Jet.
  RandomStates random;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> mountCoordinate(-0.3, 0.3);
  for (int trial = 0; trial < 500; ++trial)
  {
    const Vector3 robot = random.robot();
    const Vector2 point = random.point(), mount(mountCoordinate(rng), mountCoordinate(rng));
    const double c = std::cos(robot.z()), s = std::sin(robot.z());
    const Vector2 at = robot.head<2>() + Eigen::Rotation2Dd(robot.z()) * mount;
    if ((point - at).norm() < 0.2) continue;
    const Vector2 u = (point - at).normalized();
    const Vector2 dRm(-s * mount.x() - c * mount.y(), c * mount.x() - s * mount.y());
    const PredictedRange p = predictRange(robot, point, mount, 0.1);
    EXPECT_NEAR(p.h, (point - at).norm() - 0.1, 1e-12);
    EXPECT_LT((p.dhByLandmark.transpose() - u).norm(), 1e-12);
    EXPECT_LT((p.dhByRobot.head<2>().transpose() + u).norm(), 1e-12);
    EXPECT_NEAR(p.dhByRobot[2], -u.dot(dRm), 1e-12);
  }
}

TEST(SlamObservationModels, RangeLinearisedAtAnotherPointKeepsTheValue)
{
  // First-estimates Jacobians: the value at the current state, the Jacobians at the other.
  const Vector3 robot(0.1, 0.2, 0.3), firstRobot(0.0, 0.0, 0.25);
  const Vector2 point(2.0, 1.0), firstPoint(2.1, 0.9), mount(0.15, 0.05);
  const PredictedRange p = predictRangeLinearisedAt(robot, point, mount, 0.0, firstRobot, firstPoint);
  const PredictedRange atFirst = predictRange(firstRobot, firstPoint, mount, 0.0);
  EXPECT_NEAR(p.h, predictRange(robot, point, mount, 0.0).h, 1e-15);
  EXPECT_LT((p.dhByRobot - atFirst.dhByRobot).norm() + (p.dhByLandmark - atFirst.dhByLandmark).norm(), 1e-15);
}

TEST(SlamObservationModels, WallRangeIsThePerpendicularDistanceFromTheTransducer)
{
  // Robot at (1, 2) facing +y, transducer 0.2 m ahead: s = (1, 2.2). The wall x = 4, world
  // (rho, alpha) = (4, 0): d = rho - s . n = 4 - 1 = 3. By hand: dd/drho = 1,
  // dd/dalpha = s.x sin(alpha) - s.y cos(alpha) = -2.2, dd/dt = -n = (-1, 0), and
  // dd/dtheta = -n . R'(theta) m with R'(pi/2) (0.2, 0) = (-0.2, 0): 0.2.
  const Vector3 robot(1.0, 2.0, kPi / 2);
  const Vector2 mount(0.2, 0.0), wall(4.0, 0.0);
  const PredictedRange p = predictWallRange(robot, wall, mount);
  EXPECT_NEAR(p.h, 3.0, 1e-12);
  EXPECT_NEAR(models::observeWallRange<double>(robot, wall, mount), 3.0, 1e-12);
  EXPECT_NEAR(p.dhByLandmark[0], 1.0, 1e-12);
  EXPECT_NEAR(p.dhByLandmark[1], -2.2, 1e-12);
  EXPECT_NEAR(p.dhByRobot[0], -1.0, 1e-12);
  EXPECT_NEAR(p.dhByRobot[1], 0.0, 1e-12);
  EXPECT_NEAR(p.dhByRobot[2], 0.2, 1e-12);
  // The other writing of the same wall, (rho', alpha') = (-4, pi): the same range, d' = -3,
  // h = -d'. The derivatives by the robot are the same; by the writing's own parameters
  // dh/drho' = -1 and dh/dalpha' = -(s.x sin(pi) - s.y cos(pi)) = -2.2.
  const PredictedRange q = predictWallRange(robot, Vector2(-4.0, kPi), mount);
  EXPECT_NEAR(q.h, 3.0, 1e-12);
  EXPECT_LT((q.dhByRobot - p.dhByRobot).norm(), 1e-12);
  EXPECT_NEAR(q.dhByLandmark[0], -1.0, 1e-12);
  EXPECT_NEAR(q.dhByLandmark[1], -2.2, 1e-12);
}

TEST(SlamObservationModels, WallRangeJetJacobiansMatchCentralDifferencesAtRandomStates)
{
  RandomStates random;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mountCoordinate(-0.3, 0.3);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial)
  {
    const Vector3 robot = random.robot();
    const Vector2 wall = random.line(), mount(mountCoordinate(rng), mountCoordinate(rng));
    const auto h = [&](const Vector3& r, const Vector2& l) { return models::observeWallRange<double>(r, l, mount); };
    if (h(robot, wall) < 0.05) continue;  // not differentiable on the line
    const PredictedRange p = predictWallRange(robot, wall, mount);
    const double e = 1e-6;
    for (int k = 0; k < 3; ++k)
    {
      Vector3 plus = robot, minus = robot;
      plus[k] += e, minus[k] -= e;
      EXPECT_NEAR(p.dhByRobot[k], (h(plus, wall) - h(minus, wall)) / (2 * e), 1e-6);
    }
    for (int k = 0; k < 2; ++k)
    {
      Vector2 plus = wall, minus = wall;
      plus[k] += e, minus[k] -= e;
      EXPECT_NEAR(p.dhByLandmark[k], (h(robot, plus) - h(robot, minus)) / (2 * e), 1e-6);
    }
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(SlamObservationModels, WallRangeLinearisedAtTheOtherWritingTakesTheStatesWriting)
{
  // First estimates stored as (-rho, alpha + pi) while the state holds (rho, alpha): the
  // Jacobians must be those of the state's writing at the same line, not of the other.
  const Vector3 robot(0.3, -0.4, 0.2);
  const Vector2 mount(0.1, 0.12), wall(2.5, 0.7), otherWriting(-2.5, 0.7 - kPi);
  const PredictedRange direct = predictWallRange(robot, wall, mount);
  const PredictedRange viaOther = predictWallRangeLinearisedAt(robot, wall, mount, robot, otherWriting);
  EXPECT_NEAR(viaOther.h, direct.h, 1e-15);
  EXPECT_LT((viaOther.dhByRobot - direct.dhByRobot).norm() + (viaOther.dhByLandmark - direct.dhByLandmark).norm(),
            1e-12);
}
