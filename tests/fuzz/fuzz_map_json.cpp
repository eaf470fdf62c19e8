// Fuzz target: the map.json reader (results::readMapJson, documented to throw
// results::FormatError naming the file and entry). Any other exception (nlohmann::json's own
// exceptions are not FormatError), a crash or a sanitizer report is a finding.
#include "fuzz_support.h"

#include <sonarslam/results/map_json.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("map.json", fuzz::textOf(data, size));
  try
  {
    volatile std::size_t n = results::readMapJson(file.path()).size();
    (void)n;
  }
  catch (const results::FormatError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
