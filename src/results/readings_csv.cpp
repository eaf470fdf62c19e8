#include <sonarslam/core/atomic_file.h>
#include "results/row_reader.h"
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/results/slam_csv.h>

#include <iomanip>
#include <map>
#include <sstream>

namespace sonarslam::results
{
namespace
{
const char* const kReadingsHeader =
    "step,time,landmark_id,type,sensor_x,sensor_y,sensor_yaw,range,sigma";
}  // namespace

std::string readingsHeader() { return std::string(kReadingsHeader) + "\n"; }

std::string readingRow(const ReadingUpdate& r)
{
  std::ostringstream out;
  out << std::setprecision(17) << r.step << ',' << r.time << ',' << r.landmarkId << ','
      << toString(r.type) << ',' << r.transducer.x << ',' << r.transducer.y << ','
      << r.transducer.phi << ',' << r.range << ',' << r.sigma << '\n';
  return out.str();
}

void writeReadingsCsv(const std::string& path, const std::vector<ReadingUpdate>& rows)
{
  std::string text = readingsHeader();
  for (const auto& row : rows) text += readingRow(row);
  writeTextFileAtomically(path, text);
}

std::vector<ReadingUpdate> readReadingsCsv(const std::string& path)
{
  const CsvTable table = readWithHeader(path, kReadingsHeader);
  std::vector<ReadingUpdate> rows;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const RowReader row(table, r);
    ReadingUpdate u;
    u.step = static_cast<std::size_t>(row.whole("step", 0));
    u.time = row.number("time");
    u.landmarkId = static_cast<int>(row.whole("landmark_id", -2147483648.0));
    u.type = row.type();
    u.transducer = Pose2(row.number("sensor_x"), row.number("sensor_y"), row.number("sensor_yaw"));
    u.range = row.number("range");
    if (!(u.range > 0)) row.fail("range", "must be positive");
    u.sigma = row.number("sigma");
    if (!(u.sigma > 0)) row.fail("sigma", "must be positive");
    rows.push_back(u);
  }
  return rows;
}

void applyMerges(std::vector<ReadingUpdate>& readings, const std::vector<LandmarkMerge>& merges)
{
  relabelMerged(readings, merges);
}

}  // namespace sonarslam::results
