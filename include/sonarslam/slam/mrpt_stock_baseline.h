#pragma once
/// MRPT's stock EKF-SLAM (CRangeBearingKFSLAM2D, points only, its own JCBB) run on the same
/// point features: the peer the issue compares against. The filter itself lives in the module
/// libsonarslam_mrpt_peer.so, loaded at run time when a MrptStockBaseline is made, so that no
/// program links libmrpt-slam (and the ~140 shared libraries it brings) for an optional peer.

#include <sonarslam/core/enum_names.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/slam/odometry_noise.h>
#include <sonarslam/slam/slam_records.h>

#include <mrpt/config/CLoadableOptions.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sonarslam::slam
{
namespace mrpt_peer
{
class StockFilter;
}

/// The module of MRPT's stock filter cannot be loaded (or is of another build): the message
/// names each file tried and what dlopen() said.
struct MrptPeerUnavailable : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Loads the module libsonarslam_mrpt_peer.so, once per process (later calls return at once),
/// and returns the file it was loaded from. Tried in order: the file named by the environment
/// variable SONARSLAM_MRPT_PEER (only that one, when set); the module where the install (and
/// the build tree, which mirrors it) puts it relative to the running program (bin/ ->
/// <libdir>/sonarslam/); the configured install prefix's <libdir>/sonarslam/. Throws
/// MrptPeerUnavailable. MrptStockBaseline calls it; call it first to fail before any work.
std::string loadMrptStockPeer();
/// How MRPT's stock filter associates (`[slam_mrpt_baseline] association_method`).
enum class StockAssociation
{
  Jcbb,            ///< MRPT's assocJCBB
  NearestNeighbour ///< MRPT's assocNN
};

/// `[slam_mrpt_baseline] association_method`.
inline constexpr EnumNames<StockAssociation, 2> kStockAssociationNames{
    {{"jcbb", StockAssociation::Jcbb}, {"nn", StockAssociation::NearestNeighbour}}};

/// The `[slam_mrpt_baseline]` section. The stock filter has one fixed range/bearing noise for
/// every observation (it cannot use each feature's covariance) and gates with its own JCBB.
struct MrptBaselineOptions : public mrpt::config::CLoadableOptions
{
  double stdSensorRangeM = 0.03;     ///< std_sensor_range_m
  double stdSensorYawDeg = 2.0;      ///< std_sensor_yaw_deg
  double icChi2Probability = 0.95;   ///< ic_chi2_probability: MRPT's data_assoc_IC_chi2_thres
  StockAssociation associationMethod = StockAssociation::Jcbb;  ///< association_method: jcbb | nn
  double maxRangeM = 5.0;            ///< max_range_m: the bearing-range sensor's reach

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

/// Feeds each step to CRangeBearingKFSLAM2D as a CActionRobotMovement2D (the odometry
/// increment with the covariance of OdometryNoiseModel) and a CSensoryFrame holding one
/// CObservationBearingRange of the step's point features (pitch 0, landmarkID -1). The stock
/// filter skips its prediction while its map is empty, so until its first landmark the
/// trajectory is the odometry, and its frame starts at the odometry pose of that step.
class MrptStockBaseline
{
 public:
  /// Loads the filter's module (loadMrptStockPeer): throws MrptPeerUnavailable without it.
  MrptStockBaseline(const MrptBaselineOptions& options, const OdometryNoiseModel& odometryNoise);
  ~MrptStockBaseline();
  MrptStockBaseline(const MrptStockBaseline&) = delete;
  MrptStockBaseline& operator=(const MrptStockBaseline&) = delete;

  /// One step; the first one fixes the map frame at its odometry pose.
  void process(const detect::StepFeatures& features);

  const std::vector<results::PoseEstimate>& trajectory() const { return trajectory_; }
  std::size_t landmarkCount() const;

 private:
  std::unique_ptr<mrpt_peer::StockFilter> filter_;
  MrptBaselineOptions options_;
  OdometryNoiseModel odometryNoise_;
  std::optional<Pose2> previousOdometry_;
  Pose2 start_;
  std::vector<results::PoseEstimate> trajectory_;
};

}  // namespace sonarslam::slam
