#include "figures/panels.h"
#include "plot/axes.h"
#include "plot/style.h"

#include <sonarslam/report/figure.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::report
{
namespace
{
/// Fraction of a series' values, by magnitude, that always fit inside the panel's range.
constexpr double kFittedQuantile = 0.99;

/// The magnitude below which kFittedQuantile of the finite values lie.
double quantileMagnitude(const std::vector<double>& values)
{
  std::vector<double> magnitudes;
  for (const double v : values)
    if (std::isfinite(v)) magnitudes.push_back(std::abs(v));
  if (magnitudes.empty()) return 0;
  const auto k = static_cast<std::size_t>(kFittedQuantile * (magnitudes.size() - 1));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + k, magnitudes.end());
  return magnitudes[k];
}

Bounds panelBounds(const std::vector<Series>& series)
{
  Bounds bounds;
  for (const auto& s : series)
  {
    const double limit = s.mayHaveOutliers ? quantileMagnitude(s.value) : INFINITY;
    for (std::size_t k = 0; k < s.time.size(); ++k)
      if (std::abs(s.value[k]) <= limit) bounds.include(s.time[k], s.value[k]);
  }
  return bounds;
}
}  // namespace

PixelRect reportPanelArea(int index, int count)
{
  return plot::panelArea(kFigureWidth, kFigureHeight, index, count);
}

PanelClipping drawPanel(cv::Mat& image, int index, int count, const std::vector<Series>& series,
                        const std::string& xLabel, const std::string& yLabel)
{
  const Bounds bounds = panelBounds(series);
  // A flat series still gets a readable range: 1 s of time, 1e-3 of its magnitude in value.
  const double magnitude = std::max({1.0, std::abs(bounds.yMin), std::abs(bounds.yMax)});
  const WorldToPixel transform = WorldToPixel::stretched(bounds.padded(0.05, 1.0, 1e-3 * magnitude),
                                                         reportPanelArea(index, count));
  plot::drawAxes(image, transform, xLabel, yLabel);
  const PixelRect& area = transform.area();
  const Bounds& visible = transform.visible();
  // Keep strokes inside the panel's frame.
  cv::Mat inside = image(cv::Rect(area.left, area.top, area.width, area.height));
  const cv::Point offset(-area.left, -area.top);
  PanelClipping clipping;
  for (const auto& s : series)
  {
    std::vector<cv::Point> pixels;
    for (std::size_t k = 0; k < s.time.size(); ++k)
    {
      if (!std::isfinite(s.value[k])) continue;
      const double shown = std::clamp(s.value[k], visible.yMin, visible.yMax);
      if (shown != s.value[k])
      {
        ++clipping.values;
        clipping.largestMagnitude = std::max(clipping.largestMagnitude, std::abs(s.value[k]));
      }
      pixels.push_back(plot::toCv(transform.toPixel(s.time[k], shown)) + offset);
    }
    if (s.asDots)
      for (const auto& p : pixels) cv::circle(inside, p, 2, s.colour, cv::FILLED, cv::LINE_AA);
    else if (pixels.size() >= 2)
      cv::polylines(inside, pixels, false, s.colour, 1, cv::LINE_AA);
  }
  return clipping;
}

}  // namespace sonarslam::report
