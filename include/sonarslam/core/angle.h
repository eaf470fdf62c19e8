#pragma once
/// Angle helpers. Every angle in sonarslam is in radians unless its name ends in `Deg`.

#include <cmath>

namespace sonarslam
{
constexpr double kPi = 3.14159265358979323846;

constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle into (-pi, pi].
inline double wrapToPi(double angle)
{
  double wrapped = std::fmod(angle + kPi, 2.0 * kPi);
  if (wrapped <= 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

/// Signed smallest difference a - b, wrapped into (-pi, pi].
inline double angleDifference(double a, double b) { return wrapToPi(a - b); }

}  // namespace sonarslam
