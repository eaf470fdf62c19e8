#include <sonarslam/report/report_document.h>

#include <cstdlib>

namespace sonarslam::report
{
bool isNumericCell(const std::string& cell)
{
  if (cell == "-") return true;
  std::string number = cell;
  if (number.size() > 2 && number.compare(number.size() - 2, 2, " %") == 0)
    number.resize(number.size() - 2);
  if (number.empty()) return false;
  char* end = nullptr;
  std::strtod(number.c_str(), &end);
  return end == number.c_str() + number.size();
}

}  // namespace sonarslam::report
