#include "quantity.h"

#include <cmath>
#include <cstdio>
#include <vector>

namespace sonarslam::report
{
namespace
{
std::string printed(const char* format, double value)
{
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

bool endsWith(const std::string& text, const std::string& end)
{
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

/// The unit one part of a key names, if it names one.
bool unitOfPart(const std::string& part, Unit& unit)
{
  if (part == "rpe_per_m") unit = Unit::MillimetresPerMetre;
  else if (endsWith(part, "_mm")) unit = Unit::Millimetres;
  else if (endsWith(part, "_deg") || endsWith(part, "_deg_per_m")) unit = Unit::Degrees;
  else if (endsWith(part, "ms_per_step")) unit = Unit::Milliseconds;
  else if (endsWith(part, "seconds")) unit = Unit::Seconds;
  else if (part.find("fraction") != std::string::npos || part == "within_2sigma" ||
           part == "precision" || part == "recall")
    unit = Unit::Percent;  // fractions of a whole: 0.997 reads as 99.7 %, not as 1.00
  else if (endsWith(part, "_m")) unit = Unit::Metres;
  else return false;
  return true;
}
}  // namespace

std::string formatQuantity(double value, Unit unit)
{
  if (!std::isfinite(value)) return "-";
  switch (unit)
  {
    case Unit::Millimetres: return printed("%.1f", value);
    case Unit::Metres:
      return std::abs(value) < 1 ? printed("%.1f mm", 1000 * value) : printed("%.3f m", value);
    case Unit::MillimetresPerMetre: return printed("%.1f mm/m", 1000 * value);
    case Unit::Degrees: return printed("%.2f", value);
    case Unit::Ratio: return printed("%.2f", value);
    case Unit::Percent: return printed("%.1f %%", 100 * value);
    case Unit::Milliseconds:
    case Unit::Seconds: return printed("%.3f", value);
    case Unit::Plain: break;
  }
  if (value == std::floor(value) && std::abs(value) < 1e15) return printed("%.0f", value);
  if (std::abs(value) >= 1e4 && std::abs(value) < 1e15) return printed("%.0f", value);
  return printed("%.4g", value);
}

Unit unitOfKey(const std::string& dottedPath)
{
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = dottedPath.find('.', start)) != std::string::npos; start = dot + 1)
    parts.push_back(dottedPath.substr(start, dot - start));
  parts.push_back(dottedPath.substr(start));
  Unit unit = Unit::Plain;
  for (auto part = parts.rbegin(); part != parts.rend(); ++part)
    if (unitOfPart(*part, unit)) return unit;
  return Unit::Plain;
}

}  // namespace sonarslam::report
