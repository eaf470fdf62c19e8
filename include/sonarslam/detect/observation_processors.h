#pragma once
/// The detectors as MRPT observation processors: CObservationRange (+ odometry pose) in,
/// features out; point features also as the CObservationBearingRange MRPT's EKF-SLAM reads.
///
/// Thin adapters over TbfPointDetector and LineDetector, which work on core types.

#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/tbf_point_detector.h>

#include <memory>
#include <vector>

namespace mrpt::obs
{
class CObservationRange;
class CObservationBearingRange;
}  // namespace mrpt::obs
namespace mrpt::poses
{
class CPose2D;
}

namespace sonarslam::detect
{
/// Converts each observation to a scan as the rawlog reader does (ObservationScans in
/// core/observation_conversion.h): the ring of a sensor label comes from its first observation
/// (rebuilt when a later whole-ring observation describes another geometry), and a later
/// observation may list only part of it (a driver that publishes each ping on its own, one
/// CObservationRange per ping): a scan of that ring whose unlisted sensors have no fresh
/// reading. Throws std::invalid_argument, naming the observation's label and the sonar id,
/// for an observation the ring refuses (an id it does not have, another pose or beam); the
/// scanner is then unchanged.
class ObservationScanner
{
 public:
  SonarScan scan(const mrpt::obs::CObservationRange& observation);
  /// scan() in two halves (see ObservationScans::check): the scan, without taking it in.
  SonarScan check(const mrpt::obs::CObservationRange& observation) const;
  /// Takes in the scan check() gave for `observation`.
  void commit(const mrpt::obs::CObservationRange& observation, const SonarScan& scan);

 private:
  ObservationScans scans_;
};

/// Every feature of a stream of sonar ring observations, as `sonarslam detect` finds them:
/// repeated values dropped, each fresh reading placed at its firing time ([ring_timing],
/// [input]), TBF points, triplet lines and motion lines. What a robot program uses.
class SonarObservationProcessor
{
 public:
  explicit SonarObservationProcessor(const DetectorOptions& options);

  /// The features of the next observation, with `odometry` the robot's odometry pose at the
  /// observation's timestamp; features are in the robot frame of that pose. The observation
  /// may list part of the ring (see ObservationScanner). Throws ReadingStreamError when
  /// observations come out of time order, std::invalid_argument for an observation the ring
  /// refuses; the processor is then unchanged.
  StepFeatures process(const mrpt::obs::CObservationRange& observation,
                       const mrpt::poses::CPose2D& odometry);

 private:
  FeatureDetector detector_;
  ObservationScanner scanner_;
  std::size_t processed_ = 0;
};

/// TBF point features from a stream of sonar ring observations of a ring that fires at once,
/// every listed value fresh (see SonarObservationProcessor for timed rings and repeats).
class TbfObservationProcessor
{
 public:
  TbfObservationProcessor(const TbfOptions& tbf, const WallRejectionOptions& wallRejection);

  /// Point features (robot frame of `odometry`) of the next observation.
  std::vector<PointFeature> process(const mrpt::obs::CObservationRange& observation,
                                    const mrpt::poses::CPose2D& odometry);
  std::vector<PointFeature> process(const mrpt::obs::CObservationRange& observation,
                                    const Pose2& odometry);

  /// Processes the observation and returns its point features as a bearing-range observation.
  std::shared_ptr<mrpt::obs::CObservationBearingRange> processToBearingRange(
      const mrpt::obs::CObservationRange& observation, const mrpt::poses::CPose2D& odometry);

 private:
  TbfPointDetector detector_;
  ObservationScanner scanner_;
  std::size_t processed_ = 0;
};

/// Triplet line features from single sonar ring observations of a ring that fires at once.
class LineObservationProcessor
{
 public:
  explicit LineObservationProcessor(const LineDetectorOptions& options);

  /// Line features (robot frame) of one observation; lines need no pose.
  std::vector<LineFeature> process(const mrpt::obs::CObservationRange& observation);

 private:
  LineDetector detector_;
  ObservationScanner scanner_;
};

/// Point features as one CObservationBearingRange: per feature range = |p|, yaw = atan2,
/// pitch = 0, landmarkID = -1 (unknown), with the range-yaw covariance of the feature's
/// position. Sensor label and timestamp are those of `source`; the sensor sits at the robot
/// origin, sees all around (field of view 360 degrees yaw, 0 pitch) up to `maxRange`.
/// `time` is in seconds since the epoch (Step::time).
std::shared_ptr<mrpt::obs::CObservationBearingRange> toBearingRange(
    const std::vector<PointFeature>& points, const std::string& sensorLabel, double time,
    double maxRange);

/// Same, taking label, timestamp and maximum range from the sonar observation.
std::shared_ptr<mrpt::obs::CObservationBearingRange> toBearingRange(
    const std::vector<PointFeature>& points, const mrpt::obs::CObservationRange& source);

}  // namespace sonarslam::detect
