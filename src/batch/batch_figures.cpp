// The batch report's figures, drawn with the report stage's OpenCV plotting layer: the ATE of
// each log, the EKF against the smoother, and the configurations compared.

#include "batch_document.h"

#include <plot/axes.h>
#include <plot/legend.h>
#include <plot/primitives.h>
#include <plot/style.h>
#include <sonarslam/report/figure.h>

#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace sonarslam::batch
{
namespace
{
namespace plot = report::plot;
using report::Bounds;
using report::WorldToPixel;

std::optional<double> metric(const JobRow& row, const std::string& column)
{
  if (row.status == "failed") return std::nullopt;
  const auto it = row.metrics.find(column);
  return it == row.metrics.end() ? std::nullopt : it->second;
}

/// A blank figure with its title, and the transform of its one plot area over `bounds`.
WorldToPixel frame(cv::Mat& image, const std::string& title, const Bounds& bounds,
                   const std::string& xLabel, const std::string& yLabel)
{
  image = plot::blankFigure();
  const auto transform = WorldToPixel::stretched(
      bounds, plot::panelArea(report::kFigureWidth, report::kFigureHeight, 0, 1));
  plot::drawAxes(image, transform, xLabel, yLabel);
  plot::drawTitle(image, title);
  return transform;
}

/// ATE of odometry, EKF and smoother for each log, with the best-ranked configuration.
BatchFigure atePerLog(const Aggregate& aggregate, const std::string& outDir)
{
  BatchFigure figure{"batch_ate_per_log.png", "ATE of each log", "", ""};
  const auto ranking = rankConfigurations(aggregate);
  const std::string config = ranking.empty() ? "" : ranking.front().configId;
  std::vector<const JobRow*> rows;
  for (const auto& row : aggregate.rows)
    if (row.configId == config && metric(row, "ate_rmse_m.ekf")) rows.push_back(&row);
  if (rows.empty())
  {
    figure.omittedBecause = "no job has an EKF ATE (no ground truth, or every job failed)";
    return figure;
  }
  const char* estimates[] = {"odometry", "ekf", "smoother"};
  Bounds bounds;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const char* e : estimates)
      if (const auto v = metric(*rows[i], std::string("ate_rmse_m.") + e))
        bounds.include(double(i + 1), 1000.0 * *v);
  bounds.include(0.5, 0.0);
  bounds.include(rows.size() + 0.5, 0.0);
  cv::Mat image;
  const auto transform = frame(image, figure.title + " (" + config + ")", bounds.padded(0.05, 1, 1e-3),
                               "log (row of the jobs table)", "ATE [mm]");
  std::vector<plot::LegendEntry> legend;
  for (int k = 0; k < 3; ++k)
  {
    const cv::Scalar colour = plot::trajectoryColour(estimates[k]);
    legend.push_back({estimates[k], colour, plot::Marker::Dot});
    const double offset = 0.15 * (k - 1);  // side by side, so that equal values stay visible
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (const auto v = metric(*rows[i], std::string("ate_rmse_m.") + estimates[k]))
        plot::drawDot(image, transform, {double(i + 1) + offset, 1000.0 * *v}, 5, colour);
  }
  plot::drawLegend(image, legend);
  plot::writePng((fs::path(outDir) / figure.file).string(), image);
  figure.caption = "Absolute trajectory error (RMSE, mm) of odometry, EKF and smoother on each of "
                   "the " + std::to_string(rows.size()) + " logs with ground truth, for the best-"
                   "ranked configuration " + config + "; logs in the order of the jobs table.";
  return figure;
}

/// EKF ATE against smoother ATE for every job: points above the diagonal are jobs where the
/// online estimate is worse than the offline optimum.
BatchFigure ekfAgainstSmoother(const Aggregate& aggregate, const std::string& outDir)
{
  BatchFigure figure{"batch_ekf_vs_smoother.png", "EKF against the smoother", "", ""};
  std::vector<std::pair<double, double>> points;
  for (const auto& row : aggregate.rows)
  {
    const auto ekf = metric(row, "ate_rmse_m.ekf"), smoother = metric(row, "ate_rmse_m.smoother");
    if (ekf && smoother) points.emplace_back(1000.0 * *smoother, 1000.0 * *ekf);
  }
  if (points.empty())
  {
    figure.omittedBecause = "no job has both an EKF and a smoother ATE";
    return figure;
  }
  Bounds bounds;
  bounds.include(0, 0);
  for (const auto& [x, y] : points) bounds.include(std::max(x, y), std::max(x, y));
  cv::Mat image;
  const auto transform = frame(image, figure.title, bounds.padded(0.05, 1e-3, 1e-3),
                               "smoother ATE [mm]", "EKF ATE [mm]");
  const double top = std::max(bounds.xMax, bounds.yMax);
  plot::drawSegment(image, transform, {0, 0}, {top, top}, plot::kAxisGrey, 1);
  for (const auto& [x, y] : points) plot::drawDot(image, transform, {x, y}, 5, plot::kEkf);
  plot::drawLegend(image, {{"job", plot::kEkf, plot::Marker::Dot},
                           {"EKF = smoother", plot::kAxisGrey, plot::Marker::Line}});
  plot::writePng((fs::path(outDir) / figure.file).string(), image);
  figure.caption = "Each of the " + std::to_string(points.size()) +
                   " jobs with ground truth: the EKF's ATE against the smoother's (the offline "
                   "optimum of the same associations). Above the grey diagonal the online "
                   "estimate is worse than the optimum.";
  return figure;
}

/// The rank-by metric of every log for each configuration (in rank order), with the median.
BatchFigure configurationsCompared(const Aggregate& aggregate, const std::string& outDir)
{
  BatchFigure figure{"batch_configurations.png", "Configurations compared", "", ""};
  const auto ranking = rankConfigurations(aggregate);
  if (ranking.size() < 2)
  {
    figure.omittedBecause = "one configuration only (add --sweep SECTION.KEY=v1,v2,...)";
    return figure;
  }
  const bool metres = aggregate.rankBy.rfind("ate_rmse_m.", 0) == 0;
  const double scale = metres ? 1000.0 : 1.0;
  Bounds bounds;
  std::map<std::string, std::vector<double>> values;
  for (const auto& row : aggregate.rows)
    if (const auto v = metric(row, aggregate.rankBy)) values[row.configId].push_back(scale * *v);
  for (std::size_t r = 0; r < ranking.size(); ++r)
    for (double v : values[ranking[r].configId]) bounds.include(double(r + 1), v);
  if (!bounds.valid)
  {
    figure.omittedBecause = "no job has a value of " + aggregate.rankBy;
    return figure;
  }
  bounds.include(0.5, bounds.yMin);
  bounds.include(ranking.size() + 0.5, bounds.yMax);
  cv::Mat image;
  const std::string unit = metres ? aggregate.rankBy + " [mm]" : aggregate.rankBy;
  const auto transform = frame(image, figure.title + " by " + aggregate.rankBy,
                               bounds.padded(0.05, 1, metres ? 0.1 : 0.01), "rank", unit);
  for (std::size_t r = 0; r < ranking.size(); ++r)
  {
    const double x = double(r + 1);
    for (double v : values[ranking[r].configId]) plot::drawDot(image, transform, {x, v}, 4, plot::kEkf);
    if (ranking[r].median)
      plot::drawSegment(image, transform, {x - 0.3, scale * *ranking[r].median},
                        {x + 0.3, scale * *ranking[r].median}, plot::kBlack, 2);
  }
  plot::drawLegend(image, {{"one log", plot::kEkf, plot::Marker::Dot},
                           {"median over the logs", plot::kBlack, plot::Marker::Line}});
  plot::writePng((fs::path(outDir) / figure.file).string(), image);
  figure.caption = "For each configuration, in rank order (1 = best; ids in the ranking table), "
                   "the value of " + aggregate.rankBy + " on every log and its median.";
  return figure;
}
}  // namespace

std::vector<BatchFigure> drawBatchFigures(const Aggregate& aggregate, const std::string& outDir)
{
  return {atePerLog(aggregate, outDir), ekfAgainstSmoother(aggregate, outDir),
          configurationsCompared(aggregate, outDir)};
}

}  // namespace sonarslam::batch
