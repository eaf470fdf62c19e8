#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/physics_options.h>

#include <mrpt/config/CConfigFileBase.h>

namespace sonarslam::sim
{
void PhysicsOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                        const std::string& section)
{
  OptionReader in(source, section);
  beamSigmaDeg = in.real("beam_sigma_deg", beamSigmaDeg, 0.5, 60.0);
  spreadingExponent = in.real("spreading_exponent", spreadingExponent, 0.5, 4.0);
  wallMaxRange = in.real("wall_max_range", wallMaxRange, 0.01, 1e4);
  concaveCornerMaxRange = in.real("concave_corner_max_range", concaveCornerMaxRange, 0.01, 1e4);
  convexEdgeMaxRange = in.real("convex_edge_max_range", convexEdgeMaxRange, 0.01, 1e4);
  poleMaxRange = in.real("pole_max_range", poleMaxRange, 0.01, 1e4);
  poleReferenceRadius = in.real("pole_reference_radius", poleReferenceRadius, 1e-4, 10.0);
  rangeNoiseFraction = in.real("range_noise_fraction", rangeNoiseFraction, 0.0, 0.2);
  rangeNoiseFloor = in.real("range_noise_floor", rangeNoiseFloor, 0.0, 0.5);
  calibrationTemperatureC =
      in.real("calibration_temperature_c", calibrationTemperatureC, -50.0, 60.0);
  airTemperatureC = in.real("air_temperature_c", airTemperatureC, -50.0, 60.0);
  dropoutProbability = in.real("dropout_probability", dropoutProbability, 0.0, 1.0);
  crosstalkProbability = in.real("crosstalk_probability", crosstalkProbability, 0.0, 1.0);
  ghostProbability = in.real("ghost_probability", ghostProbability, 0.0, 1.0);
  noEcho = in.choice("no_echo", noEcho, kNoEchoConventionNames);
  clipRange = in.real("clip_range", clipRange, 0.0, 1e4);
  diffuseMaxRange = in.real("diffuse_max_range", diffuseMaxRange, 0.0, 1e4);
  diffuseIncidenceExponent =
      in.real("diffuse_incidence_exponent", diffuseIncidenceExponent, 0.0, 10.0);
  in.rejectUnknownKeys();
}

void PhysicsOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                      const std::string& section) const
{
  target.write(section, "beam_sigma_deg", beamSigmaDeg);
  target.write(section, "spreading_exponent", spreadingExponent);
  target.write(section, "wall_max_range", wallMaxRange);
  target.write(section, "concave_corner_max_range", concaveCornerMaxRange);
  target.write(section, "convex_edge_max_range", convexEdgeMaxRange);
  target.write(section, "pole_max_range", poleMaxRange);
  target.write(section, "pole_reference_radius", poleReferenceRadius);
  target.write(section, "range_noise_fraction", rangeNoiseFraction);
  target.write(section, "range_noise_floor", rangeNoiseFloor);
  target.write(section, "calibration_temperature_c", calibrationTemperatureC);
  target.write(section, "air_temperature_c", airTemperatureC);
  target.write(section, "dropout_probability", dropoutProbability);
  target.write(section, "crosstalk_probability", crosstalkProbability);
  target.write(section, "ghost_probability", ghostProbability);
  target.write(section, "no_echo",
               toString(noEcho, kNoEchoConventionNames));
  target.write(section, "clip_range", clipRange);
  target.write(section, "diffuse_max_range", diffuseMaxRange);
  target.write(section, "diffuse_incidence_exponent", diffuseIncidenceExponent);
}

}  // namespace sonarslam::sim
