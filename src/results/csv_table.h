#pragma once
/// A CSV file with a header line, read so that columns are found by name, not by position.

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::results
{
/// The cells of a CSV file, as text, with the header naming the columns. Fields may be
/// double-quoted (a quote inside a quoted field is written twice); blank lines are skipped.
class CsvTable
{
 public:
  /// Reads `path`. Throws FormatError naming file and line for an unreadable file, an
  /// empty file, a duplicate column name or a row with a different number of fields.
  static CsvTable read(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rowCount() const { return rows_.size(); }

  /// Index of the column called `name`, if there is one.
  std::optional<std::size_t> column(const std::string& name) const;
  /// Index of the column called `name`; throws FormatError naming the file when absent.
  std::size_t requiredColumn(const std::string& name) const;
  bool hasColumns(const std::vector<std::string>& names) const;

  /// The text of one cell (row counted from 0, after the header).
  const std::string& text(std::size_t row, std::size_t column) const;
  /// The cell as a finite number; throws FormatError naming file, line and column otherwise.
  double number(std::size_t row, std::size_t column) const;
  /// The cell as a number that may be NaN or infinite ("nan", "-nan", "inf"); throws
  /// FormatError naming file, line and column for text that is no number at all.
  double anyNumber(std::size_t row, std::size_t column) const;
  /// The cell as a finite number, or nothing when the cell is empty.
  std::optional<double> optionalNumber(std::size_t row, std::size_t column) const;

  /// Line of the file that holds a row (1-based, for messages).
  std::size_t lineOf(std::size_t row) const { return lines_[row]; }

 private:
  std::string path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> lines_;
};

}  // namespace sonarslam::results
