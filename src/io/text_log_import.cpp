#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/io/text_log_import.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sonarslam::io
{
void TextLogFormat::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                       const std::string& section)
{
  OptionReader in(config, section);
  timeUnit = in.real("time_unit_s", timeUnit, 1e-12, 1e6);
  rangeUnit = in.real("range_unit_m", rangeUnit, 1e-9, 1e3);
  positionUnit = in.real("position_unit_m", positionUnit, 1e-9, 1e3);
  angleUnitDeg = in.real("angle_unit_deg", angleUnitDeg, 1e-9, 1e3);
  noEchoValue = in.real("no_echo_value", noEchoValue, 0.0, 1e12);
  sensorHeadingsDeg = in.reals("sensor_headings_deg", sensorHeadingsDeg, -360.0, 360.0);
  sensorX = in.reals("sensor_x_m", sensorX, -10.0, 10.0);
  sensorY = in.reals("sensor_y_m", sensorY, -10.0, 10.0);
  apertureDeg = in.real("aperture_deg", apertureDeg, 0.1, 179.0);
  minRange = in.real("min_range_m", minRange, 0.0, 100.0);
  maxRange = in.real("max_range_m", maxRange, 0.01, 1000.0);
  in.rejectUnknownKeys();
  const std::size_t n = sensorHeadingsDeg.size();
  if (n == 0) throw ConfigError(in.where("sensor_headings_deg") + ": no sensors given");
  for (const auto* list : {&sensorX, &sensorY})
    if (!list->empty() && list->size() != n)
      throw ConfigError("[" + section + "] sensor_x_m / sensor_y_m must list " +
                        std::to_string(n) + " values, one per heading");
}

namespace
{
std::vector<std::vector<double>> readRows(const std::string& path, std::size_t columns)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  std::string line;
  for (std::size_t lineNumber = 1; std::getline(in, line); ++lineNumber)
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    double value;
    while (fields >> value) row.push_back(value);
    const std::string where = path + ":" + std::to_string(lineNumber);
    if (!fields.eof())
      throw std::runtime_error(where + ": not a number in the row");
    if (row.size() != columns)
      throw std::runtime_error(where + ": " + std::to_string(row.size()) + " columns, expected " +
                               std::to_string(columns));
    for (const double v : row)
      if (!std::isfinite(v)) throw std::runtime_error(where + ": non-finite value");
    if (!rows.empty() && row[0] < rows.back()[0])
      throw std::runtime_error(where + ": timestamp goes backwards");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw std::runtime_error(path + ": no data rows");
  return rows;
}

std::shared_ptr<const SonarRing> ringOf(const TextLogFormat& format)
{
  std::vector<SonarSensor> sensors;
  for (std::size_t i = 0; i < format.sensorHeadingsDeg.size(); ++i)
    sensors.push_back({static_cast<int>(i + 1),
                       Pose2(format.sensorX.empty() ? 0.0 : format.sensorX[i],
                             format.sensorY.empty() ? 0.0 : format.sensorY[i],
                             degToRad(format.sensorHeadingsDeg[i]))});
  return std::make_shared<const SonarRing>(std::move(sensors), degToRad(format.apertureDeg),
                                           format.minRange, format.maxRange);
}
}  // namespace

std::vector<Step> importTextLog(const std::string& rangesPath, const std::string& posesPath,
                                const TextLogFormat& format)
{
  const std::size_t sensors = format.sensorHeadingsDeg.size();
  const auto rangeRows = readRows(rangesPath, 1 + sensors);
  const auto poseRows = readRows(posesPath, 4);
  const auto ring = ringOf(format);
  std::vector<Step> steps;
  std::size_t pose = 0;
  for (std::size_t row = 0; row < rangeRows.size(); ++row)
  {
    const auto& r = rangeRows[row];
    while (pose + 1 < poseRows.size() && poseRows[pose + 1][0] <= r[0]) ++pose;
    if (poseRows[pose][0] > r[0])
      throw std::runtime_error(rangesPath + ": range row " + std::to_string(row + 1) +
                               " (t=" + std::to_string(r[0]) + ") comes before the first pose");
    Step step;
    step.index = steps.size();
    step.time = r[0] * format.timeUnit;
    const auto& p = poseRows[pose];
    step.odometry = Pose2(p[1] * format.positionUnit, p[2] * format.positionUnit,
                          wrapToPi(degToRad(p[3] * format.angleUnitDeg)));
    step.scan.ring = ring;
    step.scan.ranges.assign(sensors, std::nullopt);
    for (std::size_t column = 0; column < sensors; ++column)
    {
      const double value = r[1 + column];
      if (value < 0)
        throw std::runtime_error(rangesPath + ": range row " + std::to_string(row + 1) +
                                 ", sensor column " + std::to_string(column + 1) +
                                 ": negative range " + std::to_string(value));
      const double metres = value * format.rangeUnit;
      if (value > 0 && value < format.noEchoValue && metres < format.maxRange)
        step.scan.ranges[*ring->indexOfId(static_cast<int>(column + 1))] = metres;
    }
    steps.push_back(std::move(step));
  }
  return steps;
}

}  // namespace sonarslam::io
