// Fuzz target: the two map.json readers, the smoother's (smooth::readLandmarkMap, documented
// to throw std::runtime_error) and the report's (report::readMapJson, documented to throw
// report::ReportInputError). Any other exception (nlohmann::json's own exceptions are not
// std::runtime_error), a crash or a sanitizer report is a finding.
#include "fuzz_support.h"

#include <sonarslam/report/input_error.h>
#include <sonarslam/report/map_json.h>
#include <sonarslam/smooth/landmark_map_json.h>

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("map.json", fuzz::textOf(data, size));
  try
  {
    volatile std::size_t n = smooth::readLandmarkMap(file.path()).size();
    (void)n;
  }
  catch (const std::runtime_error& e)
  {
    sonarslam::fuzz::handled(e);
  }
  try
  {
    volatile std::size_t n = report::readMapJson(file.path()).size();
    (void)n;
  }
  catch (const report::ReportInputError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
