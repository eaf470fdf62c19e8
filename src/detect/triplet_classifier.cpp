#include <sonarslam/detect/triplet_classifier.h>

#include <algorithm>

namespace sonarslam::detect
{
bool RangeSimilarity::similar(double a, double b, double c) const
{
  const double shortest = std::min({a, b, c}), longest = std::max({a, b, c});
  return longest - shortest <= absolute + fraction * shortest;
}

std::vector<SimilarTriplet> similarTriplets(const SonarScan& scan,
                                            const RangeSimilarity& similarity)
{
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

}  // namespace sonarslam::detect
