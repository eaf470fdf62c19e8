#include <sonarslam/core/angle.h>
#include <sonarslam/core/atomic_file.h>
#include "results/csv_table.h"
#include <sonarslam/results/features_csv.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace sonarslam::results
{
namespace
{
Point2 toWorld(const Pose2& pose, const Point2& local)
{
  const Pose2 p = compose(pose, Pose2(local.x, local.y, 0));
  return {p.x, p.y};
}

/// Bus id of ring sensor `index` of the step's ring (-1 when unknown).
int sensorId(const Step& step, std::size_t index)
{
  return step.scan.ring && index < step.scan.ring->size() ? step.scan.ring->sensor(index).id : -1;
}

/// A line feature in the odometry frame of its step: (rho, alpha) and its end points.
struct WorldLine
{
  double rho, alpha;
  Point2 a, b;
};

WorldLine worldLine(const detect::StepFeatures& f, const detect::LineFeature& l)
{
  const double alpha = wrapToPi(l.alpha + f.odometry.phi);
  const double rho = l.rho + f.odometry.x * std::cos(alpha) + f.odometry.y * std::sin(alpha);
  return {rho, alpha, toWorld(f.odometry, l.endpointA), toWorld(f.odometry, l.endpointB)};
}

/// One CSV row, filled by column name. Points fill the point columns, lines the line columns;
/// the others stay empty, so every row has every column.
class FeatureRow
{
 public:
  FeatureRow() : fields_(featureColumns().size()) {}

  template <typename Value>
  FeatureRow& set(const std::string& column, const Value& value)
  {
    const auto& columns = featureColumns();
    const auto at = std::find(columns.begin(), columns.end(), column);
    std::ostringstream text;
    text.precision(9);
    text << std::fixed << value;
    fields_.at(static_cast<std::size_t>(at - columns.begin())) = text.str();
    return *this;
  }

  std::string line() const
  {
    std::string joined;
    for (std::size_t i = 0; i < fields_.size(); ++i) joined += (i ? "," : "") + fields_[i];
    return joined + "\n";
  }

 private:
  std::vector<std::string> fields_;
};

std::string pointRow(const detect::StepFeatures& f, const detect::PointFeature& p, const Step& step)
{
  const Point2 w = toWorld(f.odometry, p.position);
  return FeatureRow()
      .set("step", f.step).set("time", f.time).set("type", "point")
      .set("x", p.position.x).set("y", p.position.y).set("world_x", w.x).set("world_y", w.y)
      .set("cov_xx", p.covariance(0, 0)).set("cov_xy", p.covariance(0, 1))
      .set("cov_yy", p.covariance(1, 1)).set("support", p.supportingIntersections)
      .set("sensor_id", sensorId(step, p.sensorIndex))
      .line();
}

std::string lineRow(const detect::StepFeatures& f, const detect::LineFeature& l, const Step& step)
{
  const WorldLine w = worldLine(f, l);
  return FeatureRow()
      .set("step", f.step).set("time", f.time).set("type", "line")
      .set("rho", l.rho).set("alpha", l.alpha).set("world_rho", w.rho)
      .set("world_alpha", w.alpha).set("cov_rho_rho", l.covariance(0, 0))
      .set("cov_rho_alpha", l.covariance(0, 1)).set("cov_alpha_alpha", l.covariance(1, 1))
      .set("end_a_x", l.endpointA.x).set("end_a_y", l.endpointA.y)
      .set("end_b_x", l.endpointB.x).set("end_b_y", l.endpointB.y)
      .set("world_end_a_x", w.a.x).set("world_end_a_y", w.a.y)
      .set("world_end_b_x", w.b.x).set("world_end_b_y", w.b.y)
      .set("sensor_id", sensorId(step, l.middleSensor))
      .set("line_origin", l.origin == detect::LineOrigin::Motion ? "motion" : "triplet")
      .line();
}
}  // namespace

const std::vector<std::string>& featureColumns()
{
  static const std::vector<std::string> columns = {
      "step", "time", "type", "x", "y", "world_x", "world_y", "cov_xx", "cov_xy", "cov_yy",
      "support", "rho", "alpha", "world_rho", "world_alpha", "cov_rho_rho", "cov_rho_alpha",
      "cov_alpha_alpha", "end_a_x", "end_a_y", "end_b_x", "end_b_y", "world_end_a_x",
      "world_end_a_y", "world_end_b_x", "world_end_b_y", "sensor_id", "line_origin"};
  return columns;
}

std::string featuresCsv(const std::vector<detect::StepFeatures>& features, const std::vector<Step>& steps)
{
  std::string csv;
  const auto& columns = featureColumns();
  for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + columns[i];
  csv += "\n";
  for (std::size_t k = 0; k < features.size(); ++k)
  {
    for (const auto& p : features[k].points) csv += pointRow(features[k], p, steps.at(k));
    for (const auto& l : features[k].lines) csv += lineRow(features[k], l, steps.at(k));
  }
  return csv;
}

void writeFeaturesCsv(const std::string& path, const std::vector<detect::StepFeatures>& features,
                      const std::vector<Step>& steps)
{
  writeTextFileAtomically(path, featuresCsv(features, steps));
}

WorldFeatures worldFeatures(const std::vector<detect::StepFeatures>& features)
{
  // A cell's number as the file holds it: FeatureRow's 9 fixed decimals, read back as the
  // CSV reader reads it.
  const auto written = [](const Point2& p) {
    const auto cell = [](double v) {
      std::ostringstream text;
      text.precision(9);
      text << std::fixed << v;
      return std::strtod(text.str().c_str(), nullptr);
    };
    return Point2(cell(p.x), cell(p.y));
  };
  WorldFeatures world;
  for (const auto& f : features)
  {
    for (const auto& p : f.points) world.points.push_back(written(toWorld(f.odometry, p.position)));
    for (const auto& l : f.lines)
    {
      const WorldLine w = worldLine(f, l);
      world.lines.push_back({written(w.a), written(w.b)});
    }
  }
  return world;
}

WorldFeatures readFeaturesCsv(const std::string& path)
{
  const CsvTable table = CsvTable::read(path);
  const std::size_t type = table.requiredColumn("type");
  const std::size_t px = table.requiredColumn("world_x"), py = table.requiredColumn("world_y");
  const std::size_t ax = table.requiredColumn("world_end_a_x"),
                    ay = table.requiredColumn("world_end_a_y"),
                    bx = table.requiredColumn("world_end_b_x"),
                    by = table.requiredColumn("world_end_b_y");
  WorldFeatures features;
  for (std::size_t row = 0; row < table.rowCount(); ++row)
  {
    const std::string& kind = table.text(row, type);
    if (kind == "point")
      features.points.emplace_back(table.number(row, px), table.number(row, py));
    else if (kind == "line")
      features.lines.push_back({Point2(table.number(row, ax), table.number(row, ay)),
                                Point2(table.number(row, bx), table.number(row, by))});
    else
      throw FormatError(path + ":" + std::to_string(table.lineOf(row)) + ": column 'type': '" +
                        kind + "' is neither 'point' nor 'line'");
  }
  return features;
}

}  // namespace sonarslam::results
