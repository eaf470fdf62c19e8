#pragma once
/// The interface between the slam library and the run-time module libsonarslam_mrpt_peer.so
/// (src/slam/mrpt_peer/), which holds MRPT's stock EKF-SLAM, CRangeBearingKFSLAM2D.
///
/// libmrpt-slam brings in about 140 shared libraries (Qt, ffmpeg, GStreamer, OpenCV's highgui,
/// videoio and dnn, octomap, ...) whose loading and relocation cost every process a few tenths
/// of a second, so no program links it: MrptStockBaseline dlopen()s the module only when the
/// peer is asked for (`--baseline mrpt`). This header names no MRPT-slam type; the module is
/// built by the same compiler from the same tree, so C++ types cross the boundary.

#include <sonarslam/core/pose.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace sonarslam::slam::mrpt_peer
{
/// Changes whenever anything below does: the module refuses a caller of another version.
constexpr int kInterfaceVersion = 1;

/// The filter's fixed settings (MrptBaselineOptions, as plain numbers).
struct Settings
{
  double stdSensorRangeM = 0;
  double stdSensorYawDeg = 0;
  double icChi2Probability = 0;
  bool jcbb = true;  ///< MRPT's assocJCBB; false: assocNN
  double maxRangeM = 0;
};

/// One step in the stock filter's terms.
struct StepInput
{
  double time = 0;
  Pose2 increment;                      ///< Odometry increment since the previous step.
  Eigen::Matrix3d incrementCovariance;  ///< Its covariance, in its start frame.
  std::vector<Point2> points;           ///< Point features in the robot frame.
};

/// CRangeBearingKFSLAM2D behind a plain interface.
class StockFilter
{
 public:
  virtual ~StockFilter() = default;
  /// processActionObservation with the increment (CActionRobotMovement2D) and one
  /// CObservationBearingRange of the points closer than maxRangeM.
  virtual void process(const StepInput& step) = 0;
  virtual std::size_t landmarkCount() const = 0;
  /// The robot pose and its covariance in the filter's own frame.
  virtual void robotPose(Pose2& mean, Eigen::Matrix3d& covariance) const = 0;
};

/// The name of the module's one exported function, a CreateFunction.
constexpr const char* kCreateSymbol = "sonarslam_mrpt_peer_create";
/// A new filter (owned by the caller), or null when `interfaceVersion` is not the module's.
using CreateFunction = StockFilter* (*)(int interfaceVersion, const Settings* settings);

}  // namespace sonarslam::slam::mrpt_peer
