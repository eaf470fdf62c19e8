#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/scenario.h>

#include "number_lists.h"

#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace sonarslam::sim
{
namespace
{
// Sections every scenario has, may have, and the prefixes of world objects.
const std::set<std::string> kRequiredSections = {"scenario", "ring", "path"};
const std::set<std::string> kOptionalSections = {"physics", "odometry", "ring_timing"};
const std::vector<std::string> kObjectPrefixes = {"wall ", "box ", "pole "};

std::string stem(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = file.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? file : file.substr(0, dot);
}

bool startsWith(const std::string& text, const std::string& prefix)
{
  return text.compare(0, prefix.size(), prefix) == 0;
}

/// Reads `[ring_timing] publish`, a key of the scenario only (a log says what it publishes by
/// what its observations list), and copies the section's other keys to `timing`, from which
/// RingTimingOptions reads the schedule (rejecting any key it does not know).
RingPublish readPublish(const mrpt::config::CConfigFileBase& config,
                        mrpt::config::CConfigFileMemory& timing)
{
  const std::string section = "ring_timing";
  OptionReader in(config, section);
  const RingPublish publish = in.choice("publish", RingPublish::Latest, kRingPublishNames);
  std::vector<std::string> keys;
  config.getAllKeys(section, keys);
  for (const std::string& key : keys)
  {
    std::string lower = key;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (lower != "publish") timing.write(section, key, config.read_string(section, key, ""));
  }
  return publish;
}

std::uint64_t parseSeed(OptionReader& in, std::uint64_t defaultSeed)
{
  const std::string text = in.text("seed", "");
  if (!in.present("seed")) return defaultSeed;
  std::size_t used = 0;
  unsigned long long value = 0;
  try
  {
    value = std::stoull(text, &used);
  }
  catch (const std::exception&)
  {
    used = 0;
  }
  if (used == 0 || used != text.size() || text[0] == '-')
    throw ConfigError(in.where("seed") + ": '" + text + "' is not a non-negative whole number");
  return value;
}

std::shared_ptr<const SonarRing> readRing(const mrpt::config::CConfigFileBase& config)
{
  OptionReader in(config, "ring");
  std::vector<SonarSensor> sensors;
  const std::string layout = in.choice("layout", "uniform", {"uniform", "list"});
  if (layout == "uniform")
  {
    const int count = in.integer("count", 16, 1, 256);
    const double radius = in.real("radius", 0.2, 0.0, 5.0);
    const double first = degToRad(in.real("first_heading_deg", 0.0, -360.0, 360.0));
    for (int i = 0; i < count; ++i)
    {
      const double heading = wrapToPi(first + 2.0 * kPi * i / count);
      sensors.push_back(
          {i, {radius * std::cos(heading), radius * std::sin(heading), heading}});
    }
  }
  else
  {
    for (const auto& entry : parseGroups(in, "sensors", 4))
    {
      // 65535: MRPT stores a range sensor's id in 16 bits (CObservationRange::sensorID).
      if (entry[0] != std::floor(entry[0]) || entry[0] < 0 || entry[0] > 65535)
        throw ConfigError(in.where("sensors") + ": sensor id " + std::to_string(entry[0]) +
                          " is not a whole number in 0..65535");
      sensors.push_back({static_cast<int>(entry[0]), {entry[1], entry[2], degToRad(entry[3])}});
    }
  }
  const double aperture = degToRad(in.real("aperture_deg", 22.5, 0.1, 179.0));
  const double minRange = in.real("min_range", 0.15, 0.0, 10.0);
  const double maxRange = in.real("max_range", 10.7, 0.01, 1000.0);
  in.rejectUnknownKeys();
  if (maxRange <= minRange)
    throw ConfigError(in.where("max_range") + ": must be larger than min_range");
  try
  {
    return std::make_shared<const SonarRing>(std::move(sensors), aperture, minRange, maxRange);
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError("[ring]: " + std::string(e.what()));
  }
}

/// Adds the object of one `[wall|box|pole NAME]` section to the world.
void readObject(const mrpt::config::CConfigFileBase& config, const std::string& section,
                World& world)
{
  OptionReader in(config, section);
  const std::string name = section.substr(section.find(' ') + 1);
  if (name.find_first_not_of(" \t") == std::string::npos)
    throw ConfigError("[" + section + "]: the object has no name");
  try
  {
    if (startsWith(section, "wall "))
    {
      const auto points = parsePoints(in, "points");
      const bool closed = in.flag("closed", false);
      in.rejectUnknownKeys();
      world.addPolyline(name, points, closed);
    }
    else if (startsWith(section, "box "))
    {
      const auto centre = parseNumbers(in, "centre", 2);
      const auto size = parseNumbers(in, "size", 2);
      const double yaw = degToRad(in.real("yaw_deg", 0.0, -360.0, 360.0));
      in.rejectUnknownKeys();
      world.addBox({name, {centre[0], centre[1]}, size[0], size[1], yaw});
    }
    else
    {
      const auto centre = parseNumbers(in, "centre", 2);
      const double radius = in.real("radius", 0.025, 1e-4, 10.0);
      in.rejectUnknownKeys();
      world.addPole({name, {centre[0], centre[1]}, radius});
    }
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError("[" + section + "]: " + e.what());
  }
}

/// Throws ConfigError when a leg of the path runs through a face or a pole of the world: the
/// simulated robot would drive through furniture and its readings would mean nothing.
void checkPathIsFree(const PathOptions& path, const World& world)
{
  std::vector<Point2> stops = {{path.start.x, path.start.y}};
  for (int lap = 0; lap < std::min(path.laps, 2); ++lap)
    stops.insert(stops.end(), path.waypoints.begin(), path.waypoints.end());
  for (std::size_t leg = 1; leg < stops.size(); ++leg)
    if (world.pathBlocked(stops[leg - 1], stops[leg], {}, World::npos, 0.0))
    {
      std::ostringstream where;
      where << "[path] waypoints: the leg from (" << stops[leg - 1].x << ", " << stops[leg - 1].y
            << ") to (" << stops[leg].x << ", " << stops[leg].y
            << ") runs through a wall, box or pole";
      throw ConfigError(where.str());
    }
}

void checkSections(const std::vector<std::string>& sections)
{
  std::set<std::string> missing = kRequiredSections;
  for (const auto& section : sections)
  {
    missing.erase(section);
    if (kRequiredSections.count(section) || kOptionalSections.count(section)) continue;
    bool isObject = false;
    for (const auto& prefix : kObjectPrefixes) isObject = isObject || startsWith(section, prefix);
    if (!isObject)
      throw ConfigError("unknown section [" + section +
                        "] (known: [scenario], [ring], [ring_timing], [path], [physics], "
                        "[odometry], "
                        "[wall NAME], [box NAME], [pole NAME])");
  }
  if (!missing.empty()) throw ConfigError("missing section [" + *missing.begin() + "]");
}
}  // namespace

Scenario Scenario::fromFile(const std::string& path)
{
  std::ifstream file(path);
  if (!file) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ScenarioError(path + ": cannot read the scenario file");
  return fromText(text.str(), path);
}

Scenario Scenario::fromText(const std::string& text, const std::string& sourceName)
{
  Scenario scenario;
  scenario.text_ = text;
  scenario.sourceName_ = sourceName;
  try
  {
    mrpt::config::CConfigFileMemory config;
    try
    {
      config.setContent(text);
    }
    catch (const std::exception& e)  // MRPT's own syntax ($env{...}, @define) is checked here
    {
      throw ConfigError(std::string("not a valid INI text: ") + e.what());
    }
    std::vector<std::string> sections;
    config.getAllSections(sections);
    checkSections(sections);

    OptionReader run(config, "scenario");
    scenario.name_ = run.text("name", stem(sourceName));
    if (scenario.name_.empty()) throw ConfigError(run.where("name") + ": empty name");
    scenario.seed_ = parseSeed(run, scenario.seed_);
    scenario.startTime_ = run.real("start_time", 0.0, 0.0, 1e10);
    scenario.rateHz_ = run.real("rate_hz", 10.0, 0.1, 1000.0);
    scenario.steps_ = static_cast<std::size_t>(run.integer("steps", 0, 0, 10000000));
    run.rejectUnknownKeys();

    scenario.ring_ = readRing(config);
    PhysicsOptions physics;
    physics.loadFromConfigFile(config, "physics");
    scenario.physics_ = std::make_shared<const SonarPhysics>(
        physics, scenario.ring_->minRange(), scenario.ring_->maxRange(),
        scenario.ring_->aperture());
    mrpt::config::CConfigFileMemory timing;
    scenario.publish_ = readPublish(config, timing);
    scenario.ringTiming_.loadFromConfigFile(timing, "ring_timing");
    // Checks ping_order against the ring now (a ConfigError naming the key), not when run.
    FiringSchedule(scenario.ringTiming_, *scenario.ring_, scenario.startTime_);
    scenario.odometry_.loadFromConfigFile(config, "odometry");
    scenario.path_.loadFromConfigFile(config, "path");
    WaypointPath{scenario.path_};  // rejects zero-length legs now rather than when run

    for (const auto& section : sections)
      for (const auto& prefix : kObjectPrefixes)
        if (startsWith(section, prefix)) readObject(config, section, scenario.world_);
    checkPathIsFree(scenario.path_, scenario.world_);
    // stepCount() must fit the bound of `steps` (a far waypoint would overflow it).
    if (scenario.steps_ == 0 &&
        !(WaypointPath(scenario.path_).duration() * scenario.rateHz_ <= 10000000.0))
      throw ConfigError("[path] waypoints: the path takes more than 10000000 steps at "
                        "[scenario] rate_hz; set [scenario] steps");
  }
  catch (const ConfigError& e)
  {
    throw ScenarioError(sourceName + ": " + e.what());
  }
  catch (const std::invalid_argument& e)
  {
    throw ScenarioError(sourceName + ": " + e.what());
  }
  return scenario;
}

std::size_t Scenario::stepCount() const
{
  if (steps_ > 0) return steps_;
  const double duration = WaypointPath(path_).duration();
  return static_cast<std::size_t>(std::ceil(duration * rateHz_ - 1e-9)) + 1;
}

}  // namespace sonarslam::sim
