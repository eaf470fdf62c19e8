// Fuzz target: the features.csv reader (results::readFeaturesCsv) and the CSV table under it
// (results::CsvTable), both documented to throw results::FormatError. Every cell is also
// read as a number through CsvTable's accessors. Any other exception, a crash or a sanitizer
// report is a finding.
#include "fuzz_support.h"

#include "results/csv_table.h"
#include <sonarslam/results/features_csv.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  const fuzz::TempFile file("features.csv", fuzz::textOf(data, size));
  try
  {
    const results::CsvTable table = results::CsvTable::read(file.path());
    try
    {
      const results::WorldFeatures features = results::readFeaturesCsv(file.path());
      volatile std::size_t n = features.points.size() + features.lines.size();
      (void)n;
    }
    catch (const results::FormatError& e)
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
        catch (const results::FormatError& e)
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
      catch (const results::FormatError& e)
      {
        sonarslam::fuzz::handled(e);
      }
    }
  }
  catch (const results::FormatError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
