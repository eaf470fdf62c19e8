// Trajectory metrics on hand-computed cases.

#include <sonarslam/core/angle.h>
#include <sonarslam/eval/trajectory_metrics.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace sonarslam;
using namespace sonarslam::eval;

namespace
{
// A 2 m x 1 m rectangle sampled every 0.1 m (heading along the path).
std::vector<Pose2> rectangle()
{
  std::vector<Pose2> path;
  Pose2 p(0, 0, 0);
  for (int leg = 0; leg < 4; ++leg)
  {
    for (int k = 0; k < (leg % 2 == 0 ? 20 : 10); ++k) path.push_back(p = compose(p, Pose2(0.1, 0, 0)));
    p = compose(p, Pose2(0, 0, kPi / 2));
  }
  return path;
}

std::vector<Pose2> transformed(const std::vector<Pose2>& path, const Pose2& motion)
{
  std::vector<Pose2> out;
  for (const auto& p : path) out.push_back(compose(motion, p));
  return out;
}
}  // namespace

TEST(EvalTrajectoryMetrics, FinalPoseErrorIsPerAxisInMmAndDegrees)
{
  const std::vector<Pose2> truth{Pose2(0, 0, 0), Pose2(1, 2, 0.1)};
  const std::vector<Pose2> estimate{Pose2(0, 0, 0), Pose2(1.2187, 1.7166, 0.1 + degToRad(9.6))};
  const FinalPoseError e = finalPoseError(estimate, truth);
  EXPECT_NEAR(e.xMm, 218.7, 1e-6);
  EXPECT_NEAR(e.yMm, 283.4, 1e-6);
  EXPECT_NEAR(e.thetaDeg, 9.6, 1e-9);
}

TEST(EvalTrajectoryMetrics, FinalPoseErrorAnchorsTheStartPoses)
{
  // The same trajectory written in another frame (start pose rotated and moved) has no error.
  const auto truth = rectangle();
  const auto estimate = transformed(truth, Pose2(3, -1, 0.7));
  const FinalPoseError e = finalPoseError(estimate, truth);
  EXPECT_NEAR(e.xMm, 0, 1e-6);
  EXPECT_NEAR(e.yMm, 0, 1e-6);
  EXPECT_NEAR(e.thetaDeg, 0, 1e-9);
}

TEST(EvalTrajectoryMetrics, AteRemovesARigidMotionButNotAShape)
{
  const auto truth = rectangle();
  // A rigid motion is aligned away entirely.
  EXPECT_NEAR(absoluteTrajectoryRmse(transformed(truth, Pose2(0.5, 0.3, -0.4)), truth), 0.0, 1e-12);
  const Pose2 align = alignPositions(transformed(truth, Pose2(0.5, 0.3, -0.4)), truth);
  EXPECT_NEAR(align.phi, 0.4, 1e-12);
  // Shifting every second pose by +-5 cm in y cannot be aligned away: the RMSE is 5 cm
  // (the mean shift is zero when the count is even, and a rotation only adds error).
  auto noisy = truth;
  for (std::size_t i = 0; i < noisy.size(); ++i) noisy[i].y += (i % 2 == 0 ? 0.05 : -0.05);
  EXPECT_NEAR(absoluteTrajectoryRmse(noisy, truth), 0.05, 2e-3);
}

TEST(EvalTrajectoryMetrics, RpeOfAConstantHeadingDriftPerMetre)
{
  // An estimate that turns 1 degree more per metre than the truth on a straight line: every
  // 1 m segment has a 1 degree rotational error and a translational error of about
  // 0.5 m * 1 deg = 8.7 mm (the lateral offset of an arc bending 1 degree over 1 m).
  std::vector<Pose2> truth, estimate;
  Pose2 e(0, 0, 0);
  for (int k = 0; k <= 100; ++k)
  {
    truth.push_back(Pose2(0.05 * k, 0, 0));
    estimate.push_back(e);
    e = compose(e, Pose2(0.05, 0, degToRad(1.0) * 0.05));
  }
  const RelativePoseError rpe = relativePoseError(estimate, truth, 1.0);
  EXPECT_EQ(rpe.pairs, 81u);  // poses 0..80 have a pose 1 m (20 steps) ahead
  EXPECT_NEAR(rpe.rotationRmseDeg, 1.0, 1e-9);
  EXPECT_NEAR(rpe.translationRmse, 0.5 * degToRad(1.0), 5e-4);
}

TEST(EvalTrajectoryMetrics, MismatchedOrEmptyTrajectoriesAreErrors)
{
  EXPECT_THROW(absoluteTrajectoryRmse({}, {}), std::invalid_argument);
  EXPECT_THROW(finalPoseError({Pose2()}, {Pose2(), Pose2()}), std::invalid_argument);
}
