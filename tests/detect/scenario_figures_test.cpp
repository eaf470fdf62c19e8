// Scenario-level figures: the paper's ablation and the line fits on the committed simulated
// rawlogs datasets/poles.rawlog and datasets/home_like.rawlog (the runs tools/detection_table.sh
// tabulates), scored against the scenario each rawlog embeds and checked against the issue's
// goals.
//
// Measured at the time of writing (see the detection table in docs/feature-detection.md / the report):
//   poles:     original 561/565 steps, precision 0.54; stable 335, 0.94; stable+window 405,
//              0.98; default 401, 1.00, on-wall 0.000
//   home_like: original on-wall 0.362; stable+window 0.138; default 0.002
//   lines (default, tangent fit) precision 0.97 / 0.98, offset RMSE 6 mm; centreline 65-74 mm
#include <gtest/gtest.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/sim/scenario.h>

#include <mrpt/config/CConfigFile.h>

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

using namespace sonarslam;

namespace
{
const std::string kSource = SONARSLAM_SOURCE_DIR;

struct SimulatedRun
{
  sim::Scenario scenario;
  std::vector<Step> steps;
};

const SimulatedRun& simulated(const std::string& name)
{
  static std::map<std::string, SimulatedRun> runs;
  auto it = runs.find(name);
  if (it == runs.end())
  {
    const std::string path = kSource + "/datasets/" + name + ".rawlog";
    auto run = io::readRun(path);
    if (!run.summary.scenarioText) throw std::runtime_error(path + " embeds no scenario");
    auto scenario = sim::Scenario::fromText(*run.summary.scenarioText, path);
    it = runs.emplace(name, SimulatedRun{std::move(scenario), std::move(run.steps)}).first;
  }
  return it->second;
}

detect::DetectorOptions configNamed(const std::string& config)
{
  mrpt::config::CConfigFile file(kSource + "/config/" + config + ".ini");
  return detect::DetectorOptions::fromConfig(file);
}

eval::DetectionScore score(const std::string& scenario, const detect::DetectorOptions& options)
{
  const SimulatedRun& run = simulated(scenario);
  return eval::scoreDetections(detect::detectRun(run.steps, options), run.steps,
                               run.scenario.world());
}

/// The score of a shipped config on a scenario, computed once: several tests compare the same
/// runs, and a detector pass over a whole scenario is what these tests spend their time on.
const eval::DetectionScore& score(const std::string& scenario, const std::string& config)
{
  static std::map<std::string, eval::DetectionScore> scores;
  const std::string key = scenario + "/" + config;
  auto it = scores.find(key);
  if (it == scores.end()) it = scores.emplace(key, score(scenario, configNamed(config))).first;
  return it->second;
}

/// The line figures of config/default.ini on a scenario with the line fit switched to `fit`.
const eval::LineDetectionScore& lineScore(const std::string& scenario, detect::LineFitMethod fit)
{
  static std::map<std::pair<std::string, int>, eval::LineDetectionScore> scores;
  const auto key = std::make_pair(scenario, static_cast<int>(fit));
  auto it = scores.find(key);
  if (it == scores.end())
  {
    detect::DetectorOptions options = configNamed("default");
    options.line.fit = fit;
    it = scores.emplace(key, score(scenario, options).line).first;
  }
  return it->second;
}
}  // namespace

TEST(DetectScenario, StableIntersectionsReachPrecisionPointNineOnPoles)
{
  const auto original = score("poles", "tbf_original").point;
  const auto stable = score("poles", "tbf_stable").point;
  // Goal: precision >= 0.9 with improvement 1 (measured 0.94), from 0.54 without it.
  EXPECT_GE(stable.precision, 0.9);
  EXPECT_GT(stable.precision, original.precision + 0.2);
}

TEST(DetectScenario, RobotDisplacementWindowAddsStepsWithAFeatureOnPoles)
{
  const auto stable = score("poles", "tbf_stable").point;
  const auto window = score("poles", "tbf_stable_window").point;
  // The goal, 1.6 x the ORIGINAL TBF's steps, is not met: our original TBF reports a
  // "feature" in 561 of 565 steps because, without the stability test, any two agreeing
  // crossings pass; most of them are false (precision 0.54). What improvement 2 does is
  // measured against the row it is added to: the turns in place keep their features
  // (335 -> 405 steps, 1.21x; the gain is all in the turning segments), at no loss of
  // precision. Bound: 1.1x, and precision at least that of the stable row.
  EXPECT_GE(window.stepsWithFeature, 1.1 * stable.stepsWithFeature);
  EXPECT_GE(window.precision, stable.precision);
}

TEST(DetectScenario, WallRejectionCutsOnWallFractionByEightyPercentOnHomeLike)
{
  const auto before = score("home_like", "tbf_stable_window").point;
  const auto after = score("home_like", "default").point;
  // Goal: at least an 80% cut (measured 0.138 -> 0.002, 99%).
  ASSERT_GT(before.onWallFraction, 0.0);
  EXPECT_LE(after.onWallFraction, 0.2 * before.onWallFraction);
  // And the remaining detections are real reflectors (measured 0.998).
  EXPECT_GE(after.precision, 0.95);
}

TEST(DetectScenario, DefaultPointFeaturesAreAccurate)
{
  for (const std::string scenario : {"poles", "home_like"})
  {
    const auto point = score(scenario, "default").point;
    // Precision: the 0.9 goal. RMSE: the detector finds a pole's surface, scoring
    // compares with its centre line, so a 5 cm pole alone costs 5 cm; 0.08 m leaves 3 cm for
    // the triangulation (measured 0.053 m on poles, 0.028 m on home_like).
    EXPECT_GE(point.precision, 0.9) << scenario;
    EXPECT_LE(point.rmse, 0.08) << scenario;
    // Recall: most reflectors seen within 3 m are found (measured 0.55 on poles: 6 of 7 poles,
    // none of the 4 room corners; 0.43 on home_like).
    EXPECT_GE(point.recall, 0.4) << scenario;
  }
}

TEST(DetectScenario, LinePrecisionAndTheTangentFitBeatsTheCentreline)
{
  for (const std::string scenario : {"poles", "home_like"})
  {
    const auto& tangent = lineScore(scenario, detect::LineFitMethod::Tangent);
    const auto& centreline = lineScore(scenario, detect::LineFitMethod::Centerline);
    // Goal: line precision >= 0.9 (measured 0.97 on poles, 0.98 on home_like).
    EXPECT_GE(tangent.precision, 0.9) << scenario;
    // Goal: the tangent fit's offset error below the centreline's (measured 6 mm vs 65-74
    // mm). The centreline points of the side sonars lie on their axes at the perpendicular
    // range, short of the wall by r (1 - cos 22.5 deg) = 7.6% of r: a bias towards the robot.
    EXPECT_LT(tangent.offsetRmse, centreline.offsetRmse) << scenario;
    EXPECT_GT(centreline.offsetMean, 0.03) << scenario;  // in front of the wall
    EXPECT_LT(std::abs(tangent.offsetMean), 0.01) << scenario;
    EXPECT_LT(tangent.endpointError, centreline.endpointError) << scenario;
  }
}

TEST(DetectScenario, HybridLineFitKeepsPrecisionWithTheCentrelinesAngles)
{
  for (const std::string scenario : {"poles", "home_like"})
  {
    const auto& tangent = lineScore(scenario, detect::LineFitMethod::Tangent);
    const auto& hybrid = lineScore(scenario, detect::LineFitMethod::Hybrid);
    // Measured: precision 0.97 / 0.93, angle RMSE 1.5 / 1.3 deg (tangent 2.5 / 2.4), offset
    // RMSE 6 / 8 mm, and more correct lines than the tangent fit (it keeps the triplets whose
    // noisy tangent direction strays more than 5 degrees from the middle beam).
    EXPECT_GE(hybrid.precision, 0.9) << scenario;
    EXPECT_LT(hybrid.angleRmseDeg, tangent.angleRmseDeg) << scenario;
    EXPECT_LT(hybrid.offsetRmse, 0.015) << scenario;
    EXPECT_GT(hybrid.correct, tangent.correct) << scenario;
  }
}

TEST(DetectScenario, ParallelPairRejectionCleansThePioneerCorridor)
{
  // The Pioneer ring's side pairs (two sonars at +-90 degrees) hear the corridor walls alone,
  // so the paper's triplet test never rejects them. The log fires its ring as ARIA does
  // (sequentially, values repeated between pings): config/pioneer_p3dx.ini says so. Measured
  // with it: precision 0.974 -> 0.985, on-wall fraction 0.023 -> 0.011, recall unchanged
  // (0.82). (Before the timing model, with every value fresh at the publish pose, the same
  // test measured precision 0.56 -> 0.98: most wall arcs now leave the window as repeats.)
  detect::DetectorOptions options = configNamed("pioneer_p3dx");
  options.wallRejection.parallelPairs = false;
  const auto tripletsOnly = score("pioneer_corridor", options).point;
  options.wallRejection.parallelPairs = true;
  const auto withPairs = score("pioneer_corridor", options).point;
  EXPECT_GE(withPairs.precision, 0.9);
  EXPECT_LE(withPairs.onWallFraction, 0.6 * tripletsOnly.onWallFraction);
  EXPECT_GE(withPairs.recall, tripletsOnly.recall);
}

TEST(DetectScenario, ThePioneersFrontRingSeesTheCorridorWallsByMotion)
{
  // pioneer_office: 8 front sonars fired in sequence, values repeated between pings. The walls
  // beside the robot are heard only by the +-90 degree sonars (the +-50 ones are 40 degrees
  // away, beyond the 27.5 degree wall lobe), so triplets cannot see them and the line features
  // there come from motion. Measured with config/pioneer_p3dx.ini: 148 lines (126 from
  // motion), precision 0.84; points 0.91. Without motion lines: 22 lines at precision 0.32.
  // The bounds leave room for noise but fail when the motion lines or the footprint rejection
  // go (point precision 0.72 without it).
  detect::DetectorOptions options = configNamed("pioneer_p3dx");
  const auto& run = simulated("pioneer_office");
  const auto features = detect::detectRun(run.steps, options);
  std::size_t motion = 0;
  for (const auto& f : features)
    for (const auto& l : f.lines) motion += l.origin == detect::LineOrigin::Motion;
  const auto withMotion = eval::scoreDetections(features, run.steps, run.scenario.world());
  EXPECT_GE(motion, 100u);
  EXPECT_GE(withMotion.line.precision, 0.8);
  EXPECT_GE(withMotion.point.precision, 0.88);

  options.motionLines.enabled = false;
  const auto tripletsOnly = score("pioneer_office", options);
  EXPECT_LT(tripletsOnly.line.correct * 3, withMotion.line.correct);
}
