// Fuzz target: the smoother's associations.csv reader (smooth::readAssociationsCsv, documented
// to throw std::runtime_error naming file, line and column). Any other exception, a crash or a
// sanitizer report is a finding.
#include "fuzz_support.h"

#include <sonarslam/smooth/association.h>

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("associations.csv", fuzz::textOf(data, size));
  try
  {
    volatile std::size_t n = smooth::readAssociationsCsv(file.path()).size();
    (void)n;
  }
  catch (const std::runtime_error& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
