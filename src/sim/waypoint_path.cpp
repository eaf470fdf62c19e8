#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/waypoint_path.h>

#include "number_lists.h"
#include "plane_geometry.h"

#include <mrpt/config/CConfigFileBase.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sonarslam::sim
{
using namespace geometry;

void PathOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                     const std::string& section)
{
  OptionReader in(source, section);
  const auto startValues = parseNumbers(in, "start", 3);
  start = {startValues[0], startValues[1], degToRad(startValues[2])};
  waypoints = parsePoints(in, "waypoints");
  if (waypoints.empty()) throw ConfigError(in.where("waypoints") + ": no waypoints");
  laps = in.integer("laps", laps, 1, 1000);
  speed = in.real("speed", speed, 1e-3, 10.0);
  turnRateDeg = in.real("turn_rate_deg", turnRateDeg, 0.1, 720.0);
  const bool endsWithTurn = in.present("final_heading_deg");
  const double finalHeadingDeg = in.real("final_heading_deg", 0.0, -360.0, 360.0);
  finalHeading.reset();
  if (endsWithTurn) finalHeading = degToRad(finalHeadingDeg);
  in.rejectUnknownKeys();
}

void PathOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                   const std::string& section) const
{
  std::ostringstream startText, waypointText;
  startText.precision(17);
  waypointText.precision(17);
  startText << start.x << " " << start.y << " " << radToDeg(start.phi);
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    waypointText << (i ? ", " : "") << waypoints[i].x << " " << waypoints[i].y;
  target.write(section, "start", startText.str());
  target.write(section, "waypoints", waypointText.str());
  target.write(section, "laps", laps);
  target.write(section, "speed", speed);
  target.write(section, "turn_rate_deg", turnRateDeg);
  if (finalHeading) target.write(section, "final_heading_deg", radToDeg(*finalHeading));
}

WaypointPath::WaypointPath(const PathOptions& options) : start_(options.start)
{
  const double turnRate = degToRad(options.turnRateDeg);
  Pose2 pose = options.start;
  double time = 0;
  Progress progress;
  auto append = [&](double distance, double rotation) {
    const double duration =
        distance > 0 ? distance / options.speed : std::abs(rotation) / turnRate;
    segments_.push_back({time, duration, pose, distance, rotation, progress});
    time += duration;
    progress.distance += distance;
    progress.rotation += rotation;
    pose = {pose.x + distance * std::cos(pose.phi), pose.y + distance * std::sin(pose.phi),
            wrapToPi(pose.phi + rotation)};
  };
  for (int lap = 0; lap < options.laps; ++lap)
    for (std::size_t w = 0; w < options.waypoints.size(); ++w)
    {
      const Point2 target = options.waypoints[w];
      const Point2 here{pose.x, pose.y};
      const double distance = norm(target - here);
      if (distance < kCoincidence)
        throw std::invalid_argument("waypoint " + std::to_string(w) +
                                    " is where the robot already is (a leg of zero length)");
      const double turn = angleDifference(bearing(here, target), pose.phi);
      if (std::abs(turn) > 0) append(0.0, turn);
      append(distance, 0.0);
    }
  if (options.finalHeading)
    if (const double turn = angleDifference(*options.finalHeading, pose.phi); std::abs(turn) > 0)
      append(0.0, turn);
}

double WaypointPath::duration() const
{
  return segments_.empty() ? 0.0 : segments_.back().startTime + segments_.back().duration;
}

double WaypointPath::length() const
{
  double total = 0;
  for (const auto& s : segments_) total += s.distance;
  return total;
}

const WaypointPath::Segment* WaypointPath::segmentAt(double t) const
{
  for (const auto& s : segments_)
    if (t < s.startTime + s.duration) return &s;
  return nullptr;
}

Progress WaypointPath::progressAt(double t) const
{
  if (segments_.empty() || t <= 0) return {};
  const Segment* s = segmentAt(t);
  if (!s)
  {
    const Segment& last = segments_.back();
    return {last.before.distance + last.distance, last.before.rotation + last.rotation};
  }
  const double fraction = (t - s->startTime) / s->duration;
  return {s->before.distance + fraction * s->distance,
          s->before.rotation + fraction * s->rotation};
}

Pose2 WaypointPath::poseAt(double t) const
{
  if (segments_.empty() || t <= 0) return start_;
  const Segment* s = segmentAt(t);
  if (!s)
  {
    const Segment& last = segments_.back();
    return {last.startPose.x + last.distance * std::cos(last.startPose.phi),
            last.startPose.y + last.distance * std::sin(last.startPose.phi),
            wrapToPi(last.startPose.phi + last.rotation)};
  }
  const double fraction = (t - s->startTime) / s->duration;
  const double driven = fraction * s->distance;
  return {s->startPose.x + driven * std::cos(s->startPose.phi),
          s->startPose.y + driven * std::sin(s->startPose.phi),
          wrapToPi(s->startPose.phi + fraction * s->rotation)};
}

}  // namespace sonarslam::sim
