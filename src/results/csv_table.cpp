#include "results/csv_table.h"
#include <sonarslam/results/records.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

namespace sonarslam::results
{
namespace
{
/// Splits one CSV line into fields; returns false for an unterminated quoted field.
bool splitFields(const std::string& line, std::vector<std::string>& fields)
{
  fields.assign(1, std::string());
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quoted)
    {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        fields.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        fields.back() += c;
    }
    else if (c == '"')
      quoted = true;
    else if (c == ',')
      fields.emplace_back();
    else if (c != '\r')
      fields.back() += c;
  }
  return !quoted;
}

std::string trimmed(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}
}  // namespace

CsvTable CsvTable::read(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot open");
  CsvTable table;
  table.path_ = path;
  std::string line;
  std::vector<std::string> fields;
  bool haveHeader = false;
  for (std::size_t lineNumber = 1; std::getline(in, line); ++lineNumber)
  {
    if (trimmed(line).empty()) continue;
    if (!splitFields(line, fields))
      throw FormatError(path + ":" + std::to_string(lineNumber) + ": unterminated quote");
    for (auto& field : fields) field = trimmed(field);
    if (!haveHeader)
    {
      const std::set<std::string> distinct(fields.begin(), fields.end());
      if (distinct.size() != fields.size())
        throw FormatError(path + ":" + std::to_string(lineNumber) +
                               ": the header names a column twice");
      table.header_ = fields;
      haveHeader = true;
      continue;
    }
    if (fields.size() != table.header_.size())
      throw FormatError(path + ":" + std::to_string(lineNumber) + ": " +
                             std::to_string(fields.size()) + " fields, the header has " +
                             std::to_string(table.header_.size()));
    table.rows_.push_back(fields);
    table.lines_.push_back(lineNumber);
  }
  if (!haveHeader) throw FormatError(path + ": empty file (no header line)");
  return table;
}

std::optional<std::size_t> CsvTable::column(const std::string& name) const
{
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::requiredColumn(const std::string& name) const
{
  if (const auto index = column(name)) return *index;
  throw FormatError(path_ + ": no column '" + name + "' in the header");
}

bool CsvTable::hasColumns(const std::vector<std::string>& names) const
{
  for (const auto& name : names)
    if (!column(name)) return false;
  return true;
}

const std::string& CsvTable::text(std::size_t row, std::size_t column) const
{
  return rows_.at(row).at(column);
}

std::optional<double> CsvTable::optionalNumber(std::size_t row, std::size_t column) const
{
  const std::string& cell = text(row, column);
  if (cell.empty()) return std::nullopt;
  return number(row, column);
}

double CsvTable::anyNumber(std::size_t row, std::size_t column) const
{
  const std::string& cell = text(row, column);
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size())
    throw FormatError(path_ + ":" + std::to_string(lines_[row]) + ": column '" +
                           header_[column] + "': '" + cell + "' is not a number");
  return value;
}

double CsvTable::number(std::size_t row, std::size_t column) const
{
  const double value = anyNumber(row, column);
  if (!std::isfinite(value))
    throw FormatError(path_ + ":" + std::to_string(lines_[row]) + ": column '" +
                           header_[column] + "': '" + text(row, column) +
                           "' is not a finite number");
  return value;
}

}  // namespace sonarslam::results
