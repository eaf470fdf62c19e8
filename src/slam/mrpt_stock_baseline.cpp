// The [slam_mrpt_baseline] options, and the host side of MRPT's stock EKF-SLAM peer: finding
// and loading its module (src/slam/mrpt_stock_filter.h says why it is one), the odometry
// increments it is fed and the trajectory in the map frame. No MRPT-slam header here.

#include "mrpt_stock_filter.h"

#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>

#include <Eigen/Geometry>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

// Set by src/slam/CMakeLists.txt: the module's file name, where it is installed relative to
// the program's bin/ folder, and the configured install folder.
#ifndef SONARSLAM_MRPT_PEER_FILE
#error "SONARSLAM_MRPT_PEER_FILE, SONARSLAM_MRPT_PEER_FROM_BINDIR and SONARSLAM_MRPT_PEER_INSTALLED_DIR must be defined"
#endif

namespace sonarslam::slam
{
void MrptBaselineOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                             const std::string& section)
{
  OptionReader in(source, section);
  stdSensorRangeM = in.real("std_sensor_range_m", stdSensorRangeM, 1e-6, 10.0);
  stdSensorYawDeg = in.real("std_sensor_yaw_deg", stdSensorYawDeg, 1e-6, 90.0);
  icChi2Probability = in.real("ic_chi2_probability", icChi2Probability, 0.5, 0.999999);
  associationMethod = in.choice("association_method", associationMethod, kStockAssociationNames);
  maxRangeM = in.real("max_range_m", maxRangeM, 0.1, 100.0);
  in.rejectUnknownKeys();
}

void MrptBaselineOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                           const std::string& section) const
{
  target.write(section, "std_sensor_range_m", stdSensorRangeM);
  target.write(section, "std_sensor_yaw_deg", stdSensorYawDeg);
  target.write(section, "ic_chi2_probability", icChi2Probability);
  target.write(section, "association_method", toString(associationMethod, kStockAssociationNames));
  target.write(section, "max_range_m", maxRangeM);
}

namespace
{
namespace fs = std::filesystem;

/// The loaded module: where it came from and its factory. Never unloaded: MRPT's libraries
/// register classes and keep static state for the rest of the process.
struct Module
{
  std::string path;
  mrpt_peer::CreateFunction create = nullptr;
};

/// The files loadMrptStockPeer tries, in its order (see its declaration).
std::vector<std::string> candidateFiles()
{
  if (const char* file = std::getenv("SONARSLAM_MRPT_PEER"); file != nullptr && *file != '\0')
    return {file};
  std::vector<std::string> files;
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error)
    files.push_back((program.parent_path() / SONARSLAM_MRPT_PEER_FROM_BINDIR / SONARSLAM_MRPT_PEER_FILE)
                        .lexically_normal()
                        .string());
  const std::string installed = (fs::path(SONARSLAM_MRPT_PEER_INSTALLED_DIR) / SONARSLAM_MRPT_PEER_FILE).string();
  if (files.empty() || files.front() != installed) files.push_back(installed);
  return files;
}

Module loadModule()
{
  std::string failures;
  for (const std::string& file : candidateFiles())
  {
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
    {
      // dlerror() names the file: "<file>: cannot open shared object file: ..."
      failures += std::string(failures.empty() ? "" : "; ") + ::dlerror();
      continue;
    }
    void* create = ::dlsym(handle, mrpt_peer::kCreateSymbol);
    if (create == nullptr)
      throw MrptPeerUnavailable("MRPT's stock EKF-SLAM module " + file + " is not sonarslam's: " + ::dlerror());
    return {file, reinterpret_cast<mrpt_peer::CreateFunction>(create)};
  }
  throw MrptPeerUnavailable("MRPT's stock EKF-SLAM peer needs its module " + std::string(SONARSLAM_MRPT_PEER_FILE) +
                            ", which could not be loaded (" + failures +
                            "); install it, or set SONARSLAM_MRPT_PEER to its path");
}

const Module& module()
{
  // Thread-safe, once; an initialisation that throws is tried again on the next call.
  static const Module loaded = loadModule();
  return loaded;
}
}  // namespace

std::string loadMrptStockPeer() { return module().path; }

MrptStockBaseline::MrptStockBaseline(const MrptBaselineOptions& options,
                                     const OdometryNoiseModel& odometryNoise)
    : options_(options), odometryNoise_(odometryNoise)
{
  const Module& m = module();
  mrpt_peer::Settings settings;
  settings.stdSensorRangeM = options.stdSensorRangeM;
  settings.stdSensorYawDeg = options.stdSensorYawDeg;
  settings.icChi2Probability = options.icChi2Probability;
  settings.jcbb = options.associationMethod == StockAssociation::Jcbb;
  settings.maxRangeM = options.maxRangeM;
  filter_.reset(m.create(mrpt_peer::kInterfaceVersion, &settings));
  if (!filter_)
    throw MrptPeerUnavailable("MRPT's stock EKF-SLAM module " + m.path +
                              " was built for another version of sonarslam (interface version " +
                              std::to_string(mrpt_peer::kInterfaceVersion) + " refused)");
}

MrptStockBaseline::~MrptStockBaseline() = default;

std::size_t MrptStockBaseline::landmarkCount() const { return filter_->landmarkCount(); }

void MrptStockBaseline::process(const detect::StepFeatures& features)
{
  mrpt_peer::StepInput step;
  step.time = features.time;
  step.increment = previousOdometry_ ? between(*previousOdometry_, features.odometry) : Pose2(0, 0, 0);
  previousOdometry_ = features.odometry;
  step.incrementCovariance =
      odometryNoise_.incrementCovariance(step.increment.x, step.increment.y, step.increment.phi);
  step.points.reserve(features.points.size());
  for (const auto& p : features.points) step.points.push_back(p.position);

  const bool hadMap = filter_->landmarkCount() > 0;
  filter_->process(step);
  if (filter_->landmarkCount() == 0)
  {
    // The stock filter skips its prediction while its map is empty (it stays at the origin),
    // so until it has a landmark the robot is where odometry says.
    trajectory_.push_back({features.step, features.time, features.odometry, Eigen::Matrix3d::Zero()});
    return;
  }
  // Its origin is the pose of the step that created its first landmarks.
  if (!hadMap) start_ = features.odometry;

  Pose2 local;
  Eigen::Matrix3d covariance;
  filter_->robotPose(local, covariance);
  // Rotate the covariance into the world frame along with the pose.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.block<2, 2>(0, 0) = Eigen::Rotation2Dd(start_.phi).toRotationMatrix();
  trajectory_.push_back({features.step, features.time, compose(start_, local), R * covariance * R.transpose()});
}

}  // namespace sonarslam::slam
