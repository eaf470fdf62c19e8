#include "report/world_to_pixel.h"

#include <algorithm>
#include <cmath>

namespace sonarslam::report
{
void Bounds::include(double x, double y)
{
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  if (!valid)
  {
    xMin = xMax = x;
    yMin = yMax = y;
    valid = true;
    return;
  }
  xMin = std::min(xMin, x);
  xMax = std::max(xMax, x);
  yMin = std::min(yMin, y);
  yMax = std::max(yMax, y);
}

Bounds Bounds::padded(double fraction, double minimumSpanX, double minimumSpanY) const
{
  Bounds out = *this;
  if (!valid) out = Bounds{0, 0, 0, 0, true};
  auto widen = [&](double& low, double& high, double minimumSpan) {
    if (high - low < minimumSpan)
    {
      const double centre = 0.5 * (low + high);
      low = centre - 0.5 * minimumSpan;
      high = centre + 0.5 * minimumSpan;
    }
    const double margin = fraction * (high - low);
    low -= margin;
    high += margin;
  };
  widen(out.xMin, out.xMax, minimumSpanX);
  widen(out.yMin, out.yMax, minimumSpanY);
  return out;
}

WorldToPixel::WorldToPixel(double sx, double sy, double u0, double v0, const PixelRect& area)
    : sx_(sx), sy_(sy), u0_(u0), v0_(v0), area_(area)
{
  double x, y;
  toWorld({double(area.left), double(area.top + area.height)}, x, y);
  visible_.include(x, y);
  toWorld({double(area.left + area.width), double(area.top)}, x, y);
  visible_.include(x, y);
}

WorldToPixel WorldToPixel::equalAspect(const Bounds& bounds, const PixelRect& area)
{
  const double spanX = bounds.xMax - bounds.xMin, spanY = bounds.yMax - bounds.yMin;
  const double scale = std::min(area.width / spanX, area.height / spanY);
  // Centre the bounds in the direction with room to spare.
  const double spareU = area.width - scale * spanX, spareV = area.height - scale * spanY;
  const double u0 = area.left + 0.5 * spareU - scale * bounds.xMin;
  const double v0 = area.top + area.height - 0.5 * spareV + scale * bounds.yMin;
  return WorldToPixel(scale, scale, u0, v0, area);
}

WorldToPixel WorldToPixel::stretched(const Bounds& bounds, const PixelRect& area)
{
  const double sx = area.width / (bounds.xMax - bounds.xMin);
  const double sy = area.height / (bounds.yMax - bounds.yMin);
  return WorldToPixel(sx, sy, area.left - sx * bounds.xMin,
                      area.top + area.height + sy * bounds.yMin, area);
}

void WorldToPixel::toWorld(const Pixel& pixel, double& x, double& y) const
{
  x = (pixel.u - u0_) / sx_;
  y = (v0_ - pixel.v) / sy_;
}

}  // namespace sonarslam::report
