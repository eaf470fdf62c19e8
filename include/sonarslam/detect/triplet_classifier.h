#pragma once
/// Adjacent sonar triplets that see one surface: the test behind wall rejection and the line
/// detector (paper sections II-C and III).

#include <sonarslam/core/sonar_ring.h>
#include <sonarslam/core/sonar_scan.h>

#include <vector>

namespace sonarslam::detect
{
/// How close three ranges must be to count as "similar": the spread (longest minus shortest)
/// may be at most `absolute + fraction * shortest` metres. The fraction follows the sonar's
/// range error, which grows with range (about 1%).
struct RangeSimilarity
{
  double absolute = 0.10;
  double fraction = 0.05;

  bool similar(double a, double b, double c) const;
};

/// A triplet of adjacent sonars (by heading) whose three readings are similar.
struct SimilarTriplet
{
  SonarRing::Triplet sensors;
  double clockwiseRange = 0, middleRange = 0, counterClockwiseRange = 0;

  /// The paper's line condition 2: the middle beam faces the surface most directly.
  bool middleIsShortest() const
  {
    return middleRange <= clockwiseRange && middleRange <= counterClockwiseRange;
  }
};

/// Throws std::invalid_argument (naming `user`) for a scan without a ring or whose number of
/// ranges differs from its ring's size.
void checkScan(const SonarScan& scan, const char* user);

/// Every adjacent triplet of the scan's ring with three echoes of similar range.
std::vector<SimilarTriplet> similarTriplets(const SonarScan& scan,
                                            const RangeSimilarity& similarity);

/// By ring index: true for readings that belong to at least one similar triplet. These come
/// from an extended surface seen by several beams, not from a point reflector, which only
/// one beam sees (paper section II-C.1).
std::vector<bool> readingsInSimilarTriplets(const SonarScan& scan,
                                            const RangeSimilarity& similarity);

/// By ring index: true for readings of neighbouring sonars that face the same way (heading gap
/// at most `maxHeadingGap`, like the Pioneer's side pairs at +-90 degrees) with similar ranges.
/// A wall along the robot is heard by such a pair alone (its 40 degree gaps to the next
/// sonars exceed the wall lobe), so the triplet test never sees it; this pair test extends
/// wall rejection to such rings. It has no effect on rings without parallel neighbours.
std::vector<bool> readingsInParallelPairs(const SonarScan& scan,
                                          const RangeSimilarity& similarity,
                                          double maxHeadingGap);

}  // namespace sonarslam::detect
