// The smoother's factors on hand-computed geometry, with non-diagonal covariances so that a
// wrong whitening shows, and their automatic derivatives against numeric ones.
#include "angle_manifold.h"
#include "factors.h"

#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include "slam/observation_models.h"
#include "smooth/whitening.h"

#include <ceres/numeric_diff_cost_function.h>

#include <memory>
#include <random>

using namespace sonarslam;
using namespace sonarslam::smooth;
using namespace sonarslam::smooth::detail;

namespace
{
Eigen::Matrix2d nonDiagonal2()
{
  Eigen::Matrix2d c;
  c << 0.01, 0.004, 0.004, 0.0025;
  return c;
}

Eigen::Matrix3d nonDiagonal3()
{
  Eigen::Matrix3d c;
  c << 0.01, 0.003, 0.001, 0.003, 0.02, -0.002, 0.001, -0.002, 0.005;
  return c;
}

template <int N>
Eigen::Matrix<double, N, 1> evaluate(const ceres::CostFunction& f, std::vector<const double*> blocks)
{
  Eigen::Matrix<double, N, 1> residual;
  EXPECT_TRUE(f.Evaluate(blocks.data(), residual.data(), nullptr));
  return residual;
}

/// Compares the automatic Jacobians of `f` with central differences of the same functor.
template <typename Functor, int R, int A, int B>
void expectJacobiansMatchNumeric(const Functor& functor, const double* a, const double* b)
{
  ceres::AutoDiffCostFunction<Functor, R, A, B> automatic(new Functor(functor));
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, R, A, B> numeric(new Functor(functor));
  const double* blocks[] = {a, b};
  Eigen::Matrix<double, R, A, Eigen::RowMajor> ja, na;
  Eigen::Matrix<double, R, B, Eigen::RowMajor> jb, nb;
  Eigen::Matrix<double, R, 1> r1, r2;
  double* autoJ[] = {ja.data(), jb.data()};
  double* numJ[] = {na.data(), nb.data()};
  ASSERT_TRUE(automatic.Evaluate(blocks, r1.data(), autoJ));
  ASSERT_TRUE(numeric.Evaluate(blocks, r2.data(), numJ));
  EXPECT_TRUE(ja.isApprox(na, 1e-6)) << ja << "\nvs\n" << na;
  EXPECT_TRUE(jb.isApprox(nb, 1e-6)) << jb << "\nvs\n" << nb;
}
}  // namespace

// Poses a = (1, 1, 0) and b = (2, 2, 90 deg): b seen from a is (1, 1, 90 deg). Measured
// (1.1, 0.9, 80 deg), so the raw residual is (-0.1, 0.1, 10 deg).
TEST(SmoothFactors, OdometryResidualIsTheWhitenedIncrementError)
{
  const Eigen::Matrix3d covariance = nonDiagonal3();
  const Eigen::Vector3d increment(1.1, 0.9, degToRad(80));
  const std::unique_ptr<ceres::CostFunction> f(
      OdometryResidual::create(increment, squareRootInformation<3>(covariance)));
  const double a[] = {1, 1, 0}, b[] = {2, 2, degToRad(90)};
  const Eigen::Vector3d residual = evaluate<3>(*f, {a, b});
  const Eigen::Vector3d raw(-0.1, 0.1, degToRad(10));
  EXPECT_NEAR(residual.squaredNorm(), raw.dot(covariance.inverse() * raw), 1e-9);
}

// Headings 179 deg and -179 deg differ by 2 deg, not 358: the residual must wrap.
TEST(SmoothFactors, OdometryResidualWrapsTheHeadingDifference)
{
  const Eigen::Matrix3d covariance = Eigen::Vector3d(1, 1, 1).asDiagonal();
  const std::unique_ptr<ceres::CostFunction> f(
      OdometryResidual::create({0, 0, degToRad(2)}, squareRootInformation<3>(covariance)));
  const double a[] = {0, 0, degToRad(179)}, b[] = {0, 0, degToRad(-179)};
  EXPECT_NEAR(evaluate<3>(*f, {a, b}).norm(), 0.0, 1e-12);
}

// The odometry reads 1 m forward and a turn of 40 deg; with a turn scale error s = 0.1 and a
// heading drift c = 0.02 rad/m the robot turned 40 (1.1) deg + 0.02 rad = 44 deg + 1.146 deg.
// From a = (0, 0, 0) to b = (1, 0, that): the residual is zero; with s = c = 0 it is the
// plain factor's (5.146 deg of heading error, whitened by 1 / 0.1).
TEST(SmoothFactors, BiasedOdometryResidualTurnsByTheScaledTurnAndTheDrift)
{
  const Eigen::Matrix3d covariance = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
  const Eigen::Vector3d increment(1.0, 0.0, degToRad(40));
  const std::unique_ptr<ceres::CostFunction> biased(
      BiasedOdometryResidual::create(increment, squareRootInformation<3>(covariance)));
  const std::unique_ptr<ceres::CostFunction> plain(
      OdometryResidual::create(increment, squareRootInformation<3>(covariance)));
  const double turned = degToRad(40) * 1.1 + 0.02;
  const double a[] = {0, 0, 0}, b[] = {1, 0, turned}, s[] = {0.1}, c[] = {0.02}, zero[] = {0.0};
  EXPECT_NEAR(evaluate<3>(*biased, {a, b, s, c}).norm(), 0.0, 1e-12);
  const Eigen::Vector3d unbiased = evaluate<3>(*biased, {a, b, zero, zero});
  EXPECT_NEAR(unbiased.z(), (turned - degToRad(40)) / 0.1, 1e-12);
  EXPECT_NEAR((unbiased - evaluate<3>(*plain, {a, b})).norm(), 0.0, 1e-12);
}

// Robot at (1, 2) facing +y (90 deg); landmark at (1, 4) is 2 m straight ahead: (2, 0) in the
// robot frame. Measured (1.9, 0.1): raw residual (0.1, -0.1).
TEST(SmoothFactors, PointResidualIsTheWhitenedRobotFrameError)
{
  const Eigen::Matrix2d covariance = nonDiagonal2();
  const std::unique_ptr<ceres::CostFunction> f(
      PointObservationResidual::create({1.9, 0.1}, squareRootInformation<2>(covariance)));
  const double pose[] = {1, 2, degToRad(90)}, point[] = {1, 4};
  const Eigen::Vector2d residual = evaluate<2>(*f, {pose, point});
  const Eigen::Vector2d raw(0.1, -0.1);
  EXPECT_NEAR(residual.squaredNorm(), raw.dot(covariance.inverse() * raw), 1e-12);
}

// Robot at (1, 2) facing +y; the wall x = 3 (world rho 3, alpha 0) lies 2 m to its right:
// robot-frame rho = 3 - 1 = 2, alpha = 0 - 90 deg = -90 deg. Measured (2.1, -88 deg): raw
// residual (-0.1, -2 deg). The same wall written (rho -3, alpha 180 deg) must give the same.
TEST(SmoothFactors, LineResidualIsTheWhitenedRobotFrameErrorForBothWritingsOfTheLine)
{
  const Eigen::Matrix2d covariance = nonDiagonal2();
  const std::unique_ptr<ceres::CostFunction> f(LineObservationResidual::create(
      {2.1, degToRad(-88)}, squareRootInformation<2>(covariance)));
  const double pose[] = {1, 2, degToRad(90)};
  const double line[] = {3, 0}, flipped[] = {-3, degToRad(180)};
  const Eigen::Vector2d raw(-0.1, degToRad(-2));
  const double expected = raw.dot(covariance.inverse() * raw);
  EXPECT_NEAR(evaluate<2>(*f, {pose, line}).squaredNorm(), expected, 1e-12);
  EXPECT_NEAR(evaluate<2>(*f, {pose, flipped}).squaredNorm(), expected, 1e-12);
}

// Robot at (4, 0) facing +x sees the wall x = 3 behind it: world (3, 0) gives robot-frame
// (-1, 0), i.e. rho 1 at alpha 180 deg, which is what the sonar measures.
TEST(SmoothFactors, LineSeenFromItsFarSideIsMatchedWithPositiveRho)
{
  const std::unique_ptr<ceres::CostFunction> f(LineObservationResidual::create(
      {1.0, degToRad(180)}, Eigen::Matrix2d::Identity()));
  const double pose[] = {4, 0, 0}, line[] = {3, 0};
  EXPECT_NEAR(evaluate<2>(*f, {pose, line}).norm(), 0.0, 1e-12);
}

TEST(SmoothFactors, AutomaticJacobiansMatchNumericOnes)
{
  const double a[] = {0.3, -0.7, 0.4}, b[] = {1.2, 0.1, 1.3};
  expectJacobiansMatchNumeric<OdometryResidual, 3, 3, 3>(
      OdometryResidual({0.8, 0.5, 0.9}, squareRootInformation<3>(nonDiagonal3())), a, b);
  const double point[] = {2.5, 1.5};
  expectJacobiansMatchNumeric<PointObservationResidual, 2, 3, 2>(
      PointObservationResidual({1.9, 0.2}, squareRootInformation<2>(nonDiagonal2())), a, point);
  const double line[] = {3.0, 0.3};
  expectJacobiansMatchNumeric<LineObservationResidual, 2, 3, 2>(
      LineObservationResidual({2.5, -0.2}, squareRootInformation<2>(nonDiagonal2())), a, line);
}

TEST(SmoothFactors, AngleManifoldWrapsPlusAndTakesTheShortWayInMinus)
{
  const std::unique_ptr<ceres::Manifold> manifold(newPoseManifold());
  EXPECT_EQ(manifold->AmbientSize(), 3);
  EXPECT_EQ(manifold->TangentSize(), 3);
  const double x[] = {1, 2, degToRad(170)}, delta[] = {0.5, -0.5, degToRad(20)};
  double sum[3];
  ASSERT_TRUE(manifold->Plus(x, delta, sum));
  EXPECT_DOUBLE_EQ(sum[0], 1.5);
  EXPECT_DOUBLE_EQ(sum[1], 1.5);
  EXPECT_NEAR(sum[2], degToRad(-170), 1e-12);  // 190 deg wrapped
  double back[3];
  ASSERT_TRUE(manifold->Minus(sum, x, back));
  EXPECT_NEAR(back[2], degToRad(20), 1e-12);  // not -340 deg
}

// The smoother's factors and the EKF evaluate one model (core/measurement_models.h): at random
// states, robots on both sides of the lines and predicted angles across +-pi, a factor's
// residual with unit information is the EKF's negated innovation, and its automatic Jacobians
// are the EKF's dh/dx and dh/dy.
TEST(SmoothFactors, ResidualsAndJacobiansAreTheEkfsAtRandomStates)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> position(-5.0, 5.0), angle(-kPi, kPi), noise(-0.05, 0.05);
  int farSide = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    const double pose[] = {position(rng), position(rng), angle(rng)};
    const Eigen::Vector3d robot(pose[0], pose[1], pose[2]);
    for (const bool isLine : {false, true})
    {
      const double landmark[] = {position(rng), isLine ? angle(rng) : position(rng)};
      const Eigen::Vector2d parameters(landmark[0], landmark[1]);
      const slam::PredictedMeasurement ekf =
          isLine ? slam::predictLine(robot, parameters) : slam::predictPoint(robot, parameters);
      if (isLine && ekf.h.x() < 1e-3) continue;  // on the line: no side to be on
      farSide += isLine && models::lineInRobotFrame<double>(robot, parameters).x() < 0;
      Eigen::Vector2d z = ekf.h + Eigen::Vector2d(noise(rng), noise(rng));
      if (isLine) z = Eigen::Vector2d(z.x(), wrapToPi(z.y()));
      const std::unique_ptr<ceres::CostFunction> f(
          isLine ? LineObservationResidual::create(z, Eigen::Matrix2d::Identity())
                 : PointObservationResidual::create(z, Eigen::Matrix2d::Identity()));
      const double* blocks[] = {pose, landmark};
      Eigen::Vector2d residual;
      Eigen::Matrix<double, 2, 3, Eigen::RowMajor> byPose;
      Eigen::Matrix<double, 2, 2, Eigen::RowMajor> byLandmark;
      double* jacobians[] = {byPose.data(), byLandmark.data()};
      ASSERT_TRUE(f->Evaluate(blocks, residual.data(), jacobians));
      EXPECT_LT((residual + slam::innovation(isLine, z, ekf.h)).norm(), 1e-12);
      EXPECT_LT((byPose - ekf.dhByRobot).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((byLandmark - ekf.dhByLandmark).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  EXPECT_GT(farSide, 50);  // the flip to rho >= 0 was compared too
}

// A raw reading's factor is the EKF's predicted reading (predictReading: predictWallRange or
// predictRange times 1 + k) against the range, over sigma. Robot (1, 2, 90 deg), transducer
// mounted at (0.2, 0.1): in the world it is at (1 - 0.1, 2 + 0.2) = (0.9, 2.2).
//  - The wall x = 5 (rho 5, alpha 0) is 5 - 0.9 = 4.1 away; with k = 0.01 it reads 4.141, and
//    a measured 4.2 with sigma 0.05 leaves (4.141 - 4.2) / 0.05 = -1.18.
//  - The cylinder of centre (3.9, 6.2), radius 0.3 is |(3, 4)| - 0.3 = 4.7 away; with
//    k = -0.004 it reads 4.6812, and a measured 4.65 with sigma 0.02 leaves 1.56.
// The Jacobians are the EKF's (1 + k) dh / dx over sigma, and d / dk = d / sigma.
TEST(SmoothFactors, ReadingResidualsAreTheEkfsPredictedReadingsAtAHandGeometry)
{
  const double pose[] = {1.0, 2.0, degToRad(90)};
  const Eigen::Vector3d robot(pose[0], pose[1], pose[2]);
  const Eigen::Vector2d mount(0.2, 0.1);
  {
    const double line[] = {5.0, 0.0}, k[] = {0.01};
    const std::unique_ptr<ceres::CostFunction> f(WallReadingResidual::create(mount, 4.2, 0.05));
    const double* blocks[] = {pose, line, k};
    double residual = 0;
    Eigen::Matrix<double, 1, 3, Eigen::RowMajor> byPose;
    Eigen::Matrix<double, 1, 2, Eigen::RowMajor> byLine;
    double byK = 0;
    double* jacobians[] = {byPose.data(), byLine.data(), &byK};
    ASSERT_TRUE(f->Evaluate(blocks, &residual, jacobians));
    EXPECT_NEAR(residual, -1.18, 1e-12);
    const slam::PredictedRange ekf = slam::predictWallRange(robot, Eigen::Vector2d(5.0, 0.0), mount);
    EXPECT_NEAR(ekf.h, 4.1, 1e-12);
    EXPECT_NEAR(residual, (ekf.h * 1.01 - 4.2) / 0.05, 1e-12);
    EXPECT_LT((byPose - 1.01 * ekf.dhByRobot / 0.05).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((byLine - 1.01 * ekf.dhByLandmark / 0.05).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(byK, 4.1 / 0.05, 1e-12);
  }
  {
    const double centre[] = {3.9, 6.2}, radius[] = {0.3}, k[] = {-0.004};
    const std::unique_ptr<ceres::CostFunction> f(PointReadingResidual::create(mount, 4.65, 0.02));
    const double* blocks[] = {pose, centre, radius, k};
    double residual = 0;
    Eigen::Matrix<double, 1, 3, Eigen::RowMajor> byPose;
    Eigen::Matrix<double, 1, 2, Eigen::RowMajor> byCentre;
    double byRadius = 0, byK = 0;
    double* jacobians[] = {byPose.data(), byCentre.data(), &byRadius, &byK};
    ASSERT_TRUE(f->Evaluate(blocks, &residual, jacobians));
    EXPECT_NEAR(residual, 1.56, 1e-12);
    const slam::PredictedRange ekf = slam::predictRange(robot, Eigen::Vector2d(3.9, 6.2), mount, 0.3);
    EXPECT_NEAR(ekf.h, 4.7, 1e-12);
    EXPECT_NEAR(residual, (ekf.h * 0.996 - 4.65) / 0.02, 1e-12);
    EXPECT_LT((byPose - 0.996 * ekf.dhByRobot / 0.02).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((byCentre - 0.996 * ekf.dhByLandmark / 0.02).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(byRadius, -0.996 / 0.02, 1e-12);
    EXPECT_NEAR(byK, 4.7 / 0.02, 1e-12);
  }
}
