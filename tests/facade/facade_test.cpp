// The facade as a robot uses it: observations one at a time, the pose after each ring.
//
// Expected values: the trajectory `sonarslam slam` writes for the same log (the facade runs the
// same detectors and filter on the same steps, so the numbers must be identical), and for bad
// input the library's exception naming the problem with the estimate left as it was.

#include <gtest/gtest.h>

#include <functional>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/opengl/CEllipsoid2D.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/sonarslam.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace
{
using namespace sonarslam;

const std::string kPoles = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/poles.rawlog";

std::string tempDir(const std::string& name)
{
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sonarslam_facade_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string readText(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every entry of a rawlog, in file order.
std::vector<mrpt::serialization::CSerializable::Ptr> entries(const std::string& path)
{
  mrpt::io::CFileGZInputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  std::vector<mrpt::serialization::CSerializable::Ptr> out;
  try
  {
    for (;;) out.push_back(archive.ReadObject());
  }
  catch (const mrpt::serialization::CExceptionEOF&)
  {
  }
  return out;
}

/// The poses after each step, stamped with the ring's time, as a robot loop collects them.
/// Rejected observations are counted, not fatal.
struct Collected
{
  std::vector<results::StampedPose> poses;
  std::vector<results::StampedPose> output;  ///< outputPose() after each step.
  std::size_t rejected = 0;
};

Collected feed(SonarSlam& slam, const std::vector<mrpt::serialization::CSerializable::Ptr>& log)
{
  Collected c;
  mrpt::obs::CActionCollection::Ptr action;
  for (const auto& entry : log)
  {
    const std::size_t before = slam.steps();
    double time = 0;
    try
    {
      if (auto a = std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(entry))
        action = a;
      else if (auto frame = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(entry))
      {
        slam.processActionObservation(action ? *action : mrpt::obs::CActionCollection(), *frame);
        if (auto ring = frame->getObservationByClass<mrpt::obs::CObservationRange>())
          time = mrpt::Clock::toDouble(ring->timestamp);
      }
      else if (auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation>(entry))
      {
        slam.processObservation(obs);
        time = mrpt::Clock::toDouble(obs->timestamp);
      }
    }
    catch (const ObservationError&)
    {
      ++c.rejected;
    }
    if (slam.steps() > before)
    {
      const auto pose = slam.currentPose();
      c.poses.push_back({time, Pose2(pose.mean.x(), pose.mean.y(), pose.mean.phi())});
      const mrpt::poses::CPose2D output = slam.outputPose();
      c.output.push_back({time, Pose2(output.x(), output.y(), output.phi())});
    }
  }
  return c;
}

SonarSlam defaults() { return SonarSlam(mrpt::config::CConfigFileMemory()); }

/// `sonarslam slam` on poles, run once for the tests that compare with it.
const std::string& slamCommandFolder()
{
  static const std::string folder = [] {
    const std::string out = tempDir("slam_command");
    const std::string command = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam slam --rawlog " +
                                kPoles + " --out " + out + " > " + out + "/log.txt 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << readText(out + "/log.txt");
    return out;
  }();
  return folder;
}
}  // namespace

TEST(Facade, GivesTheTrajectoryOfTheSlamCommand)
{
  SonarSlam slam = defaults();
  const Collected c = feed(slam, entries(kPoles));
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_EQ(slam.steps(), c.poses.size());
  // The same steps, detectors and filter: ekf.tum byte for byte.
  const std::string dir = tempDir("trajectory");
  results::writeTum(dir + "/facade.tum", c.poses);
  const std::string expected = readText(slamCommandFolder() + "/ekf.tum");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(readText(dir + "/facade.tum"), expected);
  // And the same map: map.json byte for byte.
  slam.saveMap(dir + "/map.json");
  EXPECT_EQ(readText(dir + "/map.json"), readText(slamCommandFolder() + "/map.json"));
}

TEST(Facade, GivesTheCalibrationTheSlamCommandReports)
{
  // poles with the heading drift estimated too: the facade's calibration() after the last step
  // is what `sonarslam slam` writes to metrics.json for the same log and configuration (the same
  // filter), and before the first step each state's prior: 0 with its initial sigma.
  const std::string ini = "[slam]\ninitial_sigma_heading_drift = 0.003\n";
  const std::string dir = tempDir("calibration");
  std::ofstream(dir + "/drift.ini") << ini;
  const std::string command = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam slam --rawlog " +
                              kPoles + " --config " + dir + "/drift.ini --out " + dir +
                              "/slam > " + dir + "/log.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << readText(dir + "/log.txt");
  mrpt::config::CConfigFileMemory config;
  config.setContent(ini);
  SonarSlam slam(config);
  const Calibration prior = slam.calibration();
  EXPECT_EQ(prior.turnScaleError, 0.0);
  EXPECT_DOUBLE_EQ(prior.turnScaleErrorSigma, 0.01);  // the defaults' initial sigmas
  EXPECT_DOUBLE_EQ(prior.headingDriftSigma, 0.003);
  EXPECT_DOUBLE_EQ(prior.rangeScaleErrorSigma, 0.005);
  ASSERT_EQ(feed(slam, entries(kPoles)).rejected, 0u);
  const Calibration c = slam.calibration();
  const auto metrics = nlohmann::json::parse(readText(dir + "/slam/metrics.json"));
  EXPECT_DOUBLE_EQ(c.turnScaleError, metrics["turn_scale_error"]["estimate"].get<double>());
  EXPECT_DOUBLE_EQ(c.turnScaleErrorSigma, metrics["turn_scale_error"]["sigma"].get<double>());
  EXPECT_DOUBLE_EQ(c.headingDriftRadPerM, metrics["heading_drift_rad_per_m"]["estimate"].get<double>());
  EXPECT_DOUBLE_EQ(c.headingDriftSigma, metrics["heading_drift_rad_per_m"]["sigma"].get<double>());
  EXPECT_DOUBLE_EQ(c.rangeScaleError, metrics["range_scale_error"]["estimate"].get<double>());
  EXPECT_DOUBLE_EQ(c.rangeScaleErrorSigma, metrics["range_scale_error"]["sigma"].get<double>());
  // Learnt, not the priors: poles' walls and poles measure the turns and the drift.
  EXPECT_LT(c.turnScaleErrorSigma, 0.5 * prior.turnScaleErrorSigma);
  EXPECT_LT(c.headingDriftSigma, 0.5 * prior.headingDriftSigma);
}

TEST(Facade, FinishRunsTheFinalMergePassOfTheSlamCommand)
{
  // config/pioneer_p3dx.ini merges walls split at doors once after the last step
  // (final_merge_line_gap_m = 2). With its walls updated by line features within 1 m of their
  // extent (its settings before session 9, whose readings carry a wall across a door and leave
  // nothing to merge here) the committed pioneer_office log's running filter holds wall
  // pieces either side of doors, and `sonarslam slam` maps fewer lines. A robot calling
  // finish() before saveMap() gets that map.json byte for byte; without finish() it keeps the
  // unmerged pieces.
  const std::string out = tempDir("finish");
  const std::string config = out + "/pieces.ini";
  {
    std::ifstream pioneer(std::string(SONARSLAM_SOURCE_DIR) + "/config/pioneer_p3dx.ini");
    std::ofstream copy(config);
    int replaced = 0;
    for (std::string line; std::getline(pioneer, line);)
    {
      if (line == "line_updates = readings") line = "line_updates = features", ++replaced;
      if (line == "line_extent_gap_m = 3.0") line = "line_extent_gap_m = 1.0", ++replaced;
      copy << line << '\n';
    }
    ASSERT_EQ(replaced, 2) << "config/pioneer_p3dx.ini changed its [slam] lines";
  }
  const std::string rawlog = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/pioneer_office.rawlog";
  const std::string command = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam slam --rawlog " +
                              rawlog + " --config " + config + " --out " + out + "/slam > " + out +
                              "/log.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << readText(out + "/log.txt");

  SonarSlam slam(config);
  const auto log = entries(rawlog);
  feed(slam, log);
  const auto lines = [&] {
    std::size_t n = 0;
    for (const auto& l : slam.landmarks()) n += l.type == results::LandmarkType::Line;
    return n;
  };
  const std::size_t before = lines();
  const std::size_t merges = slam.finish();
  EXPECT_GT(merges, 0u);
  EXPECT_EQ(lines(), before - merges);
  slam.saveMap(out + "/facade_map.json");
  EXPECT_EQ(readText(out + "/facade_map.json"), readText(out + "/slam/map.json"));
  EXPECT_EQ(slam.finish(), 0u) << "a second call merges nothing";
  // The run is over: a further ring is refused, naming finish().
  mrpt::obs::CObservation::Ptr ring;
  for (const auto& entry : log)
    if (auto r = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(entry)) ring = r;
  ASSERT_TRUE(ring);
  try
  {
    slam.processObservation(ring);
    FAIL() << "an observation after finish() was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("finish()"), std::string::npos) << e.what();
  }
}

TEST(Facade, GivesTheOutputPoseOfTheSlamCommand)
{
  // The navigation output pose a robot steers by: output.tum of `sonarslam slam` byte for byte
  // (the same [output_pose] defaults), and not the EKF's pose (poles' EKF corrections are
  // taken in at bounded rates: the two differ by millimetres at some steps).
  SonarSlam slam = defaults();
  const Collected c = feed(slam, entries(kPoles));
  const std::string dir = tempDir("output");
  results::writeTum(dir + "/facade_output.tum", c.output);
  const std::string expected = readText(slamCommandFolder() + "/output.tum");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(readText(dir + "/facade_output.tum"), expected);
  double largestGap = 0;
  for (std::size_t k = 0; k < c.poses.size(); ++k)
    largestGap = std::max(largestGap, std::hypot(c.poses[k].pose.x - c.output[k].pose.x,
                                                 c.poses[k].pose.y - c.output[k].pose.y));
  EXPECT_GT(largestGap, 0.001);
  EXPECT_EQ(slam.outputPoseResets(), 0u);
}

TEST(Facade, TheGuiObjectHoldsEveryLandmarkAndTheRobot)
{
  SonarSlam slam = defaults();
  feed(slam, entries(kPoles));
  std::size_t points = 0, lines = 0;
  for (const Landmark& l : slam.landmarks()) (l.type == results::LandmarkType::Point ? points : lines)++;
  ASSERT_GT(points, 0u);  // poles maps its poles
  mrpt::opengl::CSetOfObjects scene;
  slam.getAs3DObject(scene);
  std::size_t ellipses = 0, segments = 0;
  for (const auto& object : scene)
  {
    if (std::dynamic_pointer_cast<mrpt::opengl::CEllipsoid2D>(object)) ++ellipses;
    if (const auto l = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(object)) segments += l->size();
  }
  EXPECT_EQ(ellipses, points + 1);  // one per point landmark and the robot's
  EXPECT_EQ(segments, lines);       // one per line landmark's extent
}

TEST(Facade, CurrentPoseBeforeTheFirstStepIsTheOrigin)
{
  const SonarSlam slam = defaults();
  EXPECT_EQ(slam.steps(), 0u);
  EXPECT_EQ(slam.currentPose().mean, mrpt::poses::CPose2D(0, 0, 0));
  EXPECT_EQ(slam.outputPose(), mrpt::poses::CPose2D(0, 0, 0));
  EXPECT_TRUE(slam.landmarks().empty());
}

TEST(Facade, RejectsARingBeforeAnyOdometryAndStaysUsable)
{
  const auto log = entries(kPoles);
  // The first sonar observation of the log, handed over before any odometry.
  mrpt::obs::CObservation::Ptr firstRing;
  for (const auto& e : log)
    if ((firstRing = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(e))) break;
  ASSERT_TRUE(firstRing);
  SonarSlam slam = defaults();
  try
  {
    slam.processObservation(firstRing);
    FAIL() << "a ring before any odometry was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("before any odometry"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slam.steps(), 0u);
  // Then the whole log: exactly the trajectory of a facade that never saw the rejected ring.
  const Collected after = feed(slam, log);
  SonarSlam clean = defaults();
  const Collected expected = feed(clean, log);
  ASSERT_EQ(after.poses.size(), expected.poses.size());
  for (std::size_t k = 0; k < after.poses.size(); ++k)
    ASSERT_EQ(after.poses[k].pose, expected.poses[k].pose) << "step " << k;
}

TEST(Facade, RejectsObservationsOutOfTimeOrderAndStaysUsable)
{
  auto log = entries(kPoles);
  SonarSlam clean = defaults();
  const Collected expected = feed(clean, log);
  // A copy of an early ring (and of an early odometry reading) inserted in the middle: both are
  // older than what came before them.
  std::shared_ptr<mrpt::obs::CObservationRange> earlyRing;
  std::shared_ptr<mrpt::obs::CObservationOdometry> earlyOdometry;
  for (const auto& e : log)
  {
    if (!earlyRing) earlyRing = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(e);
    if (!earlyOdometry) earlyOdometry = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(e);
  }
  ASSERT_TRUE(earlyRing && earlyOdometry);  // poles is a log of loose observations
  log.insert(log.begin() + long(log.size() / 2), {earlyOdometry, earlyRing});
  SonarSlam slam = defaults();
  const Collected got = feed(slam, log);
  EXPECT_EQ(got.rejected, 2u);
  ASSERT_EQ(got.poses.size(), expected.poses.size());
  for (std::size_t k = 0; k < got.poses.size(); ++k)
    ASSERT_EQ(got.poses[k].pose, expected.poses[k].pose) << "step " << k;

  SonarSlam again = defaults();
  feed(again, {log.begin(), log.begin() + long(log.size() / 2)});
  try
  {
    again.processObservation(earlyRing);
    FAIL() << "a ring older than the previous one was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("time order"), std::string::npos) << e.what();
  }
}

TEST(Facade, RejectsANullObservation)
{
  SonarSlam slam = defaults();
  EXPECT_THROW(slam.processObservation(nullptr), ObservationError);
}

TEST(Facade, AnUnknownIniKeyIsAConfigurationErrorNamingIt)
{
  mrpt::config::CConfigFileMemory config("[slam]\nconfirmationz = 3\n");
  try
  {
    SonarSlam slam(config);
    FAIL() << "an unknown key was accepted";
  }
  catch (const ConfigurationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("confirmationz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SonarSlam(std::string("/nonexistent/sonarslam.ini")), ConfigurationError);
  // The shipped configuration is accepted, and gives the defaults' trajectory.
  SonarSlam fromFile(std::string(SONARSLAM_SOURCE_DIR) + "/config/default.ini");
  SonarSlam builtIn = defaults();
  const auto log = entries(kPoles);
  const auto a = feed(fromFile, log), b = feed(builtIn, log);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  EXPECT_EQ(a.poses.back().pose, b.poses.back().pose);
}

TEST(Facade, AnUnknownIniSectionIsAConfigurationErrorNamingIt)
{
  // A misspelt section would silently keep its keys' defaults: rejected, naming it.
  try
  {
    SonarSlam slam(mrpt::config::CConfigFileMemory("[slamm]\nconfirmations = 3\n"));
    FAIL() << "an unknown section was accepted";
  }
  catch (const ConfigurationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("unknown section [slamm]"), std::string::npos) << e.what();
  }
  // From a file: the message names the file too.
  const std::string ini = tempDir("ini") + "/robot.ini";
  std::ofstream(ini) << "[slam]\nconfirmations = 3\n[tbff]\nfoo = 1\n";
  try
  {
    SonarSlam slam(ini);
    FAIL() << "an unknown section was accepted";
  }
  catch (const ConfigurationError& e)
  {
    EXPECT_NE(std::string(e.what()).find(ini + ": unknown section [tbff]"), std::string::npos)
        << e.what();
  }
  // The sections of config/default.ini the facade does not read are accepted.
  EXPECT_NO_THROW(SonarSlam(mrpt::config::CConfigFileMemory("[smoother]\n[detection_scoring]\n")));
}

TEST(Facade, RejectsANonFiniteOdometryPoseAndStaysUsable)
{
  const auto log = entries(kPoles);
  SonarSlam clean = defaults();
  const Collected expected = feed(clean, log);
  // A NaN odometry reading in the middle (a copy of the one before, so its time is in
  // order): rejected; the run is that of the log without it.
  const std::size_t middle = log.size() / 2;
  auto odometry = std::make_shared<mrpt::obs::CObservationOdometry>();
  for (std::size_t k = 0; k < middle; ++k)
    if (const auto o = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(log[k])) *odometry = *o;
  odometry->odometry.x(std::numeric_limits<double>::quiet_NaN());
  SonarSlam slam = defaults();
  feed(slam, {log.begin(), log.begin() + long(middle)});
  try
  {
    slam.processObservation(odometry);
    FAIL() << "a NaN odometry pose was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  auto withNaN = log;
  withNaN.insert(withNaN.begin() + long(middle), odometry);
  slam = defaults();
  const Collected got = feed(slam, withNaN);
  EXPECT_EQ(got.rejected, 1u);
  ASSERT_EQ(got.poses.size(), expected.poses.size());
  for (std::size_t k = 0; k < got.poses.size(); ++k)
    ASSERT_EQ(got.poses[k].pose, expected.poses[k].pose) << "step " << k;
}

TEST(Facade, RejectsARingInAnOdometryGapAndStaysUsable)
{
  // With the sonars firing one after another ([ring_timing] firing = sequential, 0.04 s
  // apart), a ring 100 s after the one before, with no odometry in between, has readings
  // fired inside a gap longer than [input] max_odometry_gap_s = 1 s: they cannot be placed.
  // Rejected by the detectors, which are left as they were: the rest of the log gives the
  // clean trajectory.
  const auto log = entries(kPoles);
  const auto sequential = [] {
    return SonarSlam(mrpt::config::CConfigFileMemory("[ring_timing]\nfiring = sequential\n"));
  };
  SonarSlam clean = sequential();
  const Collected expected = feed(clean, log);
  // The late ring is a copy of the ring after the middle one (fresh values; a copy of the
  // last ring fed would be all repeats, dropped by [input] repeated_readings).
  std::size_t middle = log.size() / 2;
  while (!std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[middle])) ++middle;
  std::size_t after = middle + 1;
  while (!std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[after])) ++after;
  auto late = std::make_shared<mrpt::obs::CObservationRange>(
      *std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[after]));
  late->timestamp =
      std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[middle])->timestamp +
      std::chrono::seconds(100);
  SonarSlam slam = sequential();
  feed(slam, {log.begin(), log.begin() + long(middle) + 1});
  const std::size_t steps = slam.steps();
  try
  {
    slam.processObservation(late);
    FAIL() << "a ring in an odometry gap was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("odometry gap"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slam.steps(), steps);
  const Collected rest = feed(slam, {log.begin() + long(middle) + 1, log.end()});
  ASSERT_EQ(steps + rest.poses.size(), expected.poses.size());
  for (std::size_t k = 0; k < rest.poses.size(); ++k)
    ASSERT_EQ(rest.poses[k].pose, expected.poses[steps + k].pose) << "step " << steps + k;
}

TEST(Facade, AFilterThatDivergesIsAFilterErrorAndStaysFailed)
{
  // An odometry jump of 1e200 m is finite, so accepted; the filter's predicted covariance
  // (odometry noise grows with the distance) overflows and the divergence guard stops it.
  const auto log = entries(kPoles);
  SonarSlam slam = defaults();
  feed(slam, {log.begin(), log.begin() + long(log.size() / 4)});
  std::shared_ptr<mrpt::obs::CObservationOdometry> lastOdometry;
  std::shared_ptr<mrpt::obs::CObservationRange> nextRing;
  for (std::size_t k = log.size() / 4; k < log.size() && !nextRing; ++k)
    nextRing = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[k]);
  for (std::size_t k = 0; k < log.size() / 4; ++k)
    if (const auto o = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(log[k])) lastOdometry = o;
  ASSERT_TRUE(nextRing && lastOdometry);
  auto jump = std::make_shared<mrpt::obs::CObservationOdometry>(*lastOdometry);
  jump->odometry.x(1e200);
  slam.processObservation(jump);
  const std::size_t steps = slam.steps();
  try
  {
    slam.processObservation(nextRing);
    FAIL() << "a diverged filter went on";
  }
  catch (const FilterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("EKF diverged at step " + std::to_string(steps)),
              std::string::npos)
        << e.what();
  }
  // Failed for good: the next observation is refused, naming the failure.
  try
  {
    slam.processObservation(nextRing);
    FAIL() << "a failed facade took an observation";
  }
  catch (const FilterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("failed earlier"), std::string::npos) << e.what();
  }
}

TEST(Facade, AFileThatIsNoMapIsAMapFileErrorNamingIt)
{
  const std::string dir = tempDir("bad_maps");
  const std::string kVersion = "{\"format\": \"sonarslam-map\", \"version\": 1, ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not_json.json", "this is not JSON"},
      {"no_landmarks.json", "{\"walls\": []}"},
      {"missing_field.json", kVersion + "\"landmarks\": [{\"id\": 0, \"type\": \"point\"}]}"},
      {"bad_type.json",
       kVersion + "\"landmarks\": [{\"id\": 0, \"type\": \"tree\", \"params\": [1, 2], "
                  "\"covariance\": [[1, 0], [0, 1]]}]}"},
      {"singular.json",
       kVersion + "\"landmarks\": [{\"id\": 0, \"type\": \"point\", \"params\": [1, 2], "
                  "\"covariance\": [[0, 0], [0, 0]]}]}"},
      {"version_2.json", "{\"format\": \"sonarslam-map\", \"version\": 2, \"landmarks\": []}"},
      {"no_version.json", "{\"frame\": \"utm\", \"landmarks\": []}"}};
  for (const auto& [name, text] : cases)
  {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    SonarSlam slam = defaults();
    try
    {
      slam.loadMap(path, true);
      ADD_FAILURE() << name << " was loaded";
    }
    catch (const MapFileError& e)
    {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      if (name == "version_2.json")
      {
        EXPECT_NE(std::string(e.what()).find("map version 2"), std::string::npos) << e.what();
      }
      if (name == "no_version.json")
      {
        EXPECT_NE(std::string(e.what()).find("no 'version'"), std::string::npos) << e.what();
      }
    }
    // Still usable, with the empty map: the trajectory of a fresh facade.
    feed(slam, entries(kPoles));
    EXPECT_GT(slam.landmarks().size(), 0u) << name;
  }
  SonarSlam slam = defaults();
  EXPECT_THROW(slam.loadMap(dir + "/absent.json", false), MapFileError);
}

namespace
{
/// Maps poles with `make`, saves the map, loads it frozen into another of `make` and
/// localises on the same log: the map stays as saved, bit for bit.
void savedMapStaysFrozen(const std::function<SonarSlam()>& make)
{
  const auto log = entries(kPoles);
  SonarSlam mapping = make();
  feed(mapping, log);
  const std::string path = tempDir("map") + "/map.json";
  mapping.saveMap(path);
  const std::vector<Landmark> saved = mapping.landmarks();

  SonarSlam localising = make();
  localising.loadMap(path, true);
  const auto compare = [&](const std::vector<Landmark>& got, const char* when) {
    ASSERT_EQ(got.size(), saved.size()) << when;
    for (std::size_t k = 0; k < got.size(); ++k)
    {
      EXPECT_EQ(got[k].params, saved[k].params) << when << ", landmark " << k;
      EXPECT_EQ(got[k].covariance, saved[k].covariance) << when << ", landmark " << k;
    }
  };
  compare(localising.landmarks(), "loaded");  // map.json holds every digit
  const Collected run = feed(localising, log);
  EXPECT_EQ(run.rejected, 0u);
  EXPECT_EQ(localising.steps(), mapping.steps());
  compare(localising.landmarks(), "after localising");  // frozen: nothing moved or was added
  // A map is loaded before the first step only.
  EXPECT_THROW(localising.loadMap(path, true), MapFileError);
}
}  // namespace

TEST(Facade, ASavedMapLoadsBackAndStaysFrozenWhenLocalising) { savedMapStaysFrozen(defaults); }

TEST(Facade, ASavedMapStaysFrozenWhenPointReadingsUpdate)
{
  // With point_updates = readings (and the thick cylinders' features) the filter's updates of
  // the frozen landmarks are undone by restoring the state, whose lines went into the filter's
  // frame and anchor and back: the map reported after localising differed from the saved one
  // in the last bit (a wall's rho, a covariance entry; known since session 10). The filter now
  // reports a frozen map as it was given.
  savedMapStaysFrozen([] {
    mrpt::config::CConfigFileMemory config;
    config.write("slam", "point_updates", "readings");
    config.write("slam", "point_reading_correlation_travel_m", 0.5);
    config.write("slam", "point_readings_max_radius_m", 0.1);
    return SonarSlam(config);
  });
}

namespace
{
/// pioneer_office's first 300 steps (30 s, 12 m of its first corridor) simulated as a driver
/// that publishes each ping on its own ([ring_timing] publish = fresh: every observation after
/// the first lists only the two or three transducers that pinged since the one before), and
/// what `sonarslam slam` makes of it with config/pioneer_p3dx.ini.
struct PerPingLog
{
  std::string folder, rawlog, config;
};

const PerPingLog& perPingLog()
{
  static const PerPingLog log = [] {
    PerPingLog l;
    l.folder = tempDir("per_ping");
    l.rawlog = l.folder + "/fresh.rawlog";
    l.config = std::string(SONARSLAM_SOURCE_DIR) + "/config/pioneer_p3dx.ini";
    std::ifstream in(std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/pioneer_office.ini");
    std::ofstream scenario(l.folder + "/fresh.ini");
    int replaced = 0;
    for (std::string line; std::getline(in, line);)
    {
      if (line == "steps = 0") line = "steps = 300", ++replaced;
      if (line == "firing = sequential") line += "\npublish = fresh", ++replaced;
      scenario << line << '\n';
    }
    scenario.close();
    EXPECT_EQ(replaced, 2) << "datasets/scenarios/pioneer_office.ini changed its steps or firing";
    const std::string bin = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam ";
    const std::string simulate = bin + "simulate --scenario " + l.folder + "/fresh.ini --out " +
                                 l.rawlog + " > " + l.folder + "/sim.txt 2>&1";
    EXPECT_EQ(std::system(simulate.c_str()), 0) << readText(l.folder + "/sim.txt");
    const std::string slam = bin + "slam --rawlog " + l.rawlog + " --config " + l.config +
                             " --out " + l.folder + "/slam > " + l.folder + "/slam.txt 2>&1";
    EXPECT_EQ(std::system(slam.c_str()), 0) << readText(l.folder + "/slam.txt");
    return l;
  }();
  return log;
}

/// The sonar observations of a log, in order, with their entry positions.
std::vector<std::pair<std::size_t, std::shared_ptr<mrpt::obs::CObservationRange>>> rings(
    const std::vector<mrpt::serialization::CSerializable::Ptr>& log)
{
  std::vector<std::pair<std::size_t, std::shared_ptr<mrpt::obs::CObservationRange>>> out;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (auto r = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(log[k]))
      out.emplace_back(k, r);
  return out;
}
}  // namespace

TEST(FacadePartialObservations, APerPingLogGivesWhatTheSlamCommandMakesOfIt)
{
  // The log lists part of the ring: the first observation the whole front ring (8 sonars),
  // then the pings of each 0.1 s (ARIA's 40 ms per transducer: 2 or 3). The facade reads them
  // as `sonarslam slam` does (scans of the known ring whose unlisted sonars have no fresh
  // reading), so the same steps go through the same detectors and filter: ekf.tum and, after
  // finish(), map.json byte for byte. Read as rings of their own (two- and three-sonar rings,
  // empty ones refused), they would give other features, landmarks and poses.
  const PerPingLog& fresh = perPingLog();
  const auto log = entries(fresh.rawlog);
  const auto observations = rings(log);
  ASSERT_EQ(observations.size(), 300u);
  EXPECT_EQ(observations.front().second->sensedData.size(), 8u);
  for (std::size_t k = 1; k < observations.size(); ++k)
    ASSERT_LE(observations[k].second->sensedData.size(), 3u) << "observation " << k;

  SonarSlam slam(fresh.config);
  const Collected c = feed(slam, log);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_EQ(slam.steps(), 300u);
  const std::string dir = tempDir("per_ping_facade");
  results::writeTum(dir + "/facade.tum", c.poses);
  const std::string expected = readText(fresh.folder + "/slam/ekf.tum");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(readText(dir + "/facade.tum"), expected);
  std::size_t points = 0, lines = 0;
  for (const Landmark& l : slam.landmarks())
    (l.type == results::LandmarkType::Point ? points : lines)++;
  EXPECT_GT(points, 0u);
  EXPECT_GT(lines, 0u);  // the corridor's walls, from the side sonars' readings in motion
  slam.finish();
  slam.saveMap(dir + "/map.json");
  EXPECT_EQ(readText(dir + "/map.json"), readText(fresh.folder + "/slam/map.json"));
  std::cout << "[ measured ] per-ping pioneer_office, 300 steps: " << points << " point and "
            << lines << " line landmarks before finish()\n";
}

TEST(FacadePartialObservations, ARefusedObservationLeavesTheFacadeAsItWas)
{
  // Observations refused in the middle of the per-ping log, by the ring (a sonar id it does
  // not have, a sonar at another pose) and by the detectors (a ping in a 100 s odometry gap,
  // and a whole ring of another geometry in that gap): each is an ObservationError, and the
  // rest of the log then gives the trajectory of the log without them, pose for pose. Were
  // the refused ring geometry or ping taken in, the later observations would be read on it
  // (the old-geometry pings refused, another value for the pinged sonar).
  const PerPingLog& fresh = perPingLog();
  const auto log = entries(fresh.rawlog);
  SonarSlam clean(fresh.config);
  const Collected expected = feed(clean, log);
  ASSERT_EQ(expected.rejected, 0u);

  const auto observations = rings(log);
  const auto& [entry, middle] = observations[observations.size() / 2];
  const auto& next = observations[observations.size() / 2 + 1].second;
  ASSERT_FALSE(next->sensedData.empty());
  const std::string label = "'" + middle->sensorLabel + "'";
  SonarSlam slam(fresh.config);
  feed(slam, {log.begin(), log.begin() + long(entry) + 1});
  const std::size_t steps = slam.steps();
  const auto refused = [&](const std::shared_ptr<mrpt::obs::CObservationRange>& obs,
                           const std::vector<std::string>& parts) {
    try
    {
      slam.processObservation(obs);
      ADD_FAILURE() << "accepted; expected an error with '" << parts.front() << "'";
    }
    catch (const ObservationError& e)
    {
      for (const std::string& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    EXPECT_EQ(slam.steps(), steps);
  };
  const auto copy = [&](const std::shared_ptr<mrpt::obs::CObservationRange>& obs) {
    return std::make_shared<mrpt::obs::CObservationRange>(*obs);
  };
  // An id the front ring (0..7) does not have: the rawlog reader's message.
  auto unknown = copy(next);
  unknown->sensedData[0].sensorID = 9;
  refused(unknown, {label, "sonar id 9", "ids 0 1 2 3 4 5 6 7",
                    "first observation of a sensor label must list its whole ring"});
  // A listed sonar 5 cm from where the ring has it.
  auto moved = copy(next);
  moved->sensedData[0].sensorPose.x += 0.05;
  refused(moved,
          {label, "sonar id " + std::to_string(next->sensedData[0].sensorID), "at the pose"});
  // The pings after the next 100 s late, with other ranges: no odometry to place them (max
  // gap 1 s). Taken in, their sonars (mostly not the next observation's) would carry 1 m.
  auto late = copy(observations[observations.size() / 2 + 2].second);
  late->timestamp = middle->timestamp + std::chrono::seconds(100);
  for (auto& m : late->sensedData) m.sensedDistance = 1.0f;
  refused(late, {"odometry gap"});
  // The whole ring 100 s late with every sonar 5 cm further out and an echo at 1 m: a ring
  // of new geometry, refused by the detectors too. (The log's first observation, copied,
  // holds no echo: no sonar had pinged yet.)
  auto regeometry = copy(observations.front().second);
  regeometry->timestamp = late->timestamp;
  for (auto& m : regeometry->sensedData) m.sensorPose.x += 0.05, m.sensedDistance = 1.0f;
  refused(regeometry, {"odometry gap"});

  const Collected rest = feed(slam, {log.begin() + long(entry) + 1, log.end()});
  EXPECT_EQ(rest.rejected, 0u);
  ASSERT_EQ(steps + rest.poses.size(), expected.poses.size());
  for (std::size_t k = 0; k < rest.poses.size(); ++k)
    ASSERT_EQ(rest.poses[k].pose, expected.poses[steps + k].pose) << "step " << steps + k;
}

TEST(FacadePartialObservations, ARingBeforeAnyOdometryMakesItsRingKnown)
{
  // As `sonarslam slam` reads a log: the whole ring that came before any odometry is no step
  // (ObservationError), but the pings after it are read on its ring. Without that they would
  // find no ring of their label: the first would be a ring of its own two or three sonars and
  // every later ping of another sonar refused.
  const PerPingLog& fresh = perPingLog();
  auto log = entries(fresh.rawlog);
  const auto observations = rings(log);
  const auto whole = observations.front().second;
  log.erase(log.begin() + long(observations.front().first));
  SonarSlam slam(fresh.config);
  try
  {
    slam.processObservation(whole);
    FAIL() << "a ring before any odometry was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("before any odometry"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slam.steps(), 0u);
  const Collected c = feed(slam, log);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_EQ(slam.steps(), 299u);
  auto unknown = std::make_shared<mrpt::obs::CObservationRange>(*observations.back().second);
  unknown->timestamp += std::chrono::milliseconds(100);
  ASSERT_FALSE(unknown->sensedData.empty());
  unknown->sensedData[0].sensorID = 9;
  try
  {
    slam.processObservation(unknown);
    FAIL() << "an unknown sonar id was accepted";
  }
  catch (const ObservationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("ids 0 1 2 3 4 5 6 7"), std::string::npos) << e.what();
  }
}
