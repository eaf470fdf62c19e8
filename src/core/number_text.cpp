#include <sonarslam/core/number_text.h>

#include <cmath>
#include <exception>

namespace sonarslam
{
std::optional<double> parseNumber(const std::string& text)
{
  std::size_t used = 0;
  double value = 0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace sonarslam
