// Fuzz target: the report's features.csv reader: report::CsvTable::read and
// report::worldFeatures, both documented to throw report::ReportInputError. Every cell is also
// read as a number through CsvTable's accessors. Any other exception, a crash or a sanitizer
// report is a finding.
#include "fuzz_support.h"

#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/detected_features.h>
#include <sonarslam/report/input_error.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("features.csv", fuzz::textOf(data, size));
  try
  {
    const report::CsvTable table = report::CsvTable::read(file.path());
    try
    {
      const report::DetectedFeatures features = report::worldFeatures(table);
      volatile std::size_t n = features.points.size() + features.lines.size();
      (void)n;
    }
    catch (const report::ReportInputError& e)
    {
      sonarslam::fuzz::handled(e);
    }
    for (std::size_t row = 0; row < table.rowCount(); ++row)
      for (std::size_t column = 0; column < table.header().size(); ++column)
      {
        try
        {
          volatile double a = table.anyNumber(row, column);
          volatile bool b = table.optionalNumber(row, column).has_value();
          volatile double c = table.number(row, column);
          (void)a, (void)b, (void)c;
        }
        catch (const report::ReportInputError& e)
        {
          sonarslam::fuzz::handled(e);
        }
      }
    for (const char* name : {"step", "type", "world_x", "no_such_column"})
    {
      try
      {
        volatile std::size_t c = table.requiredColumn(name);
        (void)c;
      }
      catch (const report::ReportInputError& e)
      {
        sonarslam::fuzz::handled(e);
      }
    }
  }
  catch (const report::ReportInputError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
