// Fuzz target: the rawlog reader (sonarslam::io::readRun).
//
// The bytes are written to a temporary file and read as a rawlog, once strictly and once with
// allowTruncated. io::RawlogError is the reader's documented error; any other exception, a
// crash, a sanitizer report or a hang is a finding.
#include "fuzz_support.h"

#include <sonarslam/io/rawlog_reader.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("input.rawlog", fuzz::textOf(data, size));
  for (const bool allowTruncated : {false, true})
  {
    io::RawlogReadOptions options;
    options.allowTruncated = allowTruncated;
    try
    {
      const io::Run run = io::readRun(file.path(), options);
      // Touch what was read so that nothing is optimised away.
      volatile std::size_t steps = run.steps.size();
      (void)steps;
    }
    catch (const io::RawlogError& e)
    {
      sonarslam::fuzz::handled(e);
    }
  }
  return 0;
}
