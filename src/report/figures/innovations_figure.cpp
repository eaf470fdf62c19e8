// innovations.png: the EKF's innovations against their 2-sigma bounds, as the paper's Fig. 8b.

#include "figures/figures.h"
#include "quantity.h"
#include "figures/panels.h"
#include "plot/axes.h"
#include "plot/legend.h"
#include "plot/primitives.h"
#include "plot/style.h"

#include <algorithm>
#include <cstdio>

namespace sonarslam::report
{
namespace
{
/// One innovation component of one landmark type, with its name on the figure.
struct Component
{
  std::string type;
  int index;
  std::string name;
};

std::string percent(double fraction) { return formatQuantity(fraction, Unit::Percent); }

/// The innovation of one component and its two bounds (+2 sigma, -2 sigma) as series.
std::vector<Series> componentSeries(const std::vector<results::Innovation>& rows, const Component& c,
                                    double startTime, double& inside)
{
  Series nu{{}, {}, plot::kEkf, true, false}, upper{{}, {}, plot::kBound, true, true},
      lower{{}, {}, plot::kBound, true, true};
  std::size_t within = 0;
  for (const auto& row : rows)
  {
    if (results::toString(row.type) != c.type || c.index >= row.components) continue;
    nu.time.push_back(row.time - startTime);
    nu.value.push_back(row.innovation[c.index]);
    upper.time.push_back(row.time - startTime);
    upper.value.push_back(row.bound2Sigma[c.index]);
    lower.time.push_back(row.time - startTime);
    lower.value.push_back(-row.bound2Sigma[c.index]);
    if (std::abs(row.innovation[c.index]) <= row.bound2Sigma[c.index]) ++within;
  }
  inside = nu.time.empty() ? 0.0 : double(within) / nu.time.size();
  // Bounds first so that the innovations are drawn on top of them.
  return {upper, lower, nu};
}
}  // namespace

FigureOutcome drawInnovationsFigure(const FigureContext& context)
{
  FigureOutcome outcome{"innovations.png", std::nullopt, ""};
  if (!context.folder.innovations)
  {
    outcome.omittedBecause = "innovations.csv is not in the result folder";
    return outcome;
  }
  const auto& rows = context.folder.innovations->rows;
  std::vector<Component> components;
  for (const std::string type : {"point", "line"})
  {
    const bool present =
        std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return results::toString(r.type) == type; });
    if (!present) continue;
    const bool line = type == "line";
    components.push_back({type, 0, type + " nu0" + (line ? " (rho)" : "")});
    components.push_back({type, 1, type + " nu1" + (line ? " (alpha)" : "")});
  }
  if (components.empty())
  {
    outcome.omittedBecause = "innovations.csv holds no updates";
    return outcome;
  }
  cv::Mat image = plot::blankFigure();
  plot::drawTitle(image, "Innovations with their 2-sigma bounds");
  std::string caption =
      "Each EKF update's innovation (blue dots) against +-2 sigma of its "
      "predicted covariance (grey), one panel per component, from "
      "innovations.csv (" +
      std::to_string(rows.size()) +
      " updates). "
      "Inside the bounds:";
  const int count = static_cast<int>(components.size());
  for (int i = 0; i < count; ++i)
  {
    double inside = 0;
    const auto series = componentSeries(rows, components[i], context.runStartTime(), inside);
    const PanelClipping clipped =
        drawPanel(image, i, count, series, i + 1 == count ? "time since start [s]" : "",
                  components[i].name + ": " + percent(inside) + " inside 2 sigma");
    caption += " " + components[i].name + " " + percent(inside);
    if (clipped.values)
      caption += " (" + std::to_string(clipped.values) +
                 " bound values beyond the plotted range are drawn on its edge; the largest is " +
                 formatQuantity(clipped.largestMagnitude, Unit::Plain) + ")";
    caption += i + 1 < count ? "," : ".";
  }
  caption += " A consistent filter keeps about 95 % inside.";
  if (const auto setAside = context.folder.innovations->nonFiniteLines.size())
    caption += " " + std::to_string(setAside) +
               " update(s) with a NaN or infinite value are not drawn (see Consistency).";
  plot::drawLegend(image, {{"innovation", plot::kEkf, plot::Marker::Dot},
                           {"+-2 sigma", plot::kBound, plot::Marker::Dot}});
  plot::writePng(context.outputPath(outcome.file), image);
  outcome.figure = Figure{outcome.file, "Innovations", caption};
  return outcome;
}

}  // namespace sonarslam::report
