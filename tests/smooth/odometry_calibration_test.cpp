// The odometry noise calibration: recovering a known noise model and turn scale error from
// odometry generated with them, the maximum-likelihood property of the fit, and bad input.

#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/odometry_calibration.h>
#include "linear_odometry_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sonarslam::smooth
{
namespace
{
/// A reference path of straight runs and turns in place (as the simulated robots drive), and
/// odometry whose increments err by the model's sigmas and read every turn `turnScale` too
/// large: the reference turns by dtheta (1 + turnScaleError) where the odometry says dtheta,
/// and by headingDrift x d more over a forward increment d (unequal wheel radii).
struct NoisyOdometry
{
  std::vector<Pose2> reference, odometry;
};

NoisyOdometry simulate(const slam::OdometryNoiseModel& model, double turnScaleError,
                       std::size_t steps, unsigned seed, double headingDrift = 0.0,
                       double stepScale = 1.0)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  NoisyOdometry out;
  Pose2 reference(0, 0, 0), odometry(0, 0, 0);
  out.reference.push_back(reference);
  out.odometry.push_back(odometry);
  for (std::size_t k = 0; k < steps; ++k)
  {
    // 40 steps of 4 cm, then 30 steps turning 3 degrees in place, then a short stop (each
    // step stepScale times that: a log rate 1 / stepScale times as high).
    const std::size_t phase = k % 80;
    double distance = 0, turn = 0;
    if (phase < 40)
      distance = 0.04 * stepScale;
    else if (phase < 70)
      turn = 3.0 * M_PI / 180 * stepScale;
    const double sigmaXy = model.sigmaXy(distance, turn), sigmaTheta = model.sigmaTheta(distance, turn);
    const bool standing = distance == 0 && turn == 0;
    const Pose2 read(distance, 0, turn);
    const Pose2 actual(distance + (standing ? 0 : sigmaXy * normal(rng)),
                       standing ? 0 : sigmaXy * normal(rng),
                       turn * (1 + turnScaleError) + headingDrift * distance +
                           (standing ? 0 : sigmaTheta * normal(rng)));
    odometry = compose(odometry, read);
    reference = compose(reference, actual);
    out.odometry.push_back(odometry);
    out.reference.push_back(reference);
  }
  return out;
}

/// The simulated odometry's noise.
slam::OdometryNoiseModel truthModel() { return testing::linearOdometryModel(0.008, 0.02, 0.03, 2e-4, 3e-4); }

/// A prior away from the truth (config/default.ini's sigmas): the fit keeps the prior's growth.
slam::OdometryNoiseModel linearPrior() { return testing::linearOdometryModel(0.003, 0.005, 0.015, 3e-5, 1e-4); }

TEST(OdometryCalibration, RecoversTheModelAndTurnScaleTheOdometryWasMadeWith)
{
  // 40 000 increments: each sigma is estimated from ~15 000 or more samples, so its relative
  // standard error is below 1 %; 5 % bounds are over five standard errors.
  const auto model = truthModel();
  const auto data = simulate(model, -0.012, 40000, 7);
  const auto fit = calibrateOdometryNoise(data.odometry, data.reference, linearPrior());
  EXPECT_NEAR(fit.model.sigmaXyPerM, model.sigmaXyPerM, 0.05 * model.sigmaXyPerM);
  EXPECT_NEAR(fit.model.sigmaThetaPerRad, model.sigmaThetaPerRad, 0.05 * model.sigmaThetaPerRad);
  EXPECT_NEAR(fit.model.sigmaThetaPerM, model.sigmaThetaPerM, 0.05 * model.sigmaThetaPerM);
  // The turn-in-place steps' position errors are all floor: sigma_xy_min is estimable.
  EXPECT_NEAR(fit.model.sigmaXyMin, model.sigmaXyMin, 0.05 * model.sigmaXyMin);
  // Turn scale: 15 000 turn steps of 0.052 rad with sigma 1e-3 rad: standard error ~2e-4.
  EXPECT_NEAR(fit.turnScaleError, -0.012, 1e-3);
  EXPECT_TRUE(fit.turnsEstimated);
  // 1/8 of the steps stand still and are left out.
  EXPECT_EQ(fit.increments, 35000u);
  EXPECT_NEAR(fit.distanceM, 20000 * 0.04, 1e-6);
}

TEST(OdometryCalibration, ARandomWalkFittedAtOneRateIsTheOneAtAnother)
{
  // Odometry whose errors are a random walk (wheel slip, as the simulator's: sigma^2 per metre
  // and per radian, and position noise when turning in place), logged with increments of 4 cm
  // and 3 degrees and with a quarter of that (four times the rate). Fitted as a random walk,
  // each log gives the walk's sigmas (5 %: over five standard errors at these counts); fitted
  // as linear, the sigma per metre of the faster log is twice the slower's (sqrt(4): the
  // linear model's sigma is per increment), so a linear model holds at its log's rate only.
  slam::OdometryNoiseModel walk;
  walk.growth = slam::OdometryNoiseGrowth::RandomWalk;
  walk.sigmaXyPerM = 0.004, walk.sigmaXyPerRad = 0.003, walk.sigmaThetaPerRad = 0.006;
  walk.sigmaThetaPerM = 0.008, walk.sigmaXyMin = 1e-6, walk.sigmaThetaMin = 1e-6;
  // Linear, with the same terms (no floor to take up the short increments' noise).
  slam::OdometryNoiseModel linearPrior = walk;
  linearPrior.growth = slam::OdometryNoiseGrowth::Linear;
  slam::OdometryNoiseModel walkPrior = walk;
  walkPrior.sigmaXyPerM *= 2, walkPrior.sigmaXyPerRad /= 2, walkPrior.sigmaThetaPerRad *= 2;
  walkPrior.sigmaThetaPerM /= 2;
  double linearPerM[2];
  for (int k = 0; k < 2; ++k)
  {
    const double scale = k == 0 ? 1.0 : 0.25;
    const auto data = simulate(walk, 0.0, 40000, 21 + k, 0.0, scale);
    const auto fit = calibrateOdometryNoise(data.odometry, data.reference, walkPrior);
    EXPECT_EQ(fit.model.growth, slam::OdometryNoiseGrowth::RandomWalk);
    EXPECT_NEAR(fit.model.sigmaXyPerM, walk.sigmaXyPerM, 0.05 * walk.sigmaXyPerM) << scale;
    EXPECT_NEAR(fit.model.sigmaXyPerRad, walk.sigmaXyPerRad, 0.05 * walk.sigmaXyPerRad) << scale;
    EXPECT_NEAR(fit.model.sigmaThetaPerRad, walk.sigmaThetaPerRad, 0.05 * walk.sigmaThetaPerRad) << scale;
    EXPECT_NEAR(fit.model.sigmaThetaPerM, walk.sigmaThetaPerM, 0.05 * walk.sigmaThetaPerM) << scale;
    EXPECT_NEAR(fit.normalisedErrorFitted, 3.0, 0.03) << scale;
    linearPerM[k] = calibrateOdometryNoise(data.odometry, data.reference, linearPrior).model.sigmaXyPerM;
  }
  EXPECT_NEAR(linearPerM[1] / linearPerM[0], 2.0, 0.1);
}

TEST(OdometryCalibration, TheTurnScalesStandardErrorIsItsSpreadOverLogsOfTheRobot)
{
  // The path's turn steps (3 of every 8 increments, 3 degrees each) have heading sigma
  // b |dtheta| (b = sigma_theta_per_rad; 1e-3 rad, above the floor) and no forward travel, its
  // straight steps no turn: the information on s is the turn steps' dtheta^2 / (b dtheta)^2 =
  // 1 / b^2 each, so its standard error is b / sqrt(n), n the turn steps, under the fitted b.
  const auto model = truthModel();
  {
    const auto data = simulate(model, -0.012, 40000, 7);
    const auto fit = calibrateOdometryNoise(data.odometry, data.reference, linearPrior());
    EXPECT_NEAR(fit.turnScaleErrorSigma, fit.model.sigmaThetaPerRad / std::sqrt(15000.0), 1e-9);
  }
  // And it is what the estimate spreads by: 40 logs of 4000 steps (1500 turn steps: b / 38.7
  // = 5.2e-4). The sample standard deviation of 40 estimates is within 30 % of the true one
  // with probability above 99 % (its relative standard error is 1 / sqrt(2 x 39) = 11 %).
  double sum = 0, squares = 0, standardError = 0;
  const int logs = 40;
  for (int seed = 0; seed < logs; ++seed)
  {
    const auto data = simulate(model, -0.012, 4000, 100 + seed);
    const auto fit = calibrateOdometryNoise(data.odometry, data.reference, linearPrior());
    sum += fit.turnScaleError;
    squares += fit.turnScaleError * fit.turnScaleError;
    standardError += fit.turnScaleErrorSigma / logs;
  }
  const double mean = sum / logs;
  const double spread = std::sqrt((squares - logs * mean * mean) / (logs - 1));
  EXPECT_NEAR(standardError, model.sigmaThetaPerRad / std::sqrt(1500.0), 0.05 * standardError);
  EXPECT_NEAR(spread / standardError, 1.0, 0.3) << "spread " << spread << ", standard error " << standardError;
  EXPECT_NEAR(mean, -0.012, 3 * standardError / std::sqrt(double(logs)));
}

TEST(OdometryCalibration, RecoversTheHeadingDriftOfUnequalWheels)
{
  // The reference curves by 0.005 rad per metre the odometry reads as straight (and every
  // turn 1.2 % too small). 20 000 straight steps of 4 cm with heading sigma 0.03 x 0.04 =
  // 1.2e-3 rad: the drift's standard error is 1.2e-3 / (sqrt(20 000) x 0.04) = 2.1e-4 rad/m,
  // and the bound 1e-3 is nearly five of them. The turn scale and the sigmas are recovered as
  // without the drift (the test above).
  const auto model = truthModel();
  const auto data = simulate(model, -0.012, 40000, 11, 0.005);
  const auto fit = calibrateOdometryNoise(data.odometry, data.reference, linearPrior());
  EXPECT_NEAR(fit.headingDrift, 0.005, 1e-3);
  EXPECT_NEAR(fit.turnScaleError, -0.012, 1e-3);
  EXPECT_NEAR(fit.model.sigmaThetaPerM, model.sigmaThetaPerM, 0.05 * model.sigmaThetaPerM);
  // Without drift in the odometry the fit finds none.
  const auto straight = simulate(model, -0.012, 40000, 11);
  EXPECT_NEAR(calibrateOdometryNoise(straight.odometry, straight.reference,
                                     linearPrior())
                  .headingDrift,
              0.0, 1e-3);
}

TEST(OdometryCalibration, TheFittedModelExplainsTheErrorsWithThreeDegreesOfFreedom)
{
  // At the maximum of the likelihood over a sigma's scale, the mean normalised squared error
  // of the components it scales is exactly their count: 3 per increment in all (two position
  // components, one heading). The prior, four times too small, gives about 16 times that.
  const auto model = truthModel();
  const auto data = simulate(model, 0.0, 8000, 3);
  slam::OdometryNoiseModel prior = model;
  prior.sigmaXyPerM /= 4;
  prior.sigmaThetaPerRad /= 4;
  prior.sigmaThetaPerM /= 4;
  prior.sigmaXyMin /= 4;
  prior.sigmaThetaMin /= 4;
  const auto fit = calibrateOdometryNoise(data.odometry, data.reference, prior);
  EXPECT_NEAR(fit.normalisedErrorFitted, 3.0, 0.03);
  EXPECT_NEAR(fit.normalisedErrorPrior, 48.0, 48.0 * 0.1);
}

TEST(OdometryCalibration, ALogWithoutTurnsKeepsThePriorsTurnTerms)
{
  // A straight run says nothing about sigma_theta_per_rad or the turn scale.
  const auto model = truthModel();
  const auto data = simulate(model, 0.0, 40, 5);  // the first 40 steps: straight only
  slam::OdometryNoiseModel prior;
  const auto fit = calibrateOdometryNoise(data.odometry, data.reference, prior);
  EXPECT_FALSE(fit.turnsEstimated);
  EXPECT_DOUBLE_EQ(fit.model.sigmaThetaPerRad, prior.sigmaThetaPerRad);
  EXPECT_DOUBLE_EQ(fit.turnScaleError, 0.0);
}

TEST(OdometryCalibration, MismatchedOrDegenerateInputIsRefusedWithTheReason)
{
  const auto data = simulate(truthModel(), 0.0, 400, 1);
  auto shorter = data.reference;
  shorter.pop_back();
  try
  {
    calibrateOdometryNoise(data.odometry, shorter, {});
    FAIL() << "different lengths accepted";
  }
  catch (const CalibrationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("same steps"), std::string::npos) << e.what();
  }
  // The odometry as its own reference: nothing to fit (the likelihood has no maximum).
  EXPECT_THROW(calibrateOdometryNoise(data.odometry, data.odometry, {}), CalibrationError);
  // Less than a metre of travel.
  const std::vector<Pose2> few(data.odometry.begin(), data.odometry.begin() + 22);
  const std::vector<Pose2> fewReference(data.reference.begin(), data.reference.begin() + 22);
  EXPECT_THROW(calibrateOdometryNoise(few, fewReference, {}), CalibrationError);
}


TEST(OdometryCalibration, APriorInTheOtherGrowthIsTheSamePerIncrementAtTheLogsMedianIncrement)
{
  // A log of 4 cm straight increments, 0.05 rad turns in place and a few standing steps: the
  // median moving increment is 4 cm, the median turn 0.05 rad. Converted to a walk there, the
  // linear prior gives every such increment the sigmas it gave it; converted back, the same.
  std::vector<Pose2> odometry{{0, 0, 0}};
  const auto step = [&](double forward, double turn) {
    const Pose2& p = odometry.back();
    odometry.push_back({p.x + forward * std::cos(p.phi), p.y + forward * std::sin(p.phi), p.phi + turn});
  };
  for (int k = 0; k < 30; ++k) step(0.04, 0.0);
  for (int k = 0; k < 10; ++k) step(0.0, 0.05);
  for (int k = 0; k < 5; ++k) step(0.0, 0.0);
  const auto linear = linearPrior();  // 0.003 m/m, 0, 0.005 rad/rad, 0.015 rad/m, 3e-5 m, 1e-4 rad
  const auto walk = inGrowth(linear, slam::OdometryNoiseGrowth::RandomWalk, odometry);
  EXPECT_EQ(walk.growth, slam::OdometryNoiseGrowth::RandomWalk);
  EXPECT_NEAR(walk.sigmaXyPerM, 0.003 * std::sqrt(0.04), 1e-15);
  EXPECT_NEAR(walk.sigmaXy(0.04, 0.0), linear.sigmaXy(0.04, 0.0), 1e-15);            // 1.2e-4 m
  EXPECT_NEAR(walk.sigmaTheta(0.04, 0.0), linear.sigmaTheta(0.04, 0.0), 1e-15);      // 6e-4 rad
  EXPECT_NEAR(walk.sigmaTheta(0.0, 0.05), linear.sigmaTheta(0.0, 0.05), 1e-15);      // 2.5e-4 rad
  // The turn's position noise was the floor's: the walk's is the floor at the median turn.
  EXPECT_NEAR(walk.sigmaXy(0.0, 0.05), linear.sigmaXyMin, 1e-15);
  // The floors: the walk's noise over 1 mm driven and 1 mrad turned.
  EXPECT_NEAR(walk.sigmaXyMin, walk.sigmaXyPerM * std::sqrt(1e-3), 1e-15);
  EXPECT_NEAR(walk.sigmaThetaMin, walk.sigmaThetaPerRad * std::sqrt(1e-3), 1e-15);
  // Back to linear at the same increments: the growing terms are the prior's again, and the
  // turn's position noise is now its own term, 3e-5 m at 0.05 rad.
  const auto back = inGrowth(walk, slam::OdometryNoiseGrowth::Linear, odometry);
  EXPECT_NEAR(back.sigmaXyPerM, 0.003, 1e-15);
  EXPECT_NEAR(back.sigmaThetaPerRad, 0.005, 1e-15);
  EXPECT_NEAR(back.sigmaThetaPerM, 0.015, 1e-15);
  EXPECT_NEAR(back.sigmaXy(0.0, 0.05), 3e-5, 1e-15);
  // The same form is the prior itself.
  EXPECT_EQ(inGrowth(linear, slam::OdometryNoiseGrowth::Linear, odometry).sigmas(), linear.sigmas());
  // Without turns, the turn terms convert at 1 rad, where the forms agree.
  const std::vector<Pose2> straight(odometry.begin(), odometry.begin() + 31);
  EXPECT_NEAR(inGrowth(linear, slam::OdometryNoiseGrowth::RandomWalk, straight).sigmaThetaPerRad, 0.005, 1e-15);
}

}  // namespace
}  // namespace sonarslam::smooth
