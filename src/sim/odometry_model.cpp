#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/odometry_model.h>

#include <mrpt/config/CConfigFileBase.h>

#include <cmath>

namespace sonarslam::sim
{
void OdometryOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                         const std::string& section)
{
  OptionReader in(source, section);
  wheelbase = in.real("wheelbase", wheelbase, 0.01, 10.0);
  leftWheelScale = in.real("left_wheel_scale", leftWheelScale, 0.5, 2.0);
  rightWheelScale = in.real("right_wheel_scale", rightWheelScale, 0.5, 2.0);
  wheelbaseScale = in.real("wheelbase_scale", wheelbaseScale, 0.5, 2.0);
  wheelNoise = in.real("wheel_noise", wheelNoise, 0.0, 1.0);
  in.rejectUnknownKeys();
}

void OdometryOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                       const std::string& section) const
{
  target.write(section, "wheelbase", wheelbase);
  target.write(section, "left_wheel_scale", leftWheelScale);
  target.write(section, "right_wheel_scale", rightWheelScale);
  target.write(section, "wheelbase_scale", wheelbaseScale);
  target.write(section, "wheel_noise", wheelNoise);
}

OdometryModel::OdometryModel(const OdometryOptions& options, const Pose2& start)
    : options_(options), pose_(start)
{
}

const Pose2& OdometryModel::advance(double distance, double rotation, Rng& rng)
{
  // True wheel travel, from the true wheelbase.
  const double trueWheelbase = options_.wheelbase * options_.wheelbaseScale;
  const double trueLeft = distance - 0.5 * rotation * trueWheelbase;
  const double trueRight = distance + 0.5 * rotation * trueWheelbase;

  // What the encoders make of it with the nominal radii, plus slip.
  std::normal_distribution<double> slip(0.0, 1.0);
  const double readLeft = trueLeft / options_.leftWheelScale +
                          options_.wheelNoise * std::sqrt(std::abs(trueLeft)) * slip(rng);
  const double readRight = trueRight / options_.rightWheelScale +
                           options_.wheelNoise * std::sqrt(std::abs(trueRight)) * slip(rng);

  const double readDistance = 0.5 * (readLeft + readRight);
  const double readRotation = (readRight - readLeft) / options_.wheelbase;
  // Mid-point integration of the arc.
  const double midHeading = pose_.phi + 0.5 * readRotation;
  pose_.x += readDistance * std::cos(midHeading);
  pose_.y += readDistance * std::sin(midHeading);
  pose_.phi = wrapToPi(pose_.phi + readRotation);
  return pose_;
}

}  // namespace sonarslam::sim
