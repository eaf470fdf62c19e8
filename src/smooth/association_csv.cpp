#include <sonarslam/core/number_text.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/smooth/association.h>
#include <sonarslam/smooth/whitening.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace sonarslam::smooth
{
namespace
{
const char* const kHeader = "step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised";

std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string trimmed(const std::string& s)
{
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

/// Parses fields of one row, naming file, line and column in every error.
class RowParser
{
 public:
  RowParser(const std::string& path, std::size_t lineNumber, std::vector<std::string> fields)
      : path_(path), lineNumber_(lineNumber), fields_(std::move(fields))
  {
  }

  [[noreturn]] void fail(const std::string& column, const std::string& problem) const
  {
    throw std::runtime_error(path_ + ":" + std::to_string(lineNumber_) + ": column '" +
                             column + "': " + problem);
  }

  double real(std::size_t index, const std::string& column) const
  {
    const std::string text = trimmed(fields_.at(index));
    const auto value = parseNumber(text);
    if (!value) fail(column, "'" + text + "' is not a finite number");
    return *value;
  }

  long long whole(std::size_t index, const std::string& column) const
  {
    const double value = real(index, column);
    if (value != std::floor(value)) fail(column, "'" + fields_.at(index) + "' is not whole");
    if (std::fabs(value) > 9.0e15)  // beyond it a double is no exact integer; 2^63 would be UB
      fail(column, "'" + fields_.at(index) + "' is out of range");
    return static_cast<long long>(value);
  }

  const std::string& text(std::size_t index) const { return fields_.at(index); }

 private:
  const std::string& path_;
  std::size_t lineNumber_;
  std::vector<std::string> fields_;
};

Association parseRow(const RowParser& row)
{
  Association a;
  const long long step = row.whole(0, "step");
  if (step < 0) row.fail("step", "negative step index");
  a.step = static_cast<std::size_t>(step);
  a.time = row.real(1, "time");
  a.landmarkId = static_cast<int>(row.whole(2, "landmark_id"));
  try
  {
    a.type = parseLandmarkType(trimmed(row.text(3)));
  }
  catch (const std::invalid_argument& e)
  {
    row.fail("type", e.what());
  }
  a.measurement = {row.real(4, "z0"), row.real(5, "z1")};
  if (a.type == LandmarkType::Line && a.measurement[0] < 0)
    row.fail("z0", "a line's rho must be >= 0");
  const double r00 = row.real(6, "r00"), r01 = row.real(7, "r01"), r11 = row.real(8, "r11");
  a.covariance << r00, r01, r01, r11;
  if (!isSymmetricPositiveDefinite<2>(a.covariance))
    row.fail("r00,r01,r11", "covariance is not positive definite");
  const long long initialised = row.whole(9, "initialised");
  if (initialised != 0 && initialised != 1) row.fail("initialised", "must be 0 or 1");
  a.initialised = initialised == 1;
  return a;
}
}  // namespace

std::vector<Association> readAssociationsCsv(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the associations file");
  std::string line;
  if (!std::getline(in, line) || trimmed(line) != kHeader)
    throw std::runtime_error(path + ":1: expected the header '" + std::string(kHeader) + "'");
  std::vector<Association> rows;
  for (std::size_t lineNumber = 2; std::getline(in, line); ++lineNumber)
  {
    if (trimmed(line).empty()) continue;
    auto fields = splitCsv(line);
    if (fields.size() != 10)
      throw std::runtime_error(path + ":" + std::to_string(lineNumber) + ": expected 10 fields, found " +
                               std::to_string(fields.size()));
    rows.push_back(parseRow(RowParser(path, lineNumber, std::move(fields))));
  }
  return rows;
}

void writeAssociationsCsv(const std::string& path, const std::vector<Association>& associations)
{
  std::ostringstream out;
  out << kHeader << "\n" << std::setprecision(17);
  for (const auto& a : associations)
    out << a.step << "," << a.time << "," << a.landmarkId << "," << toString(a.type) << ","
        << a.measurement[0] << "," << a.measurement[1] << "," << a.covariance(0, 0) << ","
        << a.covariance(0, 1) << "," << a.covariance(1, 1) << "," << (a.initialised ? 1 : 0)
        << "\n";
  writeTextFileAtomically(path, out.str());
}

}  // namespace sonarslam::smooth
