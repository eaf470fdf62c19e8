#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_ring.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sonarslam
{
namespace
{
/// Counter-clockwise walking order: heading first, then the bearing of the mounting point
/// (two sensors facing the same way are met in the order of where they sit on the ring).
bool comesFirstCounterClockwise(const SonarSensor& a, const SonarSensor& b)
{
  const double headingA = wrapToPi(a.onRobot.phi), headingB = wrapToPi(b.onRobot.phi);
  if (std::abs(headingA - headingB) > 1e-9) return headingA < headingB;
  return std::atan2(a.onRobot.y, a.onRobot.x) < std::atan2(b.onRobot.y, b.onRobot.x);
}

/// Heading gap walked counter-clockwise from `from` to `to`, in [0, 2 pi).
double counterClockwiseGap(const SonarSensor& from, const SonarSensor& to)
{
  double gap = wrapToPi(to.onRobot.phi - from.onRobot.phi);
  if (gap < 0) gap += 2.0 * kPi;
  return gap;
}
}  // namespace

SonarRing::SonarRing(std::vector<SonarSensor> sensors, double apertureRad, double minRange,
                     double maxRange, double maxAdjacentGapRad)
    : sensors_(std::move(sensors)),
      aperture_(apertureRad),
      minRange_(minRange),
      maxRange_(maxRange),
      maxAdjacentGap_(maxAdjacentGapRad)
{
  if (sensors_.empty()) throw std::invalid_argument("sonar ring has no sensors");
  if (!(aperture_ > 0.0 && aperture_ < kPi))
    throw std::invalid_argument("sonar aperture must be in (0, 180) degrees, got " +
                                std::to_string(radToDeg(aperture_)));
  if (!(minRange_ >= 0.0 && maxRange_ > minRange_))
    throw std::invalid_argument("sonar range interval [" + std::to_string(minRange_) + ", " +
                                std::to_string(maxRange_) + "] m is empty or negative");
  std::set<int> ids;
  for (const auto& s : sensors_)
    if (!ids.insert(s.id).second)
      throw std::invalid_argument("sonar ring has sensor id " + std::to_string(s.id) + " twice");
  std::sort(sensors_.begin(), sensors_.end(), comesFirstCounterClockwise);
}

std::optional<std::size_t> SonarRing::indexOfId(int id) const
{
  for (std::size_t i = 0; i < sensors_.size(); ++i)
    if (sensors_[i].id == id) return i;
  return std::nullopt;
}

std::optional<std::size_t> SonarRing::counterClockwiseNeighbour(std::size_t index) const
{
  if (sensors_.size() < 2) return std::nullopt;
  const std::size_t next = (index + 1) % sensors_.size();
  if (counterClockwiseGap(sensors_.at(index), sensors_[next]) > maxAdjacentGap_)
    return std::nullopt;
  return next;
}

std::optional<std::size_t> SonarRing::clockwiseNeighbour(std::size_t index) const
{
  if (sensors_.size() < 2) return std::nullopt;
  const std::size_t previous = (index + sensors_.size() - 1) % sensors_.size();
  if (counterClockwiseGap(sensors_[previous], sensors_.at(index)) > maxAdjacentGap_)
    return std::nullopt;
  return previous;
}

std::vector<SonarRing::Triplet> SonarRing::adjacentTriplets() const
{
  std::vector<Triplet> triplets;
  if (sensors_.size() < 3) return triplets;
  for (std::size_t i = 0; i < sensors_.size(); ++i)
  {
    const auto cw = clockwiseNeighbour(i), ccw = counterClockwiseNeighbour(i);
    if (cw && ccw) triplets.push_back({*cw, i, *ccw});
  }
  return triplets;
}

bool SonarRing::sameGeometryAs(const SonarRing& other, double tolerance) const
{
  if (size() != other.size()) return false;
  auto near = [tolerance](double a, double b) { return std::abs(a - b) <= tolerance; };
  if (!near(aperture_, other.aperture_) || !near(minRange_, other.minRange_) ||
      !near(maxRange_, other.maxRange_))
    return false;
  for (std::size_t i = 0; i < size(); ++i)
  {
    const auto &a = sensors_[i], &b = other.sensors_[i];
    if (a.id != b.id || !near(a.onRobot.x, b.onRobot.x) || !near(a.onRobot.y, b.onRobot.y) ||
        !near(std::abs(angleDifference(a.onRobot.phi, b.onRobot.phi)), 0.0))
      return false;
  }
  return true;
}

std::string SonarRing::describe() const
{
  std::ostringstream out;
  out << size() << " sonars, aperture " << radToDeg(aperture_) << " deg, range " << minRange_
      << " .. " << maxRange_ << " m\n";
  out << "  ring#  id     x[m]     y[m]  heading[deg]  neighbours(cw,ccw)\n";
  for (std::size_t i = 0; i < size(); ++i)
  {
    const auto& s = sensors_[i];
    char line[160];
    const auto cw = clockwiseNeighbour(i), ccw = counterClockwiseNeighbour(i);
    std::snprintf(line, sizeof(line), "  %5zu %3d %8.3f %8.3f %13.1f  %s,%s\n", i, s.id,
                  s.onRobot.x, s.onRobot.y, radToDeg(wrapToPi(s.onRobot.phi)),
                  cw ? std::to_string(sensors_[*cw].id).c_str() : "-",
                  ccw ? std::to_string(sensors_[*ccw].id).c_str() : "-");
    out << line;
  }
  return out.str();
}

}  // namespace sonarslam
