#include "figures/panels.h"
#include "plot/axes.h"
#include "plot/style.h"

#include <sonarslam/report/figure.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::report
{
PixelRect reportPanelArea(int index, int count)
{
  return plot::panelArea(kFigureWidth, kFigureHeight, index, count);
}

void drawPanel(cv::Mat& image, int index, int count, const std::vector<Series>& series,
               const std::string& xLabel, const std::string& yLabel)
{
  Bounds bounds;
  double largest = 0;
  for (const auto& s : series)
    for (std::size_t k = 0; k < s.time.size(); ++k)
    {
      bounds.include(s.time[k], s.value[k]);
      if (std::isfinite(s.value[k])) largest = std::max(largest, std::abs(s.value[k]));
    }
  // A flat series still gets a readable y range: 1e-3 of its magnitude, or 1e-3 units.
  const double minimumSpan = 1e-3 * std::max(1.0, largest);
  const WorldToPixel transform =
      WorldToPixel::stretched(bounds.padded(0.05, minimumSpan), reportPanelArea(index, count));
  plot::drawAxes(image, transform, xLabel, yLabel);
  const PixelRect& area = transform.area();
  // Keep strokes inside the panel's frame.
  cv::Mat inside = image(cv::Rect(area.left, area.top, area.width, area.height));
  const cv::Point offset(-area.left, -area.top);
  for (const auto& s : series)
  {
    std::vector<cv::Point> pixels;
    for (std::size_t k = 0; k < s.time.size(); ++k)
      if (std::isfinite(s.value[k]))
        pixels.push_back(plot::toCv(transform.toPixel(s.time[k], s.value[k])) + offset);
    if (s.asDots)
      for (const auto& p : pixels) cv::circle(inside, p, 2, s.colour, cv::FILLED, cv::LINE_AA);
    else if (pixels.size() >= 2)
      cv::polylines(inside, pixels, false, s.colour, 1, cv::LINE_AA);
  }
}

}  // namespace sonarslam::report
