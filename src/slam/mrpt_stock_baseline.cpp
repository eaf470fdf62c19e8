#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/slam/CRangeBearingKFSLAM2D.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>

#include <cmath>

namespace sonarslam::slam
{
void MrptBaselineOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                             const std::string& section)
{
  OptionReader in(source, section);
  stdSensorRangeM = in.real("std_sensor_range_m", stdSensorRangeM, 1e-6, 10.0);
  stdSensorYawDeg = in.real("std_sensor_yaw_deg", stdSensorYawDeg, 1e-6, 90.0);
  icChi2Probability = in.real("ic_chi2_probability", icChi2Probability, 0.5, 0.999999);
  associationMethod = in.choice("association_method", associationMethod, {"jcbb", "nn"});
  maxRangeM = in.real("max_range_m", maxRangeM, 0.1, 100.0);
  in.rejectUnknownKeys();
}

void MrptBaselineOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                           const std::string& section) const
{
  target.write(section, "std_sensor_range_m", stdSensorRangeM);
  target.write(section, "std_sensor_yaw_deg", stdSensorYawDeg);
  target.write(section, "ic_chi2_probability", icChi2Probability);
  target.write(section, "association_method", associationMethod);
  target.write(section, "max_range_m", maxRangeM);
}

struct MrptStockBaseline::Filter
{
  mrpt::slam::CRangeBearingKFSLAM2D kf;
};

MrptStockBaseline::MrptStockBaseline(const MrptBaselineOptions& options,
                                     const OdometryNoiseModel& odometryNoise)
    : filter_(std::make_unique<Filter>()), options_(options), odometryNoise_(odometryNoise)
{
  auto& o = filter_->kf.options;
  o.std_sensor_range = float(options.stdSensorRangeM);
  o.std_sensor_yaw = float(degToRad(options.stdSensorYawDeg));
  o.data_assoc_method = options.associationMethod == "jcbb" ? mrpt::slam::assocJCBB : mrpt::slam::assocNN;
  o.data_assoc_metric = mrpt::slam::metricMaha;
  o.data_assoc_IC_metric = mrpt::slam::metricMaha;
  o.data_assoc_IC_chi2_thres = options.icChi2Probability;
  filter_->kf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
}

MrptStockBaseline::~MrptStockBaseline() = default;

std::size_t MrptStockBaseline::landmarkCount() const
{
  return filter_->kf.getNumberOfLandmarksInTheMap();
}

void MrptStockBaseline::process(const detect::StepFeatures& features)
{
  const Pose2 increment = previousOdometry_ ? between(*previousOdometry_, features.odometry) : Pose2(0, 0, 0);
  previousOdometry_ = features.odometry;

  mrpt::obs::CActionRobotMovement2D movement;
  const Eigen::Matrix3d U = odometryNoise_.incrementCovariance(increment.x, increment.y, increment.phi);
  mrpt::math::CMatrixDouble33 cov;
  cov.asEigen() = U;
  movement.poseChange = mrpt::poses::CPosePDFGaussian::Create(
      mrpt::poses::CPose2D(increment.x, increment.y, increment.phi), cov);
  movement.rawOdometryIncrementReading = mrpt::poses::CPose2D(increment.x, increment.y, increment.phi);
  movement.estimationMethod = mrpt::obs::CActionRobotMovement2D::emOdometry;
  movement.timestamp = mrpt::Clock::fromDouble(features.time);
  auto actions = mrpt::obs::CActionCollection::Create();
  actions->insert(movement);

  auto observation = mrpt::obs::CObservationBearingRange::Create();
  observation->timestamp = mrpt::Clock::fromDouble(features.time);
  observation->sensorLabel = "TBF_POINTS";
  observation->minSensorDistance = 0;
  observation->maxSensorDistance = float(options_.maxRangeM);
  observation->fieldOfView_yaw = float(2 * kPi);
  observation->fieldOfView_pitch = 0;
  observation->validCovariances = false;
  observation->sensor_std_range = float(options_.stdSensorRangeM);
  observation->sensor_std_yaw = float(degToRad(options_.stdSensorYawDeg));
  observation->sensor_std_pitch = 0;
  for (const auto& p : features.points)
  {
    mrpt::obs::CObservationBearingRange::TMeasurement m;
    m.range = float(std::hypot(p.position.x, p.position.y));
    m.yaw = float(std::atan2(p.position.y, p.position.x));
    m.pitch = 0;
    m.landmarkID = -1;
    if (m.range < options_.maxRangeM) observation->sensedData.push_back(m);
  }
  auto frame = mrpt::obs::CSensoryFrame::Create();
  frame->insert(observation);

  const bool hadMap = filter_->kf.getNumberOfLandmarksInTheMap() > 0;
  filter_->kf.processActionObservation(actions, frame);
  if (filter_->kf.getNumberOfLandmarksInTheMap() == 0)
  {
    // The stock filter skips its prediction while its map is empty (it stays at the origin),
    // so until it has a landmark the robot is where odometry says.
    trajectory_.push_back({features.step, features.time, features.odometry, Eigen::Matrix3d::Zero()});
    return;
  }
  // Its origin is the pose of the step that created its first landmarks.
  if (!hadMap) start_ = features.odometry;

  mrpt::poses::CPosePDFGaussian estimate;
  filter_->kf.getCurrentRobotPose(estimate);
  const Pose2 local(estimate.mean.x(), estimate.mean.y(), estimate.mean.phi());
  // Rotate the covariance into the world frame along with the pose.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.block<2, 2>(0, 0) = Eigen::Rotation2Dd(start_.phi).toRotationMatrix();
  trajectory_.push_back({features.step, features.time, compose(start_, local),
                         R * estimate.cov.asEigen() * R.transpose()});
}

}  // namespace sonarslam::slam
