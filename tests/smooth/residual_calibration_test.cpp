// Calibration from the smoother's residuals (a log without ground truth): the redundancy
// numbers that make the residuals' squares unbiased estimates of the noise, and the iterated
// fit recovering a known odometry and range noise model that differs from the prior.

#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/residual_calibration.h>
#include "linear_odometry_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace sonarslam::smooth
{
namespace
{
/// The four walls of an 8 m x 6 m room centred on the origin, as (rho, alpha) with the room on
/// the origin's side: x = 4, y = 3, x = -4, y = -3.
const std::array<Eigen::Vector2d, 4> kWalls{Eigen::Vector2d(4, 0), Eigen::Vector2d(3, M_PI / 2),
                                            Eigen::Vector2d(4, M_PI), Eigen::Vector2d(3, -M_PI / 2)};

/// A robot driving a rectangle inside the room (straight runs of 4 cm steps, turns in place of
/// 3 degrees a step), with a ring of four sonars 0.1 m from its centre at 0, 90, 180 and -90
/// degrees; each hears the wall it faces within 20 degrees, at the perpendicular range from the
/// transducer (the smoother's wall model), read with noise of sigma `rangeSigma`; the
/// odometry errs by `odometry`'s sigmas and reads every turn 1 + `turnScaleError` times too
/// small (the robot turns dtheta (1 + s) where the odometry says dtheta). With `lineFeatures`
/// the walls ahead are line features too.
SmootherInput roomRun(const slam::OdometryNoiseModel& odometry, double rangeSigma, unsigned seed,
                      double turnScaleError = 0.0, bool lineFeatures = true)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  SmootherInput input;
  Pose2 truth(-2, -1, 0), read(-2, -1, 0);
  std::vector<Pose2> truePoses;
  const auto record = [&] {
    truePoses.push_back(truth);
    input.odometry.push_back(read);
  };
  record();
  // Two laps: 4 m, turn, 2 m, turn, 4 m, turn, 2 m, turn.
  for (int lap = 0; lap < 2; ++lap)
    for (int side = 0; side < 4; ++side)
    {
      const int steps = side % 2 == 0 ? 100 : 50;
      for (int k = 0; k < steps + 30; ++k)
      {
        const bool turning = k >= steps;
        const double distance = turning ? 0.0 : 0.04, turn = turning ? 3.0 * M_PI / 180 : 0.0;
        const double sxy = odometry.sigmaXy(distance, turn), sth = odometry.sigmaTheta(distance, turn);
        truth = compose(truth, Pose2(distance + sxy * normal(rng), sxy * normal(rng),
                                     turn * (1 + turnScaleError) + sth * normal(rng)));
        read = compose(read, Pose2(distance, 0, turn));
        record();
      }
    }
  for (int i = 0; i < 4; ++i)
  {
    results::Landmark wall;
    wall.id = i + 1;
    wall.type = results::LandmarkType::Line;
    // The map the EKF would start the smoother from: each wall 3 cm off.
    wall.params = kWalls[i] + Eigen::Vector2d(0.03, 0.0);
    input.landmarks.push_back(wall);
  }
  for (std::size_t step = 0; step < truePoses.size(); ++step)
  {
    const Pose2& pose = truePoses[step];
    for (const double heading : {0.0, M_PI / 2, M_PI, -M_PI / 2})
    {
      const Pose2 mount(0.1 * std::cos(heading), 0.1 * std::sin(heading), heading);
      const Pose2 transducer = compose(pose, mount);
      for (int i = 0; i < 4; ++i)
      {
        if (std::abs(angleDifference(kWalls[i].y(), transducer.phi)) > 20 * M_PI / 180) continue;
        results::ReadingUpdate reading;
        reading.step = step;
        reading.landmarkId = i + 1;
        reading.type = results::LandmarkType::Line;
        reading.transducer = mount;
        const double range = kWalls[i].x() - (transducer.x * std::cos(kWalls[i].y()) +
                                              transducer.y * std::sin(kWalls[i].y()));
        reading.range = range + rangeSigma * normal(rng);
        reading.sigma = rangeSigma;
        input.readings.push_back(reading);
      }
    }
    // And the walls ahead of it as line features (what a triplet gives: the wall in the robot
    // frame, (rho - x cos(alpha) - y sin(alpha), alpha - theta), direction to 1 degree), which
    // see the heading the ranges do not.
    for (int i = 0; i < 4 && lineFeatures; ++i)
    {
      if (std::abs(angleDifference(kWalls[i].y(), pose.phi)) > 20 * M_PI / 180) continue;
      results::Association line;
      line.step = step;
      line.landmarkId = i + 1;
      line.type = results::LandmarkType::Line;
      const double sigmaRho = 0.02, sigmaAlpha = M_PI / 180;
      line.measurement = Eigen::Vector2d(
          kWalls[i].x() - pose.x * std::cos(kWalls[i].y()) - pose.y * std::sin(kWalls[i].y()) +
              sigmaRho * normal(rng),
          wrapToPi(kWalls[i].y() - pose.phi + sigmaAlpha * normal(rng)));
      line.covariance = Eigen::Vector2d(sigmaRho * sigmaRho, sigmaAlpha * sigmaAlpha).asDiagonal();
      input.associations.push_back(line);
    }
  }
  // The smoother starts from dead reckoning, as from a poor EKF.
  input.initialPoses = input.odometry;
  input.odometryNoise = odometry;
  return input;
}

/// The test robot's odometry noise.
slam::OdometryNoiseModel robotModel() { return testing::linearOdometryModel(0.03, 0.05, 0.02, 1e-4, 1e-4); }

SmootherOptions plainLeastSquares()
{
  SmootherOptions options;
  options.loss = RobustLoss::None;  // the noise is Gaussian: nothing to be robust against
  options.landmarkCovariance = false;
  options.estimateOdometryBias = false;  // the odometry as read (calibrateFromSmoother turns it on)
  return options;
}

TEST(SmootherResiduals, RedundanciesMakeTheSquaredResidualsUnbiased)
{
  // Solved with the true weights, a residual's expected square is sigma^2 (1 - h): the sum of
  // e^2 / sigma^2 over a group is the sum of its redundancies (up to the draws' spread), not
  // its count. The fit absorbs much here (about 1000 pose parameters for 2300 residual
  // components), so the uncorrected ratio is far below 1.
  const slam::OdometryNoiseModel model = robotModel();
  const double rangeSigma = 0.01;
  const SmootherInput input = roomRun(model, rangeSigma, 3, 0.0, false);
  SmootherResiduals residuals;
  smoothRun(input, plainLeastSquares(), &residuals);
  ASSERT_EQ(residuals.increments.size(), input.odometry.size() - 1);
  ASSERT_EQ(residuals.readings.size(), input.readings.size());

  double squared = 0, redundancy = 0, components = 0;
  for (const IncrementResidual& r : residuals.increments)
  {
    const Pose2 increment = between(input.odometry[r.step - 1], input.odometry[r.step]);
    const Eigen::Vector3d sigma =
        model.incrementCovariance(increment.x, increment.y, increment.phi).diagonal().cwiseSqrt();
    squared += r.error.cwiseQuotient(sigma).squaredNorm();
    redundancy += r.redundancy.sum();
    components += 3;
    for (int j = 0; j < 3; ++j) EXPECT_TRUE(r.redundancy[j] >= 0 && r.redundancy[j] <= 1);
  }
  EXPECT_NEAR(squared / redundancy, 1.0, 0.12);

  EXPECT_LT(squared / components, 0.8);

  double readingSquared = 0, readingRedundancy = 0;
  for (const ReadingResidual& r : residuals.readings)
  {
    readingSquared += r.error * r.error / (rangeSigma * rangeSigma);
    readingRedundancy += r.redundancy;
  }
  EXPECT_NEAR(readingSquared / readingRedundancy, 1.0, 0.12);

  // The trace of the hat matrix is the number of free parameters (3 per pose but the fixed
  // first, 2 per wall, the range scale error k): what the groups do not keep, their priors
  // (k's) keep at most 1 of.
  const double parameters = 3.0 * (input.odometry.size() - 1) + 2 * 4 + 1;
  const double total = components + static_cast<double>(residuals.readings.size()) + 1;
  EXPECT_LE(redundancy + readingRedundancy, total - parameters + 1e-6);
  EXPECT_GE(redundancy + readingRedundancy, total - parameters - 1 - 1e-6);
}

TEST(SmootherCalibration, RecoversTheOdometryAndRangeNoiseOfALogWithoutTruth)
{
  // The robot's position noise is twice the prior's and its range noise five times; its turns
  // are 3 % larger than the odometry reads (an uncalibrated wheelbase). The iterated fit on the
  // smoother's residuals finds the position noise within the spread of a 1300-step log, the
  // range noise within 10 %, and the turn scale error (the smoother estimates it: to about
  // 0.003 from eight turns whose random error is 0.8 degrees each). The sonars and the line
  // features (1 degree) see each heading increment's error only through the path: the fit
  // leaves under 2 % of its variance, fewer than 20 degrees of freedom in all, and the heading
  // sigmas stay the prior's, said so, rather than drifting to 0 over the rounds.
  const slam::OdometryNoiseModel truth = robotModel();
  const double rangeSigma = 0.01, turnScaleError = 0.03;
  SmootherInput input = roomRun(truth, rangeSigma, 5, turnScaleError);
  slam::OdometryNoiseModel prior = truth;
  prior.sigmaXyPerM /= 2, prior.sigmaThetaPerRad /= 2, prior.sigmaThetaPerM /= 2;
  input.odometryNoise = prior;
  RangeNoiseModel rangePrior;
  rangePrior.stdM = 0.002;
  rangePrior.stdFraction = 0.0;
  SmootherOptions options = plainLeastSquares();
  options.turnScalePriorStd = 0.1;  // the wheelbase is uncalibrated
  const SmootherCalibration fit = calibrateFromSmoother(input, options, rangePrior, 12);
  EXPECT_TRUE(fit.converged);
  EXPECT_TRUE(fit.odometry.estimated[0]);
  EXPECT_NEAR(fit.odometry.model.sigmaXyPerM, truth.sigmaXyPerM, 0.15 * truth.sigmaXyPerM);
  EXPECT_NEAR(fit.odometry.turnScaleError, turnScaleError, 0.01);
  for (const int k : {1, 2})
  {
    EXPECT_FALSE(fit.odometry.estimated[k]) << k;
    EXPECT_LT(fit.odometry.degreesOfFreedom[k], 20.0) << k;
  }
  EXPECT_EQ(fit.odometry.model.sigmaThetaPerRad, prior.sigmaThetaPerRad);
  EXPECT_EQ(fit.odometry.model.sigmaThetaPerM, prior.sigmaThetaPerM);
  ASSERT_TRUE(fit.range);
  // The readings' ranges are 1-6 m: the model's sigma there, whatever the split of a and b.
  for (const double range : {1.5, 3.0, 5.0})
    EXPECT_NEAR(fit.range->model.sigma(range, results::LandmarkType::Line), rangeSigma, 0.1 * rangeSigma)
        << "at " << range << " m";
  EXPECT_NEAR(fit.range->normalisedErrorFitted, 1.0, 0.1);
  EXPECT_GT(fit.range->normalisedErrorPrior, 10.0);  // (0.01 / 0.002)^2 = 25, less what k absorbs

  // The same fit taking the smoother's increments as the truth (no redundancy): the position
  // sigma comes out far too small, what the correction is for.
  options.estimateOdometryBias = true;
  SmootherResiduals residuals;
  input.odometryNoise = fit.odometry.model;
  for (auto& reading : input.readings) reading.sigma = rangeSigma;
  smoothRun(input, options, &residuals);
  for (auto& r : residuals.increments) r.redundancy = Eigen::Vector3d::Ones();
  const OdometryCalibration naive =
      calibrateOdometryNoiseFromResiduals(input.odometry, residuals.increments, prior);
  EXPECT_LT(naive.model.sigmaXyPerM, 0.5 * truth.sigmaXyPerM);
}

TEST(SmootherCalibration, TooFewReadingsKeepThePriorsRangeNoise)
{
  // A log of 20 readings says too little of their noise (30 are needed): the prior's terms,
  // exactly, with the count that was too small (a short real log, the Udacity one's 24 wall
  // readings, still calibrates its odometry).
  const SmootherInput input = roomRun(robotModel(), 0.01, 7);
  SmootherResiduals residuals;
  smoothRun(input, plainLeastSquares(), &residuals);
  residuals.readings.resize(20);
  RangeNoiseModel prior;
  prior.stdM = 0.02, prior.stdFraction = 0.003, prior.pointExtraM = 0.01;
  const RangeCalibration kept = calibrateRangeNoise(input.readings, residuals.readings, prior);
  EXPECT_EQ(kept.model.stdM, prior.stdM);
  EXPECT_EQ(kept.model.stdFraction, prior.stdFraction);
  EXPECT_EQ(kept.model.pointExtraM, prior.pointExtraM);
  EXPECT_EQ(kept.wallReadings + kept.pointReadings, 0u);
  EXPECT_EQ(kept.wallReadingsSeen + kept.pointReadingsSeen, 20u);
  EXPECT_EQ(kept.outliers, 0u);
  // A residual of a reading the run does not have.
  residuals.readings.back().row = input.readings.size();
  EXPECT_THROW(calibrateRangeNoise(input.readings, residuals.readings, RangeNoiseModel{}),
               CalibrationError);
}

}  // namespace
}  // namespace sonarslam::smooth
