// pose_error.png: position and heading errors against truth, with the EKF's own 2-sigma.

#include "figures/figures.h"
#include "figures/panels.h"
#include "plot/axes.h"
#include "plot/legend.h"
#include "plot/primitives.h"
#include "plot/style.h"

#include <sonarslam/core/angle.h>
#include "report/trajectory_error.h"

#include <cmath>

namespace sonarslam::report
{
namespace
{
enum Component
{
  X,
  Y,
  Heading
};

double componentOf(const PoseError& e, int component)
{
  return component == X ? e.dx : component == Y ? e.dy : radToDeg(e.dtheta);
}

/// +-2 sqrt(variance) of the EKF's pose covariance for one component (heading in degrees).
std::pair<Series, Series> ekfBounds(const std::vector<results::PoseCovariance>& rows, int component,
                                    double startTime)
{
  Series upper{{}, {}, plot::kBound, false, true}, lower{{}, {}, plot::kBound, false, true};
  for (const auto& row : rows)
  {
    const double variance = row.covariance(component, component);  // X, Y, Heading = 0, 1, 2
    const double bound = 2.0 * std::sqrt(variance) * (component == Heading ? radToDeg(1.0) : 1.0);
    upper.time.push_back(row.time - startTime);
    upper.value.push_back(bound);
    lower.time.push_back(row.time - startTime);
    lower.value.push_back(-bound);
  }
  return {upper, lower};
}
}  // namespace

FigureOutcome drawPoseErrorFigure(const FigureContext& context)
{
  const ResultFolder& folder = context.folder;
  FigureOutcome outcome{"pose_error.png", std::nullopt, ""};
  if (!folder.groundTruth)
  {
    outcome.omittedBecause =
        "ground_truth.tum is not in the result folder (a real log, or "
        "one without truth)";
    return outcome;
  }
  if (folder.trajectories.empty())
  {
    outcome.omittedBecause =
        "no estimated trajectory (odometry.tum, ekf.tum, smoother.tum) is "
        "in the result folder";
    return outcome;
  }
  std::vector<std::pair<const Trajectory*, std::vector<PoseError>>> errors;
  for (const auto& trajectory : folder.trajectories)
    errors.emplace_back(&trajectory, trajectoryErrors(trajectory.poses, *folder.groundTruth));

  cv::Mat image = plot::blankFigure();
  plot::drawTitle(image, "Pose error against ground truth");
  const double startTime = context.runStartTime();
  std::size_t clipped = 0;
  const char* names[] = {"x error [m]", "y error [m]", "heading error [deg]"};
  for (int component = X; component <= Heading; ++component)
  {
    std::vector<Series> series;
    if (folder.ekfCovariance)
    {
      auto [upper, lower] = ekfBounds(*folder.ekfCovariance, component, startTime);
      series.push_back(std::move(upper));
      series.push_back(std::move(lower));
    }
    for (const auto& [trajectory, trajectoryErrors] : errors)
    {
      Series s{{}, {}, plot::trajectoryColour(trajectory->source.key), false};
      for (const auto& e : trajectoryErrors)
      {
        s.time.push_back(e.time - startTime);
        s.value.push_back(componentOf(e, component));
      }
      series.push_back(std::move(s));
    }
    clipped += drawPanel(image, component, 3, series,
                         component == Heading ? "time since start [s]" : "", names[component])
                   .values;
  }
  std::vector<plot::LegendEntry> legend;
  std::string caption =
      "Estimate minus truth over time (truth interpolated at each estimate's "
      "time; heading wrapped to +-180 deg) for";
  const char* separator = " ";
  for (const auto& [trajectory, trajectoryErrors] : errors)
  {
    legend.push_back({trajectory->source.label, plot::trajectoryColour(trajectory->source.key),
                      plot::Marker::Line});
    caption += separator + trajectory->source.label + " (" +
               std::to_string(trajectoryErrors.size()) + " poses)";
    separator = ", ";
  }
  if (folder.ekfCovariance)
  {
    legend.push_back({"EKF +-2 sigma", plot::kBound, plot::Marker::Line});
    caption +=
        "; grey: +-2 sigma of the EKF's own pose covariance (ekf_covariance.csv), which a "
        "consistent EKF error stays inside about 95 % of the time.";
  }
  else
    caption += "; the EKF's 2-sigma bounds are not shown (ekf_covariance.csv absent).";
  if (clipped)
    caption += " " + std::to_string(clipped) +
               " bound values beyond the plotted range are drawn on its edge.";
  plot::drawLegend(image, legend);
  plot::writePng(context.outputPath(outcome.file), image);
  outcome.figure = Figure{outcome.file, "Pose error", caption};
  return outcome;
}

}  // namespace sonarslam::report
