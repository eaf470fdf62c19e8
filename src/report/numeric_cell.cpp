#include <sonarslam/report/report_document.h>

#include <cstdlib>

namespace sonarslam::report
{
bool isNumericCell(const std::string& cell)
{
  if (cell == "-") return true;
  std::string number = cell;
  // The units formatQuantity (quantity.h) writes after a number.
  for (const std::string unit : {" %", " mm/m", " mm", " m"})
    if (number.size() > unit.size() && number.compare(number.size() - unit.size(), unit.size(), unit) == 0)
    {
      number.resize(number.size() - unit.size());
      break;
    }
  if (number.empty()) return false;
  char* end = nullptr;
  std::strtod(number.c_str(), &end);
  return end == number.c_str() + number.size();
}

}  // namespace sonarslam::report
