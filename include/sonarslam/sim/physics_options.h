#pragma once
/// The `[physics]` section of a scenario: every parameter of the simulated sonar echo.

#include <sonarslam/core/enum_names.h>

#include <mrpt/config/CLoadableOptions.h>

#include <string>

namespace sonarslam::sim
{
/// What a sensor reports when it hears nothing: 0 (MRPT's convention) or its maximum range
/// (what much hardware does). Either way the simulated Step holds no value for it.
enum class NoEchoConvention
{
  Zero,
  MaxRange
};

/// `[physics] no_echo`.
inline constexpr EnumNames<NoEchoConvention, 2> kNoEchoConventionNames{
    {{"zero", NoEchoConvention::Zero}, {"max_range", NoEchoConvention::MaxRange}}};

/// Parameters of the amplitude model of SonarPhysics and of its error sources.
///
/// Echo strength relative to the detection threshold, for a reflector of class c at range r
/// seen at an angle theta off the beam axis:
///
///     s = (R_c / r)^k * exp(-(theta / sigma)^2)          detected when s >= 1
///
/// i.e. reflector gain x directivity(theta)^2 / r^k with a Gaussian directivity of width sigma;
/// R_c is the class's on-axis maximum range. So each class has its own lobe, half-width
/// sigma * sqrt(k ln(R_c / r)) at range r: wide for walls and corners, narrow for edges and poles.
///
/// Diffuse backscatter (off by default, `diffuse_max_range = 0`): real walls are not perfect
/// mirrors (painted plaster, posters, skirting, door frames), so a face whose specular echo is
/// not heard may still answer weakly from its nearest point p inside the beam cone (the ring's
/// aperture), at range r = |p - transducer|, with strength
///
///     s_d = (R_d / r)^k * exp(-(theta / sigma)^2) * cos(phi)^m    detected when s_d >= 1
///
/// theta the off-axis angle of the bearing to p, phi the incidence angle at p (between the ray
/// and the face's normal), R_d = diffuse_max_range the on-axis reach at normal incidence and
/// m = diffuse_incidence_exponent (1: Lambert-like). R_d is far below the wall's specular reach,
/// so diffuse echoes come only from short range.
///
/// Driver clip (off by default, `clip_range = 0`): a reading above clip_range is reported as no
/// echo, as RosAria does at 5 m.
struct PhysicsOptions : public mrpt::config::CLoadableOptions
{
  double beamSigmaDeg = 10.0;      ///< Width of the Gaussian transducer directivity.
  double spreadingExponent = 2.0;  ///< k: echo strength falls as 1 / range^k.
  double wallMaxRange = 100.0;     ///< On-axis detection limit of a wall at normal incidence [m].
  double concaveCornerMaxRange = 50.0;
  double convexEdgeMaxRange = 2.5;
  double poleMaxRange = 3.0;           ///< For a pole of poleReferenceRadius...
  double poleReferenceRadius = 0.05;   ///< ...echo strength grows with sqrt(radius) [m].
  double rangeNoiseFraction = 0.005;   ///< Standard deviation of the range noise, per metre.
  double rangeNoiseFloor = 0.002;      ///< Plus this constant standard deviation [m].
  double calibrationTemperatureC = 20.0;  ///< Speed of sound the electronics assume.
  double airTemperatureC = 20.0;          ///< Speed of sound in the simulated air.
  double dropoutProbability = 0.01;       ///< A detected echo is lost.
  double crosstalkProbability = 0.005;    ///< A stray echo from another transducer comes first.
  double ghostProbability = 0.05;         ///< A specular miss comes back by a double bounce.
  NoEchoConvention noEcho = NoEchoConvention::Zero;
  double clipRange = 0.0;         ///< clip_range: readings above it are no echo [m]; 0 = off.
  double diffuseMaxRange = 0.0;   ///< diffuse_max_range: R_d [m]; 0 = no diffuse echoes.
  double diffuseIncidenceExponent = 1.0;  ///< diffuse_incidence_exponent: m.

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::sim
