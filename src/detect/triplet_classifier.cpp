#include <sonarslam/core/angle.h>
#include <sonarslam/detect/triplet_classifier.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sonarslam::detect
{
bool RangeSimilarity::similar(double a, double b, double c) const
{
  const double shortest = std::min({a, b, c}), longest = std::max({a, b, c});
  return longest - shortest <= absolute + fraction * shortest;
}

void checkScan(const SonarScan& scan, const char* user)
{
  if (!scan.ring) throw std::invalid_argument(std::string(user) + ": scan without a ring");
  if (scan.ranges.size() != scan.ring->size())
    throw std::invalid_argument(std::string(user) + ": scan has " +
                                std::to_string(scan.ranges.size()) + " ranges for a ring of " +
                                std::to_string(scan.ring->size()) + " sonars");
}

std::vector<SimilarTriplet> similarTriplets(const SonarScan& scan,
                                            const RangeSimilarity& similarity)
{
  checkScan(scan, "similarTriplets");
  std::vector<SimilarTriplet> found;
  for (const auto& t : scan.ring->adjacentTriplets())
  {
    const auto &cw = scan.ranges.at(t.clockwise), &mid = scan.ranges.at(t.middle),
               &ccw = scan.ranges.at(t.counterClockwise);
    if (!cw || !mid || !ccw) continue;
    if (!similarity.similar(*cw, *mid, *ccw)) continue;
    found.push_back({t, *cw, *mid, *ccw});
  }
  return found;
}

std::vector<bool> readingsInSimilarTriplets(const SonarScan& scan,
                                            const RangeSimilarity& similarity)
{
  std::vector<bool> onSurface(scan.ranges.size(), false);
  for (const auto& t : similarTriplets(scan, similarity))
    onSurface[t.sensors.clockwise] = onSurface[t.sensors.middle] =
        onSurface[t.sensors.counterClockwise] = true;
  return onSurface;
}

std::vector<bool> readingsInParallelPairs(const SonarScan& scan,
                                          const RangeSimilarity& similarity,
                                          double maxHeadingGap)
{
  checkScan(scan, "readingsInParallelPairs");
  const SonarRing& ring = *scan.ring;
  std::vector<bool> paired(ring.size(), false);
  for (std::size_t i = 0; i < ring.size(); ++i)
  {
    const auto next = ring.counterClockwiseNeighbour(i);
    if (!next || *next == i) continue;
    const double gap =
        std::abs(angleDifference(ring.sensor(*next).onRobot.phi, ring.sensor(i).onRobot.phi));
    const auto &a = scan.ranges[i], &b = scan.ranges[*next];
    if (gap > maxHeadingGap || !a || !b || !similarity.similar(*a, *b, *b)) continue;
    paired[i] = paired[*next] = true;
  }
  return paired;
}

}  // namespace sonarslam::detect
