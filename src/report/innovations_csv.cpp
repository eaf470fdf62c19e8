#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/innovations_csv.h>
#include <sonarslam/report/input_error.h>

#include <cmath>
#include <limits>

namespace sonarslam::report
{
InnovationLog readInnovations(const std::string& path)
{
  const CsvTable table = CsvTable::read(path);
  const std::size_t step = table.requiredColumn("step"), time = table.requiredColumn("time"),
                    id = table.requiredColumn("landmark_id"), type = table.requiredColumn("type");
  const std::size_t nu[2] = {table.requiredColumn("nu0"), table.requiredColumn("nu1")};
  const std::size_t bound[2] = {table.requiredColumn("bound0"), table.requiredColumn("bound1")};
  InnovationLog log;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const auto where = path + ":" + std::to_string(table.lineOf(r)) + ": ";
    InnovationRow row;
    const double stepNumber = table.number(r, step);
    if (stepNumber < 0 || stepNumber != std::floor(stepNumber))
      throw ReportInputError(where + "step must be a non-negative integer");
    row.step = static_cast<std::size_t>(stepNumber);
    row.time = table.number(r, time);
    row.landmarkId = static_cast<int>(table.number(r, id));
    row.type = table.text(r, type);
    if (row.type != "point" && row.type != "line")
      throw ReportInputError(where + "type must be 'point' or 'line', not '" + row.type + "'");
    bool finite = true;
    for (int k = 0; k < 2; ++k)
    {
      row.innovation[k] = table.anyNumber(r, nu[k]);
      row.bound2Sigma[k] = table.anyNumber(r, bound[k]);
      finite = finite && std::isfinite(row.innovation[k]) && std::isfinite(row.bound2Sigma[k]);
      if (row.bound2Sigma[k] < 0) throw ReportInputError(where + "negative bound");
    }
    if (finite)
      log.rows.push_back(row);
    else
      log.nonFiniteLines.push_back(table.lineOf(r));
  }
  return log;
}

double fractionWithinBounds(const std::vector<InnovationRow>& rows, const std::string& type)
{
  std::size_t inside = 0, total = 0;
  for (const auto& row : rows)
  {
    if (!type.empty() && row.type != type) continue;
    for (int k = 0; k < 2; ++k)
    {
      ++total;
      if (std::abs(row.innovation[k]) <= row.bound2Sigma[k]) ++inside;
    }
  }
  return total ? double(inside) / total : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace sonarslam::report
