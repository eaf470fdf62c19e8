#pragma once
// Private to the results stage: reading the rows of a row file, with errors naming the file,
// the line and the column (shared by the codecs of slam_csv.cpp and readings_csv.cpp).

#include "results/csv_table.h"
#include <sonarslam/results/records.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sonarslam::results
{
/// The table of `path`, whose header must be `expected` exactly (the files whose columns are a
/// fixed contract: associations.csv, merges.csv, readings.csv).
inline CsvTable readWithHeader(const std::string& path, const std::string& expected)
{
  CsvTable table = CsvTable::read(path);
  std::string header;
  for (const auto& column : table.header()) header += (header.empty() ? "" : ",") + column;
  if (header != expected) throw FormatError(path + ":1: expected the header '" + expected + "'");
  return table;
}

/// One row of a table, with its errors naming file, line and column.
class RowReader
{
 public:
  RowReader(const CsvTable& table, std::size_t row) : table_(table), row_(row) {}

  [[noreturn]] void fail(const std::string& column, const std::string& problem) const
  {
    throw FormatError(table_.path() + ":" + std::to_string(table_.lineOf(row_)) + ": column '" +
                      column + "': " + problem);
  }

  double number(const std::string& column) const
  {
    return table_.number(row_, table_.requiredColumn(column));
  }

  double anyNumber(const std::string& column) const
  {
    return table_.anyNumber(row_, table_.requiredColumn(column));
  }

  /// A whole number in [minimum, 9e15] (beyond it a double is no exact integer).
  long long whole(const std::string& column, double minimum) const
  {
    const double value = number(column);
    const std::string& text = table_.text(row_, table_.requiredColumn(column));
    if (value != std::floor(value)) fail(column, "'" + text + "' is not whole");
    if (value < minimum || std::fabs(value) > 9.0e15) fail(column, "'" + text + "' is out of range");
    return static_cast<long long>(value);
  }

  LandmarkType type() const
  {
    try
    {
      return parseLandmarkType(table_.text(row_, table_.requiredColumn("type")));
    }
    catch (const std::invalid_argument& e)
    {
      fail("type", e.what());
    }
  }

 private:
  const CsvTable& table_;
  std::size_t row_;
};

}  // namespace sonarslam::results
