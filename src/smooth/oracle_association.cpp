#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/smooth/oracle_association.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace sonarslam::smooth
{
void OracleOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                       const std::string& section)
{
  OptionReader in(source, section);
  pointGate = in.real("point_gate", pointGate, 1e-6, 10.0);
  lineRhoGate = in.real("line_rho_gate", lineRhoGate, 1e-6, 10.0);
  lineAlphaGate = degToRad(in.real("line_alpha_gate_deg", radToDeg(lineAlphaGate), 1e-6, 90.0));
  lineEndMargin = in.real("line_end_margin", lineEndMargin, 0.0, 10.0);
  in.rejectUnknownKeys();
}

void OracleOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                     const std::string& section) const
{
  target.write(section, "point_gate", pointGate);
  target.write(section, "line_rho_gate", lineRhoGate);
  target.write(section, "line_alpha_gate_deg", radToDeg(lineAlphaGate));
  target.write(section, "line_end_margin", lineEndMargin);
}

namespace
{
/// A true feature: a point reflector or a wall, by index.
struct FeatureKey
{
  results::LandmarkType type;
  std::size_t index;
  bool operator<(const FeatureKey& o) const
  {
    return type != o.type ? type < o.type : index < o.index;
  }
  bool operator==(const FeatureKey& o) const { return type == o.type && index == o.index; }
};

// The measurement models are the shared ones (core/measurement_models.h), as the EKF's and the
// factors' are.
Eigen::Vector3d poseVector(const Pose2& pose) { return {pose.x, pose.y, pose.phi}; }

Point2 toWorld(const Pose2& pose, const Eigen::Vector2d& local)
{
  const Eigen::Vector2d p = models::pointFromMeasurement<double>(poseVector(pose), local);
  return {p.x(), p.y()};
}

/// The world line (rho, alpha) of a robot-frame line measurement seen from `pose`.
Eigen::Vector2d lineToWorld(const Pose2& pose, const Eigen::Vector2d& local)
{
  return models::lineFromMeasurement<double>(poseVector(pose), local);
}

/// The wall's line in the frame of `pose`, with rho >= 0.
Eigen::Vector2d wallInRobotFrame(const std::array<Point2, 2>& wall, const Pose2& pose)
{
  const double dx = wall[1].x - wall[0].x, dy = wall[1].y - wall[0].y;
  const double normal = std::atan2(dx, -dy);  // perpendicular to the wall's direction
  const double rhoWorld = wall[0].x * std::cos(normal) + wall[0].y * std::sin(normal);
  return models::observeLine<double>(poseVector(pose), Eigen::Vector2d(rhoWorld, normal));
}

/// Distance beyond the ends of the wall of the foot of the perpendicular from `position`.
double footOutsideWall(const std::array<Point2, 2>& wall, const Point2& position)
{
  const double dx = wall[1].x - wall[0].x, dy = wall[1].y - wall[0].y;
  const double length = std::hypot(dx, dy);
  if (length <= 0) return std::numeric_limits<double>::infinity();
  const double along = ((position.x - wall[0].x) * dx + (position.y - wall[0].y) * dy) / length;
  if (along < 0) return -along;
  if (along > length) return along - length;
  return 0;
}

std::optional<FeatureKey> matchPoint(const results::Association& a, const Pose2& truePose,
                                     const TrueFeatures& world, const OracleOptions& options)
{
  const Point2 seen = toWorld(truePose, a.measurement);
  std::optional<FeatureKey> best;
  double bestDistance = options.pointGate;
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
  {
    const double d = std::hypot(seen.x - world.pointReflectors[i].x, seen.y - world.pointReflectors[i].y);
    if (d <= bestDistance) best = FeatureKey{results::LandmarkType::Point, i}, bestDistance = d;
  }
  return best;
}

std::optional<FeatureKey> matchLine(const results::Association& a, const Pose2& truePose,
                                    const TrueFeatures& world, const OracleOptions& options)
{
  std::optional<FeatureKey> best;
  double bestOffset = options.lineRhoGate;
  for (std::size_t i = 0; i < world.walls.size(); ++i)
  {
    const Eigen::Vector2d wall = wallInRobotFrame(world.walls[i], truePose);
    const double offset = std::abs(wall[0] - a.measurement[0]);
    if (std::abs(angleDifference(wall[1], a.measurement[1])) > options.lineAlphaGate) continue;
    if (footOutsideWall(world.walls[i], {truePose.x, truePose.y}) > options.lineEndMargin) continue;
    if (offset <= bestOffset) best = FeatureKey{results::LandmarkType::Line, i}, bestOffset = offset;
  }
  return best;
}

/// How the EKF's landmarks relate to the true features their rows point at.
struct EkfLandmarkAudit
{
  std::size_t associationErrors = 0;    ///< Rows not pointing at their landmark's majority.
  std::size_t duplicatedLandmarks = 0;  ///< Landmarks sharing their majority with another.
};

EkfLandmarkAudit auditEkfLandmarks(const std::vector<std::pair<int, FeatureKey>>& ekfAndTrue)
{
  std::map<int, std::map<FeatureKey, std::size_t>> votes;
  for (const auto& [ekfId, key] : ekfAndTrue) ++votes[ekfId][key];
  EkfLandmarkAudit audit;
  std::map<FeatureKey, std::size_t> landmarksPerFeature;
  for (const auto& [ekfId, counts] : votes)
  {
    std::size_t total = 0, majority = 0;
    const FeatureKey* majorityFeature = nullptr;
    for (const auto& [key, n] : counts)
    {
      total += n;
      if (n > majority) majority = n, majorityFeature = &key;
    }
    audit.associationErrors += total - majority;
    ++landmarksPerFeature[*majorityFeature];
  }
  for (const auto& [key, landmarks] : landmarksPerFeature) audit.duplicatedLandmarks += landmarks - 1;
  return audit;
}
/// Where a reading's transducer was, by the true pose, and the beam's axis (world frame).
struct TrueBeam
{
  Eigen::Vector2d position;
  double axis;
};

TrueBeam trueBeam(const results::ReadingUpdate& r, const Pose2& truePose)
{
  const Eigen::Vector2d s = models::transducerPosition<double>(
      poseVector(truePose), Eigen::Vector2d(r.transducer.x, r.transducer.y));
  return {s, truePose.phi + r.transducer.phi};
}

/// How far off its axis a reading may have come from: wider than a sonar's half aperture and
/// wall lobe ([line_detector] wall_lobe_deg, 27.5 degrees by default), narrow enough that of
/// two perpendicular walls only one is a candidate.
constexpr double kReadingAxisGate = kPi / 4;

bool inFront(const TrueBeam& beam, const Eigen::Vector2d& direction)
{
  return std::abs(angleDifference(std::atan2(direction.y(), direction.x()), beam.axis)) <= kReadingAxisGate;
}

std::optional<FeatureKey> matchWallReading(const results::ReadingUpdate& r, const TrueBeam& beam,
                                           const TrueFeatures& world, const OracleOptions& options)
{
  std::optional<FeatureKey> best;
  double bestOffset = options.lineRhoGate;
  for (std::size_t i = 0; i < world.walls.size(); ++i)
  {
    const auto& wall = world.walls[i];
    const Eigen::Vector2d a(wall[0].x, wall[0].y), b(wall[1].x, wall[1].y);
    if ((b - a).norm() <= 0) continue;
    const Eigen::Vector2d along = (b - a).normalized();
    const Eigen::Vector2d normal(-along.y(), along.x());
    const double signedDistance = (a - beam.position).dot(normal);  // from s along the normal
    const Eigen::Vector2d towards = signedDistance >= 0 ? normal : Eigen::Vector2d(-normal);
    if (!inFront(beam, towards)) continue;
    if (footOutsideWall(wall, {beam.position.x(), beam.position.y()}) > options.lineEndMargin) continue;
    const double offset = std::abs(std::abs(signedDistance) - r.range);
    if (offset <= bestOffset) best = FeatureKey{results::LandmarkType::Line, i}, bestOffset = offset;
  }
  return best;
}

std::optional<FeatureKey> matchPointReading(const results::ReadingUpdate& r, const TrueBeam& beam,
                                            const TrueFeatures& world, const OracleOptions& options)
{
  std::optional<FeatureKey> best;
  double bestOffset = options.pointGate;
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
  {
    const Eigen::Vector2d d = Eigen::Vector2d(world.pointReflectors[i].x, world.pointReflectors[i].y) - beam.position;
    if (!inFront(beam, d)) continue;
    const double offset = std::abs(d.norm() - r.range);
    if (offset <= bestOffset) best = FeatureKey{results::LandmarkType::Point, i}, bestOffset = offset;
  }
  return best;
}
}  // namespace

OracleReadings assignTrueReadings(const std::vector<results::ReadingUpdate>& readings,
                                  const std::vector<Pose2>& truePoses, const TrueFeatures& world,
                                  const OracleOptions& options, OracleAssociations& oracle,
                                  const std::vector<results::Landmark>& ekfMap)
{
  std::set<int> landmarkIds;
  for (const auto& landmark : oracle.landmarks) landmarkIds.insert(landmark.id);
  std::map<int, const results::Landmark*> ekfLandmark;
  for (const auto& landmark : ekfMap) ekfLandmark[landmark.id] = &landmark;
  OracleReadings out;
  std::vector<std::pair<int, FeatureKey>> ekfAndTrue;
  for (std::size_t row = 0; row < readings.size(); ++row)
  {
    const results::ReadingUpdate& r = readings[row];
    if (r.step >= truePoses.size())
      throw std::invalid_argument("oracle: reading " + std::to_string(row) + " refers to step " +
                                  std::to_string(r.step) + " which has no true pose");
    const TrueBeam beam = trueBeam(r, truePoses[r.step]);
    const auto key = r.type == results::LandmarkType::Point ? matchPointReading(r, beam, world, options)
                                                            : matchWallReading(r, beam, world, options);
    if (!key)
    {
      ++out.unmatched;
      continue;
    }
    ekfAndTrue.emplace_back(r.landmarkId, *key);
    const int id = static_cast<int>(key->type == results::LandmarkType::Point
                                        ? key->index
                                        : world.pointReflectors.size() + key->index);
    if (!landmarkIds.count(id))
    {
      // Only readings point at this true feature: it starts where the EKF's landmark of its
      // first reading is (where the EKF problem starts it).
      const auto found = ekfLandmark.find(r.landmarkId);
      if (found == ekfLandmark.end() || found->second->type != r.type)
      {
        ++out.withoutLandmark;
        continue;
      }
      results::Landmark landmark = *found->second;
      landmark.id = id;
      landmark.observations = 0;
      if (r.type == results::LandmarkType::Line) landmark.extent = world.walls[key->index];
      oracle.landmarks.push_back(landmark);
      oracle.trueFeatureIndex.push_back(key->index);
      landmarkIds.insert(id);
      ++out.landmarksAdded;
    }
    results::ReadingUpdate relabelled = r;
    relabelled.landmarkId = id;
    out.readings.push_back(relabelled);
  }
  out.associationErrors = auditEkfLandmarks(ekfAndTrue).associationErrors;
  return out;
}

OracleAssociations assignTrueAssociations(const std::vector<results::Association>& associations,
                                          const std::vector<Pose2>& truePoses,
                                          const std::vector<Pose2>& initialPoses,
                                          const TrueFeatures& world, const OracleOptions& options)
{
  OracleAssociations oracle;
  std::map<FeatureKey, std::size_t> landmarkOf;
  std::vector<std::pair<int, FeatureKey>> ekfAndTrue;
  for (std::size_t row = 0; row < associations.size(); ++row)
  {
    const results::Association& a = associations[row];
    if (a.step >= truePoses.size() || a.step >= initialPoses.size())
      throw std::invalid_argument("oracle: association " + std::to_string(row) + " refers to step " +
                                  std::to_string(a.step) + " which has no true or initial pose");
    const Pose2& truePose = truePoses[a.step];
    const auto key = a.type == results::LandmarkType::Point ? matchPoint(a, truePose, world, options)
                                                   : matchLine(a, truePose, world, options);
    if (!key)
    {
      ++oracle.unmatched;
      continue;
    }
    ekfAndTrue.emplace_back(a.landmarkId, *key);
    const int id = static_cast<int>(key->type == results::LandmarkType::Point
                                        ? key->index
                                        : world.pointReflectors.size() + key->index);
    auto [found, isNew] = landmarkOf.emplace(*key, oracle.landmarks.size());
    if (isNew)
    {
      results::Landmark landmark;
      landmark.id = id;
      landmark.type = a.type;
      const Pose2& start = initialPoses[a.step];
      if (a.type == results::LandmarkType::Point)
      {
        const Point2 p = toWorld(start, a.measurement);
        landmark.params = {p.x, p.y};
      }
      else
      {
        landmark.params = lineToWorld(start, a.measurement);
        landmark.extent = world.walls[key->index];
      }
      landmark.covariance = a.covariance;
      oracle.landmarks.push_back(landmark);
      oracle.trueFeatureIndex.push_back(key->index);
    }
    ++oracle.landmarks[found->second].observations;
    results::Association relabelled = a;
    relabelled.landmarkId = id;
    oracle.associations.push_back(relabelled);
  }
  const EkfLandmarkAudit audit = auditEkfLandmarks(ekfAndTrue);
  oracle.associationErrors = audit.associationErrors;
  oracle.duplicatedLandmarks = audit.duplicatedLandmarks;
  return oracle;
}

}  // namespace sonarslam::smooth
