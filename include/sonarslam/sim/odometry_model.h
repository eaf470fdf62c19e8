#pragma once
/// Wheel odometry with the errors of a real differential drive.

#include <sonarslam/core/pose.h>
#include <sonarslam/sim/rng.h>

#include <mrpt/config/CLoadableOptions.h>

#include <string>

namespace sonarslam::sim
{
/// The `[odometry]` section: the robot's nominal geometry and how the real one differs.
///
/// The encoders count true wheel rotations; odometry converts them with the nominal wheel
/// radii and wheelbase. A true radius `left_wheel_scale` times the nominal one makes the left
/// wheel's travel be read 1/scale times too short or long; a true wheelbase `wheelbase_scale`
/// times the nominal one makes every turn read `wheelbase_scale` times its size. On top, each
/// wheel's travel gets Gaussian slip noise with standard deviation
/// `wheel_noise * sqrt(|travel|)` (a random walk per metre rolled).
struct OdometryOptions : public mrpt::config::CLoadableOptions
{
  double wheelbase = 0.4;        ///< Nominal distance between the wheels [m].
  double leftWheelScale = 1.0;   ///< True / nominal left wheel radius.
  double rightWheelScale = 1.0;  ///< True / nominal right wheel radius.
  double wheelbaseScale = 1.0;   ///< True / nominal wheelbase.
  double wheelNoise = 0.0;       ///< [m / sqrt(m)].

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

/// Integrates the encoder readings a true motion produces into an odometry pose.
class OdometryModel
{
 public:
  OdometryModel(const OdometryOptions& options, const Pose2& start);

  /// The robot truly drove `distance` forward and turned `rotation` (radians, counter-clockwise)
  /// since the last call; returns the odometry pose after it.
  const Pose2& advance(double distance, double rotation, Rng& rng);

  const Pose2& pose() const { return pose_; }

 private:
  OdometryOptions options_;
  Pose2 pose_;
};

}  // namespace sonarslam::sim
