#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/detected_features.h>

namespace sonarslam::report
{
namespace
{
/// The numbers in `columns` of one row, when all of those cells are filled.
std::optional<std::vector<double>> filledNumbers(const CsvTable& table, std::size_t row,
                                                 const std::vector<std::size_t>& columns)
{
  std::vector<double> values;
  for (const auto column : columns)
  {
    const auto value = table.optionalNumber(row, column);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

std::optional<std::vector<std::size_t>> columnsOf(const CsvTable& table,
                                                  const std::vector<std::string>& names)
{
  if (!table.hasColumns(names)) return std::nullopt;
  std::vector<std::size_t> columns;
  for (const auto& name : names) columns.push_back(*table.column(name));
  return columns;
}
}  // namespace

DetectedFeatures worldFeatures(const CsvTable& table)
{
  const auto pointColumns = columnsOf(table, {"world_x", "world_y"});
  // The contract's names, or those `sonarslam detect` writes.
  auto lineColumns = columnsOf(table, {"world_x0", "world_y0", "world_x1", "world_y1"});
  if (!lineColumns)
    lineColumns =
        columnsOf(table, {"world_end_a_x", "world_end_a_y", "world_end_b_x", "world_end_b_y"});
  const auto typeColumn = table.column("type");
  DetectedFeatures features;
  features.hasWorldColumns = pointColumns || lineColumns;
  for (std::size_t row = 0; row < table.rowCount(); ++row)
  {
    const std::string type = typeColumn ? table.text(row, *typeColumn) : std::string();
    if (lineColumns && (type == "line" || type.empty()))
      if (const auto v = filledNumbers(table, row, *lineColumns))
      {
        features.lines.push_back({Point2((*v)[0], (*v)[1]), Point2((*v)[2], (*v)[3])});
        continue;
      }
    if (pointColumns && (type == "point" || type.empty()))
      if (const auto v = filledNumbers(table, row, *pointColumns))
        features.points.emplace_back((*v)[0], (*v)[1]);
  }
  return features;
}

}  // namespace sonarslam::report
