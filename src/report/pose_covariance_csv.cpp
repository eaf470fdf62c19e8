#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/input_error.h>
#include <sonarslam/report/pose_covariance_csv.h>

namespace sonarslam::report
{
std::vector<PoseCovarianceRow> readPoseCovariances(const std::string& path)
{
  const CsvTable table = CsvTable::read(path);
  const std::size_t step = table.requiredColumn("step"), time = table.requiredColumn("time");
  const std::size_t pxx = table.requiredColumn("pxx"), pxy = table.requiredColumn("pxy"),
                    pxt = table.requiredColumn("pxt"), pyy = table.requiredColumn("pyy"),
                    pyt = table.requiredColumn("pyt"), ptt = table.requiredColumn("ptt");
  std::vector<PoseCovarianceRow> rows;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    PoseCovarianceRow row;
    const double stepNumber = table.number(r, step);
    if (stepNumber < 0)
      throw ReportInputError(path + ":" + std::to_string(table.lineOf(r)) + ": negative step");
    row.step = static_cast<std::size_t>(stepNumber);
    row.time = table.number(r, time);
    row.pxx = table.number(r, pxx);
    row.pxy = table.number(r, pxy);
    row.pxt = table.number(r, pxt);
    row.pyy = table.number(r, pyy);
    row.pyt = table.number(r, pyt);
    row.ptt = table.number(r, ptt);
    if (row.pxx < 0 || row.pyy < 0 || row.ptt < 0)
      throw ReportInputError(path + ":" + std::to_string(table.lineOf(r)) +
                             ": negative variance on the diagonal");
    rows.push_back(row);
  }
  return rows;
}

}  // namespace sonarslam::report
