// The module libsonarslam_mrpt_peer.so: MRPT's stock EKF-SLAM (CRangeBearingKFSLAM2D, points
// only, its own JCBB), the one place that links libmrpt-slam. MrptStockBaseline loads it at run
// time (src/slam/mrpt_stock_filter.h has why); only sonarslam_mrpt_peer_create is exported.

#include "mrpt_stock_filter.h"

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/slam/CRangeBearingKFSLAM2D.h>
#include <sonarslam/core/angle.h>

#include <cmath>

namespace sonarslam::slam::mrpt_peer
{
namespace
{
class MrptStockFilter : public StockFilter
{
 public:
  explicit MrptStockFilter(const Settings& settings) : settings_(settings)
  {
    auto& o = kf_.options;
    o.std_sensor_range = float(settings.stdSensorRangeM);
    o.std_sensor_yaw = float(degToRad(settings.stdSensorYawDeg));
    o.data_assoc_method = settings.jcbb ? mrpt::slam::assocJCBB : mrpt::slam::assocNN;
    o.data_assoc_metric = mrpt::slam::metricMaha;
    o.data_assoc_IC_metric = mrpt::slam::metricMaha;
    o.data_assoc_IC_chi2_thres = settings.icChi2Probability;
    kf_.setMinLoggingLevel(mrpt::system::LVL_ERROR);
  }

  void process(const StepInput& step) override
  {
    const Pose2& d = step.increment;
    mrpt::obs::CActionRobotMovement2D movement;
    mrpt::math::CMatrixDouble33 cov;
    cov.asEigen() = step.incrementCovariance;
    movement.poseChange = mrpt::poses::CPosePDFGaussian::Create(mrpt::poses::CPose2D(d.x, d.y, d.phi), cov);
    movement.rawOdometryIncrementReading = mrpt::poses::CPose2D(d.x, d.y, d.phi);
    movement.estimationMethod = mrpt::obs::CActionRobotMovement2D::emOdometry;
    movement.timestamp = mrpt::Clock::fromDouble(step.time);
    auto actions = mrpt::obs::CActionCollection::Create();
    actions->insert(movement);

    auto observation = mrpt::obs::CObservationBearingRange::Create();
    observation->timestamp = mrpt::Clock::fromDouble(step.time);
    observation->sensorLabel = "TBF_POINTS";
    observation->minSensorDistance = 0;
    observation->maxSensorDistance = float(settings_.maxRangeM);
    observation->fieldOfView_yaw = float(2 * kPi);
    observation->fieldOfView_pitch = 0;
    observation->validCovariances = false;
    observation->sensor_std_range = float(settings_.stdSensorRangeM);
    observation->sensor_std_yaw = float(degToRad(settings_.stdSensorYawDeg));
    observation->sensor_std_pitch = 0;
    for (const Point2& p : step.points)
    {
      mrpt::obs::CObservationBearingRange::TMeasurement m;
      m.range = float(std::hypot(p.x, p.y));
      m.yaw = float(std::atan2(p.y, p.x));
      m.pitch = 0;
      m.landmarkID = -1;
      if (m.range < settings_.maxRangeM) observation->sensedData.push_back(m);
    }
    auto frame = mrpt::obs::CSensoryFrame::Create();
    frame->insert(observation);
    kf_.processActionObservation(actions, frame);
  }

  std::size_t landmarkCount() const override { return kf_.getNumberOfLandmarksInTheMap(); }

  void robotPose(Pose2& mean, Eigen::Matrix3d& covariance) const override
  {
    mrpt::poses::CPosePDFGaussian estimate;
    kf_.getCurrentRobotPose(estimate);
    mean = Pose2(estimate.mean.x(), estimate.mean.y(), estimate.mean.phi());
    covariance = estimate.cov.asEigen();
  }

 private:
  Settings settings_;
  mrpt::slam::CRangeBearingKFSLAM2D kf_;
};
}  // namespace
}  // namespace sonarslam::slam::mrpt_peer

extern "C" __attribute__((visibility("default"))) sonarslam::slam::mrpt_peer::StockFilter*
sonarslam_mrpt_peer_create(int interfaceVersion, const sonarslam::slam::mrpt_peer::Settings* settings)
{
  using namespace sonarslam::slam::mrpt_peer;
  if (interfaceVersion != kInterfaceVersion || settings == nullptr) return nullptr;
  return new MrptStockFilter(*settings);
}
