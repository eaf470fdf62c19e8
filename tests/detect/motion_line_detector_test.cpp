// Lines from motion: one sonar's consecutive fresh readings along a wall make one line; a
// point reflector's readings do not.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/motion_line_detector.h>

#include <cmath>
#include <functional>

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
/// One sonar (ring index 0) facing left (+90 degrees), 0.2 m left of the robot centre; the
/// robot drives +x in steps of 0.1 m and the sonar reads `range(transducer x)` each step.
std::vector<std::vector<LineFeature>> driveAlong(const std::function<double(double)>& range,
                                                 int steps, std::vector<Pose2>* poses = nullptr,
                                                 const MotionLineOptions& options = {})
{
  MotionLineDetector detector(options, degToRad(27.5));
  std::vector<std::vector<LineFeature>> found;
  for (int k = 0; k < steps; ++k)
  {
    const Pose2 robot(0.1 * k, 0, 0);
    SonarReading reading;
    reading.sensor = 0;
    reading.robot = robot;
    reading.transducer = compose(robot, Pose2(0, 0.2, kPi / 2));
    reading.range = range(reading.transducer.x);
    reading.step = k;
    StepReadings step;
    step.echoes = {reading};
    step.fresh = {true};
    step.latest = {reading};
    found.push_back(detector.process(robot, step, {false}));
    if (poses) poses->push_back(robot);
  }
  return found;
}
}  // namespace

TEST(DetectMotionLines, AWallBesideTheRobotBecomesOneLinePerRun)
{
  // Wall y = 1: the sonar at y = 0.2 reads 0.8 m everywhere. The default run needs 4 readings
  // and 0.6 m of transducer travel: readings at x = 0 .. 0.6 (7 readings) complete the first
  // line at step 6, in the robot frame of (0.6, 0, 0): rho = 1, alpha = 90 degrees, from the
  // foot of the first reading (-0.6, 1) to the last (0, 1). The run then starts afresh, so
  // steps 7..13 make the second line at step 13 and no reading is used twice.
  std::vector<Pose2> poses;
  const auto found = driveAlong([](double) { return 0.8; }, 14, &poses);
  for (int k = 0; k < 14; ++k)
    EXPECT_EQ(found[k].size(), (k == 6 || k == 13) ? 1u : 0u) << "step " << k;
  const LineFeature& line = found[6].at(0);
  EXPECT_NEAR(line.rho, 1.0, 1e-9);
  EXPECT_NEAR(line.alpha, kPi / 2, 1e-9);
  EXPECT_EQ(line.origin, LineOrigin::Motion);
  EXPECT_EQ(line.readings, 7u);
  EXPECT_NEAR(line.endpointA.x, -0.6, 1e-9);
  EXPECT_NEAR(line.endpointA.y, 1.0, 1e-9);
  EXPECT_NEAR(line.endpointB.x, 0.0, 1e-9);
  // Covariance from 2 mm + 0.5 % (6 mm) per reading plus 1 cm/m of odometry over the run:
  // rho's standard deviation below that of one reading, alpha's well under a degree.
  EXPECT_LT(std::sqrt(line.covariance(0, 0)), 0.006);
  EXPECT_LT(std::sqrt(line.covariance(1, 1)), degToRad(1.0));
}

TEST(DetectMotionLines, ARunsHeadingErrorTurnsTheLineByTheSameAngle)
{
  // The wall y = 1 with (nearly) exact ranges, 1 cm of odometry error per metre: the readings
  // 0.1 .. 0.6 m behind the newest are off by 0.01 x their travel s_k. With correlated_odometry
  // that is one heading error of the run, which turns every older reading about the newest by
  // the same angle: the fitted line turns by it exactly, so alpha's sigma is 0.01 rad and
  // rho's (through the newest reading's foot, x = 0) zero. Counted as independent errors, the
  // six lever-arm readings average it out: alpha's information is sum_k s_k^2 / (0.01 s_k)^2
  // = 6 / 1e-4, a sigma of 0.01 / sqrt(6).
  for (const bool correlated : {true, false})
  {
    MotionLineOptions options;
    options.rangeStd = 1e-6;
    options.rangeStdFraction = 0;
    options.odometryStdPerM = 0.01;
    options.correlatedOdometry = correlated;
    const auto found = driveAlong([](double) { return 0.8; }, 7, nullptr, options);
    ASSERT_EQ(found[6].size(), 1u);
    const Eigen::Matrix2d& covariance = found[6][0].covariance;
    const double expected = correlated ? 0.01 : 0.01 / std::sqrt(6.0);
    EXPECT_NEAR(std::sqrt(covariance(1, 1)), expected, 1e-5) << "correlated " << correlated;
    EXPECT_LT(std::sqrt(covariance(0, 0)), 1e-5);
  }
}

TEST(DetectMotionLines, AnObliqueWallGivesItsDirection)
{
  // Wall through (0, 1) rising 10 degrees: the perpendicular range from (x, 0.2) is
  // (1 + x tan(10) - 0.2) cos(10). The fitted normal is 100 degrees in the robot frame.
  const double t = degToRad(10.0);
  const auto found =
      driveAlong([&](double x) { return (1.0 + x * std::tan(t) - 0.2) * std::cos(t); }, 7);
  ASSERT_EQ(found[6].size(), 1u);
  EXPECT_NEAR(found[6][0].alpha, kPi / 2 + t, 1e-9);
}

TEST(DetectMotionLines, APointReflectorGivesNoLine)
{
  // A pole at (0.3, 1.0): ranges sqrt((x - 0.3)^2 + 0.8^2) bend by up to 5 cm over the run,
  // far more than the 6 mm range noise a wall would leave: the residual test rejects it.
  const auto found =
      driveAlong([](double x) { return std::hypot(x - 0.3, 0.8); }, 7);
  for (const auto& lines : found) EXPECT_TRUE(lines.empty());
}

TEST(DetectMotionLines, ARangeJumpStartsANewRun)
{
  // A door recess 0.2 m deep from x = 0.25 to 0.45 (readings at x = 0.3, 0.4): each jump
  // (0.2 m > 0.05 m + 0.1 m of travel) starts a new run, and the run after the recess needs
  // its own 0.6 m (x = 0.5 .. 1.1), so nothing comes before step 11.
  const auto found =
      driveAlong([](double x) { return x > 0.25 && x < 0.45 ? 1.0 : 0.8; }, 12);
  for (int k = 0; k < 11; ++k) EXPECT_TRUE(found[k].empty()) << "step " << k;
  EXPECT_EQ(found[11].size(), 1u);
}

TEST(DetectMotionLines, ReadingsHeardWhileTurningOntoTheWallAreDroppedFromTheRun)
{
  // The robot ends a turn in place at (0, 0) heading -30 degrees, then drives +x along the
  // wall y = 1 in 0.1 m steps. Its left sonar (0.2 m left, facing +90) reads the wall's
  // perpendicular range each step: 1 - 0.2 cos 30 = 0.827 m from (0.1, 0.173) while turned
  // (its beam 30 degrees off the wall's normal, outside the 27.5-degree lobe: no specular
  // echo of that wall could come from it), then 0.8 m from x = 0, 0.1, ... Every range circle
  // is tangent to y = 1, but the first reading fails the lobe test, so the run fits no line.
  // With drop_off_lobe_start the run drops it once it is long enough to fit (0.6 m of travel
  // from the first reading, at x = 0.7, step 8) and the 8 readings from x = 0 to 0.7 make the
  // line rho = 1, alpha = 90 degrees in the robot frame of (0.7, 0, 0). Without it nothing
  // fits until the turned reading ages out, more than 1.5 m (max_travel_m) from the newest
  // reading: at x = 1.6 (1.50024 m from it), step 17.
  for (const bool drop : {true, false})
  {
    MotionLineOptions options;
    options.dropOffLobeStart = drop;
    MotionLineDetector detector(options, degToRad(27.5));
    int firstStep = -1;
    LineFeature first;
    for (int k = 0; k <= 20 && firstStep < 0; ++k)
    {
      const Pose2 robot = k == 0 ? Pose2(0, 0, degToRad(-30.0)) : Pose2(0.1 * (k - 1), 0, 0);
      SonarReading reading;
      reading.sensor = 0;
      reading.robot = robot;
      reading.transducer = compose(robot, Pose2(0, 0.2, kPi / 2));
      reading.range = 1.0 - reading.transducer.y;
      reading.step = std::size_t(k);
      StepReadings step;
      step.echoes = {reading};
      step.fresh = {true};
      step.latest = {reading};
      const auto lines = detector.process(robot, step, {false});
      if (!lines.empty()) firstStep = k, first = lines.front();
    }
    EXPECT_EQ(firstStep, drop ? 8 : 17) << "drop " << drop;
    if (drop)
    {
      EXPECT_EQ(first.readings, 8u);
      EXPECT_NEAR(first.rho, 1.0, 1e-9);
      EXPECT_NEAR(first.alpha, kPi / 2, 1e-9);
      EXPECT_NEAR(first.endpointA.x, -0.7, 1e-9);
    }
  }
}
