#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/tbf_options.h>

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::detect
{
void TbfOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                    const std::string& section)
{
  OptionReader in(config, section);
  arcAperture = in.degreesOrAuto("arc_aperture_deg", arcAperture, 1.0, 90.0);
  windowSize = in.integerOrAuto("window_size", windowSize, 1, 1000);
  windowReadings = in.integer("window_readings", windowReadings, 1, 1000);
  windowUpdate = in.choice("window_update", windowUpdate, kWindowUpdateRuleNames);
  minDisplacement = in.real("min_displacement_m", minDisplacement, 0.0, 10.0);
  stableIntersections = in.flag("stable_intersections", stableIntersections);
  thetaT = degToRad(in.real("theta_t_deg", radToDeg(thetaT), 0.0, 90.0));
  minIntersections = in.integer("min_intersections", minIntersections, 1, 1000);
  clusterGate = in.real("cluster_gate_m", clusterGate, 0.001, 10.0);
  estimate = in.choice("position_estimate", estimate, kPointEstimateMethodNames);
  rangeStd = in.real("range_std_m", rangeStd, 1e-4, 10.0);
  positionStdFloor = in.real("position_std_floor_m", positionStdFloor, 0.0, 10.0);
  reflectorRadiusStd = in.real("reflector_radius_std_m", reflectorRadiusStd, 0.0, 10.0);
  in.rejectUnknownKeys();
}

void TbfOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                  const std::string& section) const
{
  config.write(section, "arc_aperture_deg", degreesOrAutoText(arcAperture));
  config.write(section, "window_size", integerOrAutoText(windowSize));
  config.write(section, "window_readings", windowReadings);
  config.write(section, "window_update", toString(windowUpdate, kWindowUpdateRuleNames));
  config.write(section, "min_displacement_m", minDisplacement);
  config.write(section, "stable_intersections", stableIntersections);
  config.write(section, "theta_t_deg", radToDeg(thetaT));
  config.write(section, "min_intersections", minIntersections);
  config.write(section, "cluster_gate_m", clusterGate);
  config.write(section, "position_estimate", toString(estimate, kPointEstimateMethodNames));
  config.write(section, "range_std_m", rangeStd);
  config.write(section, "position_std_floor_m", positionStdFloor);
  config.write(section, "reflector_radius_std_m", reflectorRadiusStd);
}

int windowSlotsFor(int readings, double freshShare)
{
  if (!(freshShare > 0.0 && freshShare <= 1.0)) freshShare = 1.0;
  // The nearest whole number: a ring whose echoes are all but one in a thousand fresh (a
  // driver reporting no echo as the maximum range repeats that value) keeps `readings`.
  const double slots = std::round(double(readings) / freshShare);
  return int(std::clamp(slots, 1.0, 1000.0));
}

void WallRejectionOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                              const std::string& section)
{
  OptionReader in(config, section);
  enabled = in.flag("enabled", enabled);
  similarity.absolute = in.real("range_tolerance_m", similarity.absolute, 0.0, 10.0);
  similarity.fraction = in.real("range_tolerance_fraction", similarity.fraction, 0.0, 1.0);
  parallelPairs = in.flag("parallel_pairs", parallelPairs);
  parallelPairMaxHeadingGap = degToRad(in.real(
      "parallel_pair_max_heading_gap_deg", radToDeg(parallelPairMaxHeadingGap), 0.0, 45.0));
  motionFootprint = in.flag("motion_footprint", motionFootprint);
  in.rejectUnknownKeys();
}

void WallRejectionOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                            const std::string& section) const
{
  config.write(section, "enabled", enabled);
  config.write(section, "range_tolerance_m", similarity.absolute);
  config.write(section, "range_tolerance_fraction", similarity.fraction);
  config.write(section, "parallel_pairs", parallelPairs);
  config.write(section, "parallel_pair_max_heading_gap_deg", radToDeg(parallelPairMaxHeadingGap));
  config.write(section, "motion_footprint", motionFootprint);
}

}  // namespace sonarslam::detect
