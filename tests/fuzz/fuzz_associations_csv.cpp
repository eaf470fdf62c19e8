// Fuzz target: the associations.csv reader (results::readAssociationsCsv, documented to throw
// results::FormatError naming file, line and column). Any other exception, a crash or a
// sanitizer report is a finding.
#include "fuzz_support.h"

#include <sonarslam/results/slam_csv.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("associations.csv", fuzz::textOf(data, size));
  try
  {
    volatile std::size_t n = results::readAssociationsCsv(file.path()).size();
    (void)n;
  }
  catch (const results::FormatError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
