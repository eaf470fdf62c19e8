#pragma once
/// The TBF point detector (Wijk and Christensen's triangulation-based fusion) with the
/// paper's three improvements, each switchable (paper section II).

#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/arc_intersection.h>
#include <sonarslam/detect/arc_window.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/detect/tbf_options.h>

#include <cstddef>
#include <vector>

namespace sonarslam::detect
{
/// Finds point reflectors (corners, edges, poles) from a stream of ring scans.
///
/// Per step: every fresh reading becomes an arc in the odometry frame, centred on its
/// transducer at its firing time; each is intersected with every arc of the sliding window (crossings inside both angular extents,
/// and with improvement 1 only those sharper than theta_t); when at least min_intersections
/// of them agree within cluster_gate, their cluster gives one point feature. With improvement
/// 3, readings of similar adjacent triplets (a wall seen by three beams) are neither
/// intersected nor stored. Then the window takes the arcs by its update rule (improvement 2).
/// Features of one scan closer than cluster_gate are merged (the best supported is kept).
class TbfPointDetector
{
 public:
  TbfPointDetector(const TbfOptions& tbf, const WallRejectionOptions& wallRejection);

  /// Processes the fresh readings of the next step (see ReadingTimeline); `scan` is the whole
  /// published ring, which wall rejection looks at. Returns the point features in the robot
  /// frame of `odometry`, the step's odometry pose. Steps must come in time order.
  /// `walls` (optional) lists readings known from elsewhere to come from a wall (the
  /// motion-line footprint test): they are not intersected, and leave the window if stored.
  std::vector<PointFeature> process(const Pose2& odometry, const SonarScan& scan,
                                    const StepReadings& readings,
                                    const std::vector<SonarReading>& walls = {});

  /// A ring that fired at once at `odometry`, every value fresh (simultaneousReadings).
  std::vector<PointFeature> process(const Pose2& odometry, const SonarScan& scan,
                                    std::size_t step = 0);

  /// Forgets the window (e.g. at the start of another run).
  void reset();

  const SlidingArcWindow& window() const { return window_; }
  /// The share of (slot, transducer) pairs, among transducers whose published value was an
  /// echo during the slot, in which the transducer echoed anew: what window_size = auto
  /// divides window_readings by (1 until a slot has been seen).
  double freshSlotShare() const;
  const TbfOptions& options() const { return tbf_; }
  const WallRejectionOptions& wallRejection() const { return wallRejection_; }

 private:
  std::vector<bool> wallReadings(const SonarScan& scan) const;
  /// Adds the step's fresh echoes to the tally of the slot it went to (`appended`: a new
  /// slot began) and, with window_size = auto, resizes the window to what the tally says.
  void tallyFreshEchoes(const StepReadings& readings, bool appended);
  std::optional<PointFeature> featureFromReading(const WindowArc& current);

  TbfOptions tbf_;
  WallRejectionOptions wallRejection_;
  SlidingArcWindow window_;
  ArcCrossingTest crossingTest_;  ///< With theta_t when improvement 1 is on.
  // featureFromReading's crossings and their window arcs, kept to spare allocations.
  std::vector<Point2> points_;
  std::vector<const SonarArc*> partners_;
  // The auto window's tally: by ring index, whether the newest slot brought the transducer a
  // fresh echo / holds an echo value of it; and the counts of the closed slots.
  std::vector<bool> slotFresh_, slotEchoing_;
  std::size_t freshPairs_ = 0, echoingPairs_ = 0;
};

/// Expresses a world-frame (odometry-frame) position and covariance in the robot frame of
/// `robotPose`.
PointFeature toRobotFrame(const Pose2& robotPose, const Point2& worldPosition,
                          const Eigen::Matrix2d& worldCovariance);

}  // namespace sonarslam::detect
