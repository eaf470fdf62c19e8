#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/sim/world.h>

#include <mrpt/config/CConfigFileBase.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace sonarslam::eval
{
void DetectionScoringOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                                 const std::string& section)
{
  OptionReader in(config, section);
  pointGate = in.real("point_gate_m", pointGate, 0.001, 10.0);
  lineAngleGate = degToRad(in.real("line_angle_gate_deg", radToDeg(lineAngleGate), 0.01, 90.0));
  lineOffsetGate = in.real("line_offset_gate_m", lineOffsetGate, 0.001, 10.0);
  wallGate = in.real("wall_gate_m", wallGate, 0.0, 10.0);
  recallRange = in.real("recall_range_m", recallRange, 0.01, 1000.0);
  in.rejectUnknownKeys();
}

void DetectionScoringOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                               const std::string& section) const
{
  config.write(section, "point_gate_m", pointGate);
  config.write(section, "line_angle_gate_deg", radToDeg(lineAngleGate));
  config.write(section, "line_offset_gate_m", lineOffsetGate);
  config.write(section, "wall_gate_m", wallGate);
  config.write(section, "recall_range_m", recallRange);
}

namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t numerator, std::size_t denominator)
{
  return denominator == 0 ? kNaN : static_cast<double>(numerator) / denominator;
}

Point2 toWorld(const Pose2& pose, const Point2& local)
{
  const double c = std::cos(pose.phi), s = std::sin(pose.phi);
  return {pose.x + c * local.x - s * local.y, pose.y + s * local.x + c * local.y};
}

double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// e^T P^-1 e, or NaN when P is not positive definite.
double normalisedErrorSquared(const Eigen::Vector2d& error, const Eigen::Matrix2d& covariance)
{
  const Eigen::LLT<Eigen::Matrix2d> llt(covariance);
  if (llt.info() != Eigen::Success) return kNaN;
  return error.dot(llt.solve(error));
}

/// A robot-frame covariance rotated into the world frame of `pose`.
Eigen::Matrix2d toWorldCovariance(const Pose2& pose, const Eigen::Matrix2d& covariance)
{
  const double c = std::cos(pose.phi), s = std::sin(pose.phi);
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  return rotation * covariance * rotation.transpose();
}

/// Distance from p to the segment of a wall face.
double distanceToFace(const sim::Wall& face, const Point2& p)
{
  const Point2 d = face.direction();
  const double along = std::clamp((p.x - face.from.x) * d.x + (p.y - face.from.y) * d.y, 0.0,
                                  face.length());
  return distance(p, {face.from.x + along * d.x, face.from.y + along * d.y});
}

/// The true pose of every step, by step index.
std::map<std::size_t, const Step*> stepsByIndex(const std::vector<Step>& steps)
{
  std::map<std::size_t, const Step*> byIndex;
  for (const Step& s : steps) byIndex[s.index] = &s;
  return byIndex;
}

const Step& stepOf(const std::map<std::size_t, const Step*>& byIndex, std::size_t index)
{
  const auto it = byIndex.find(index);
  if (it == byIndex.end())
    throw std::invalid_argument("detection scoring: features name step " +
                                std::to_string(index) + ", which the run does not have");
  if (!it->second->truth)
    throw std::invalid_argument("detection scoring: step " + std::to_string(index) +
                                " has no ground-truth pose");
  return *it->second;
}

/// Where a point reflector returns an echo nearest to `p`: a corner's or an edge's vertex, and
/// for a pole (a column, a table leg) the point of its surface facing `p`, since a sonar hears
/// a pole from the surface facing it, not from its centre. A 0.15 m column scored by its
/// centre counted TBF's surface points (0.165-0.18 m from the centre) as false
/// (pioneer_office's column_south).
Point2 nearestReflectingPoint(const sim::PointReflector& reflector, const Point2& p)
{
  if (reflector.radius <= 0) return reflector.position;
  const double d = distance(p, reflector.position);
  if (d < 1e-12) return reflector.position;
  const double s = reflector.radius / d;
  return {reflector.position.x + s * (p.x - reflector.position.x),
          reflector.position.y + s * (p.y - reflector.position.y)};
}

double distanceToReflector(const sim::PointReflector& reflector, const Point2& p)
{
  return distance(p, nearestReflectingPoint(reflector, p));
}

/// Index into World::poles() of a pole reflector (npos for corners and edges).
std::size_t poleIndexOf(const sim::World& world, const sim::PointReflector& reflector)
{
  if (reflector.kind != sim::ReflectorKind::Pole) return sim::World::npos;
  for (std::size_t i = 0; i < world.poles().size(); ++i)
    if (world.poles()[i].name == reflector.name) return i;
  return sim::World::npos;
}

/// Reflectors that some step's true position saw within range with a clear line of sight.
std::vector<bool> reflectorsSeen(const std::vector<Step>& steps, const sim::World& world,
                                 double recallRange)
{
  const auto& reflectors = world.pointReflectors();
  std::vector<bool> seen(reflectors.size(), false);
  for (std::size_t r = 0; r < reflectors.size(); ++r)
  {
    const std::size_t pole = poleIndexOf(world, reflectors[r]);
    for (const Step& step : steps)
    {
      if (!step.truth) continue;
      const Point2 robot{step.truth->x, step.truth->y};
      const double reach = std::min(recallRange, step.scan.ring ? step.scan.ring->maxRange()
                                                                : recallRange);
      if (distance(robot, reflectors[r].position) > reach) continue;
      if (world.pathBlocked(robot, reflectors[r].position, reflectors[r].faces, pole, 1e-3))
        continue;
      seen[r] = true;
      break;
    }
  }
  return seen;
}

void scorePoints(const std::vector<detect::StepFeatures>& features,
                 const std::map<std::size_t, const Step*>& byIndex,
                 const std::vector<Step>& steps, const sim::World& world,
                 const DetectionScoringOptions& options, PointDetectionScore& score)
{
  const auto& reflectors = world.pointReflectors();
  std::vector<bool> detected(reflectors.size(), false);
  double squaredErrors = 0, nees = 0;
  std::size_t neesCount = 0;
  for (const auto& stepFeatures : features)
  {
    if (stepFeatures.points.empty()) continue;
    ++score.stepsWithFeature;
    const Pose2& truth = *stepOf(byIndex, stepFeatures.step).truth;
    for (const auto& point : stepFeatures.points)
    {
      ++score.count;
      const Point2 world_ = toWorld(truth, point.position);
      double nearest = std::numeric_limits<double>::infinity();
      std::size_t nearestIndex = 0;
      for (std::size_t r = 0; r < reflectors.size(); ++r)
      {
        const double d = distanceToReflector(reflectors[r], world_);
        if (d < nearest) nearest = d, nearestIndex = r;
      }
      if (nearest <= options.pointGate)
      {
        ++score.correct;
        squaredErrors += nearest * nearest;
        detected[nearestIndex] = true;
        const Point2 truthPoint = nearestReflectingPoint(reflectors[nearestIndex], world_);
        const double d2 = normalisedErrorSquared(
            Eigen::Vector2d(world_.x - truthPoint.x, world_.y - truthPoint.y),
            toWorldCovariance(truth, point.covariance));
        if (std::isfinite(d2)) nees += d2, ++neesCount;
        continue;
      }
      for (const auto& face : world.walls())
        if (distanceToFace(face, world_) <= options.wallGate)
        {
          ++score.onWall;
          break;
        }
    }
  }
  const std::vector<bool> seen = reflectorsSeen(steps, world, options.recallRange);
  for (std::size_t r = 0; r < reflectors.size(); ++r)
    if (seen[r])
    {
      ++score.reflectorsSeen;
      if (detected[r]) ++score.reflectorsDetected;
    }
  score.precision = ratio(score.correct, score.count);
  score.recall = ratio(score.reflectorsDetected, score.reflectorsSeen);
  score.rmse = score.correct ? std::sqrt(squaredErrors / score.correct) : kNaN;
  score.onWallFraction = ratio(score.onWall, score.count);
  score.neesMean = neesCount ? nees / neesCount : kNaN;
}

/// Angle between two undirected lines, in [0, pi/2].
double lineAngle(double directionA, double directionB)
{
  return std::abs(wrapToPi(2.0 * (directionA - directionB))) / 2.0;
}

/// Where the ray from `origin` along `bearing` meets the infinite line of `face`.
std::optional<Point2> rayMeetsFace(const Point2& origin, double bearing, const sim::Wall& face)
{
  const Point2 n = face.frontNormal();
  const double towards = n.x * std::cos(bearing) + n.y * std::sin(bearing);
  if (std::abs(towards) < 1e-9) return std::nullopt;
  const double t = -face.signedDistance(origin) / towards;
  if (!(t > 0)) return std::nullopt;
  return Point2{origin.x + t * std::cos(bearing), origin.y + t * std::sin(bearing)};
}

struct LineMatch
{
  const sim::Wall* face = nullptr;
  double angle = 0, offset = 0, signedOffset = 0;
};

/// The best face (smallest offset) satisfying the angle gate, the projection test and facing
/// the robot; none when there is no such face within the offset gate.
std::optional<LineMatch> matchLine(const Point2& a, const Point2& b, const Point2& robot,
                                   const sim::World& world,
                                   const DetectionScoringOptions& options)
{
  const Point2 mid{(a.x + b.x) / 2, (a.y + b.y) / 2};
  const double direction = std::atan2(b.y - a.y, b.x - a.x);
  std::optional<LineMatch> best;
  for (const auto& face : world.walls())
  {
    if (face.signedDistance(robot) <= 0) continue;  // the robot is behind this face
    const Point2 d = face.direction();
    const double angle = lineAngle(direction, std::atan2(d.y, d.x));
    if (angle > options.lineAngleGate) continue;
    const double along = (mid.x - face.from.x) * d.x + (mid.y - face.from.y) * d.y;
    if (along < 0 || along > face.length()) continue;
    const double signedOffset = face.signedDistance(mid);
    if (std::abs(signedOffset) > options.lineOffsetGate) continue;
    if (!best || std::abs(signedOffset) < best->offset)
      best = LineMatch{&face, angle, std::abs(signedOffset), signedOffset};
  }
  return best;
}

void scoreLines(const std::vector<detect::StepFeatures>& features,
                const std::map<std::size_t, const Step*>& byIndex, const sim::World& world,
                const DetectionScoringOptions& options, LineDetectionScore& score)
{
  double squaredAngles = 0, squaredOffsets = 0, signedOffsets = 0, endpointErrors = 0, nees = 0;
  std::size_t endpoints = 0, neesCount = 0;
  // The true travel at every step (byIndex is ordered by step index).
  std::map<std::size_t, double> travelAt;
  {
    double travel = 0;
    const Pose2* previous = nullptr;
    for (const auto& [index, step] : byIndex)
    {
      if (!step->truth) continue;
      if (previous) travel += std::hypot(step->truth->x - previous->x, step->truth->y - previous->y);
      previous = &*step->truth;
      travelAt[index] = travel;
    }
  }
  for (const auto& stepFeatures : features)
  {
    if (stepFeatures.lines.empty()) continue;
    ++score.stepsWithFeature;
    const Step& step = stepOf(byIndex, stepFeatures.step);
    const Pose2& truth = *step.truth;
    for (const auto& line : stepFeatures.lines)
    {
      ++score.count;
      const Point2 a = toWorld(truth, line.endpointA), b = toWorld(truth, line.endpointB);
      const auto match = matchLine(a, b, {truth.x, truth.y}, world, options);
      if (!match) continue;
      ++score.correct;
      squaredAngles += match->angle * match->angle;
      squaredOffsets += match->offset * match->offset;
      signedOffsets += match->signedOffset;
      // The true face in the true robot frame: normal from the robot towards the face.
      const Point2 front = match->face->frontNormal();
      const double trueAlpha = std::atan2(-front.y, -front.x) - truth.phi;
      const double trueRho = match->face->signedDistance({truth.x, truth.y});
      const double d2 = normalisedErrorSquared(
          Eigen::Vector2d(line.rho - trueRho, angleDifference(line.alpha, trueAlpha)),
          line.covariance);
      if (std::isfinite(d2)) nees += d2, ++neesCount;
      LineErrorRecord record;
      record.step = stepFeatures.step;
      record.face = std::size_t(match->face - world.walls().data());
      record.faceName = match->face->name;
      record.origin = line.origin;
      record.readings = line.readings;
      record.travel = travelAt[stepFeatures.step];
      record.error = Eigen::Vector2d(line.rho - trueRho, angleDifference(line.alpha, trueAlpha));
      record.covariance = line.covariance;
      score.errors.push_back(std::move(record));
      if (!step.scan.ring) continue;
      const Pose2& mount = step.scan.ring->sensor(line.middleSensor).onRobot;
      const Pose2 sensor = compose(truth, mount);
      for (const Point2& end : {line.endpointA, line.endpointB})
      {
        const double bearing = std::atan2(end.y - mount.y, end.x - mount.x) + truth.phi;
        if (const auto trueEnd = rayMeetsFace({sensor.x, sensor.y}, bearing, *match->face))
        {
          endpointErrors += distance(toWorld(truth, end), *trueEnd);
          ++endpoints;
        }
      }
    }
  }
  score.precision = ratio(score.correct, score.count);
  score.angleRmseDeg = score.correct ? radToDeg(std::sqrt(squaredAngles / score.correct)) : kNaN;
  score.offsetRmse = score.correct ? std::sqrt(squaredOffsets / score.correct) : kNaN;
  score.offsetMean = score.correct ? signedOffsets / score.correct : kNaN;
  score.endpointError = endpoints ? endpointErrors / endpoints : kNaN;
  score.neesMean = neesCount ? nees / neesCount : kNaN;
}
}  // namespace

DetectionScore scoreDetections(const std::vector<detect::StepFeatures>& features,
                               const std::vector<Step>& steps, const sim::World& world,
                               const DetectionScoringOptions& options)
{
  const auto byIndex = stepsByIndex(steps);
  DetectionScore score;
  score.point.steps = features.size();
  scorePoints(features, byIndex, steps, world, options, score.point);
  scoreLines(features, byIndex, world, options, score.line);
  return score;
}

}  // namespace sonarslam::eval
