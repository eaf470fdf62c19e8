// Fuzz target: the text-log importer (sonarslam::io::importTextLog) with the Udacity RoboND
// 8-sonar format of config/udacity_robond_8sonar.ini (ranges in mm, poses in mm and tenths of
// a degree, no echo at 5110).
//
// Input: when the bytes hold a line "%%", the part before it is the ranges file and the part
// after it the poses file. Otherwise the bytes are imported twice: as the ranges file with a
// fixed valid poses file, and as the poses file with a fixed valid ranges file. The importer
// documents std::runtime_error naming file and line; any other exception, a crash or a
// sanitizer report is a finding.
#include "fuzz_support.h"

#include <sonarslam/io/text_log_import.h>

#include <stdexcept>

namespace
{
const char* const kValidRanges =
    "1000 5110 820 640 1500 1510 660 830 5110\n"
    "1200 5110 815 650 1480 1490 665 835 5110\n"
    "1400 2900 810 655 1470 1470 670 840 3000\n";
const char* const kValidPoses =
    "900 0 0 0\n"
    "1100 10 0 5\n"
    "1300 20 1 10\n";

sonarslam::io::TextLogFormat udacityFormat()
{
  sonarslam::io::TextLogFormat format;
  format.timeUnit = 0.001;
  format.rangeUnit = 0.001;
  format.positionUnit = 0.001;
  format.angleUnitDeg = 0.1;
  format.noEchoValue = 5110;
  format.sensorHeadingsDeg = {-90, -37.5, -22.5, -7.5, 7.5, 22.5, 37.5, 90};
  format.apertureDeg = 15;
  format.minRange = 0.15;
  format.maxRange = 5.11;
  return format;
}

void import(const std::string& ranges, const std::string& poses)
{
  using namespace sonarslam;
  static const io::TextLogFormat format = udacityFormat();
  const fuzz::TempFile rangesFile("ranges.txt", ranges);
  const fuzz::TempFile posesFile("poses.txt", poses);
  try
  {
    volatile std::size_t n = io::importTextLog(rangesFile.path(), posesFile.path(), format).size();
    (void)n;
  }
  catch (const std::runtime_error& e)
  {
    sonarslam::fuzz::handled(e);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text = sonarslam::fuzz::textOf(data, size);
  const std::string separator = "\n%%\n";
  const std::size_t at = text.find(separator);
  if (at != std::string::npos)
  {
    import(text.substr(0, at + 1), text.substr(at + separator.size()));
  }
  else
  {
    import(text, kValidPoses);
    import(kValidRanges, text);
  }
  return 0;
}
