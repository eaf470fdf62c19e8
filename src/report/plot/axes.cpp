#include "plot/axes.h"
#include "plot/style.h"

#include <cmath>
#include <cstdio>

namespace sonarslam::report::plot
{
namespace
{
double niceStep(double span, int targetCount)
{
  const double rough = span / std::max(1, targetCount);
  const double power = std::pow(10.0, std::floor(std::log10(rough)));
  for (const double multiple : {1.0, 2.0, 5.0})
    if (multiple * power >= rough) return multiple * power;
  return 10.0 * power;
}
}  // namespace

std::vector<double> niceTicks(double low, double high, int targetCount)
{
  if (!std::isfinite(low) || !std::isfinite(high) || high <= low) return {};
  const double step = niceStep(high - low, targetCount);
  std::vector<double> ticks;
  for (double k = std::ceil(low / step); k * step <= high + 1e-9 * step; ++k)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);  // no "-0"
  return ticks;
}

double roundNumberAtMost(double limit)
{
  const double power = std::pow(10.0, std::floor(std::log10(limit)));
  for (const double multiple : {5.0, 2.0})
    if (multiple * power <= limit) return multiple * power;
  return power;
}

std::string tickLabel(double value, double tickStep)
{
  // Enough decimals to tell neighbouring ticks apart, no more.
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(tickStep) + 1e-9)));
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void drawText(cv::Mat& image, const std::string& text, int u, int v, double scale,
              const cv::Scalar& colour, int thickness)
{
  cv::putText(image, text, {u, v}, kFont, scale, colour, thickness, cv::LINE_AA);
}

void drawTitle(cv::Mat& image, const std::string& title)
{
  int baseline = 0;
  const cv::Size size = cv::getTextSize(title, kFont, kTitleScale, 2, &baseline);
  drawText(image, title, (image.cols - size.width) / 2, kMarginTop / 2 + size.height / 2,
           kTitleScale, kBlack, 2);
}

void drawAxes(cv::Mat& image, const WorldToPixel& transform, const std::string& xLabel,
              const std::string& yLabel)
{
  const PixelRect& area = transform.area();
  const Bounds& visible = transform.visible();
  const int right = area.left + area.width, bottom = area.top + area.height;
  const auto xTicks = niceTicks(visible.xMin, visible.xMax, 10);
  const auto yTicks = niceTicks(visible.yMin, visible.yMax, 6);
  int baseline = 0;
  for (const double x : xTicks)
  {
    const int u = cvRound(transform.toPixel(x, 0).u);
    cv::line(image, {u, area.top}, {u, bottom}, kGridGrey, 1);
    cv::line(image, {u, bottom}, {u, bottom + 5}, kAxisGrey, 1);
    const std::string label = tickLabel(x, xTicks.size() > 1 ? xTicks[1] - xTicks[0] : 1.0);
    const cv::Size size = cv::getTextSize(label, kFont, kTickScale, 1, &baseline);
    drawText(image, label, u - size.width / 2, bottom + 8 + size.height, kTickScale, kAxisGrey);
  }
  for (const double y : yTicks)
  {
    const int v = cvRound(transform.toPixel(0, y).v);
    cv::line(image, {area.left, v}, {right, v}, kGridGrey, 1);
    cv::line(image, {area.left - 5, v}, {area.left, v}, kAxisGrey, 1);
    const std::string label = tickLabel(y, yTicks.size() > 1 ? yTicks[1] - yTicks[0] : 1.0);
    const cv::Size size = cv::getTextSize(label, kFont, kTickScale, 1, &baseline);
    drawText(image, label, area.left - 8 - size.width, v + size.height / 2, kTickScale, kAxisGrey);
  }
  cv::rectangle(image, {area.left, area.top}, {right, bottom}, kAxisGrey, 1);
  const cv::Size xSize = cv::getTextSize(xLabel, kFont, kLabelScale, 1, &baseline);
  drawText(image, xLabel, right - xSize.width, bottom + 8 + 2 * xSize.height + 8, kLabelScale,
           kBlack);
  drawText(image, yLabel, area.left, area.top - 8, kLabelScale, kBlack);
}

}  // namespace sonarslam::report::plot
