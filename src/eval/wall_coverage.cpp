#include <sonarslam/core/angle.h>
#include <sonarslam/eval/wall_coverage.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace sonarslam::eval
{
namespace
{
void checkOptions(const WallCoverageOptions& o)
{
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.minLength) || !positive(o.maxDistance) || !positive(o.maxHeadingDeg) ||
      !positive(o.angleGateDeg) || !positive(o.offsetGate) || !positive(o.minOverlapFraction) ||
      o.minOverlapFraction > 1 || o.maxHeadingDeg >= 90 || o.angleGateDeg >= 90)
    throw std::invalid_argument(
        "wallCoverage: lengths, distances and gates must be positive and finite, angles below 90 "
        "degrees, the overlap fraction in (0, 1]");
}

/// A face's frame: origin at `from`, u along the face, n the reflecting side's normal.
struct FaceFrame
{
  double ox, oy, ux, uy, nx, ny, length;

  explicit FaceFrame(const TrueFace& f)
      : ox(f.from.x), oy(f.from.y), length(std::hypot(f.to.x - f.from.x, f.to.y - f.from.y))
  {
    ux = (f.to.x - f.from.x) / length;
    uy = (f.to.y - f.from.y) / length;
    nx = -uy;  // left of from -> to
    ny = ux;
  }
  double along(double x, double y) const { return (x - ox) * ux + (y - oy) * uy; }
  double normal(double x, double y) const { return (x - ox) * nx + (y - oy) * ny; }
  Point2 at(double s) const { return {ox + s * ux, oy + s * uy}; }
};

/// +1 / -1 when the pose qualifies for the face driving along / against from -> to, 0 otherwise.
int qualifies(const FaceFrame& f, const Pose2& p, const WallCoverageOptions& o)
{
  const double d = f.normal(p.x, p.y);
  if (!(d > 0) || d > o.maxDistance) return 0;
  const double heading = angleDifference(p.phi, std::atan2(f.uy, f.ux));
  const double gate = degToRad(o.maxHeadingDeg);
  if (std::abs(heading) <= gate) return 1;
  if (std::abs(heading) >= kPi - gate) return -1;
  return 0;
}

/// The driven-along intervals of one face, merged, in increasing order.
std::vector<std::pair<double, double>> drivenAlong(const FaceFrame& f, const std::vector<Pose2>& path,
                                                   const WallCoverageOptions& o)
{
  std::vector<std::pair<double, double>> pieces;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
  {
    const int a = qualifies(f, path[k], o);
    if (a == 0 || a != qualifies(f, path[k + 1], o)) continue;
    double s0 = f.along(path[k].x, path[k].y), s1 = f.along(path[k + 1].x, path[k + 1].y);
    if (s0 > s1) std::swap(s0, s1);
    s0 = std::max(s0, 0.0);
    s1 = std::min(s1, f.length);
    if (s1 >= s0) pieces.emplace_back(s0, s1);
  }
  std::sort(pieces.begin(), pieces.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& p : pieces)
    if (!merged.empty() && p.first <= merged.back().second)
      merged.back().second = std::max(merged.back().second, p.second);
    else
      merged.push_back(p);
  return merged;
}
}  // namespace

WallCoverage wallCoverage(const std::vector<TrueFace>& faces, const std::vector<Pose2>& truePath,
                          const std::vector<MapLine>& mapLines, const WallCoverageOptions& options)
{
  checkOptions(options);
  WallCoverage out;
  const double angleGate = degToRad(options.angleGateDeg);
  for (std::size_t i = 0; i < faces.size(); ++i)
  {
    const FaceFrame f(faces[i]);
    if (!(f.length > 0)) continue;
    const double faceNormalAngle = std::atan2(f.ny, f.nx);
    for (const auto& [s0, s1] : drivenAlong(f, truePath, options))
    {
      if (s1 - s0 < options.minLength) continue;
      WallStretch stretch;
      stretch.face = i;
      stretch.from = f.at(s0);
      stretch.to = f.at(s1);
      stretch.length = s1 - s0;
      const Point2 mid = f.at(0.5 * (s0 + s1));
      for (std::size_t j = 0; j < mapLines.size(); ++j)
      {
        const MapLine& line = mapLines[j];
        // Modulo the normal's sign: compare the line directions over pi.
        const double dAngle = std::abs(angleDifference(line.alpha, faceNormalAngle));
        if (std::min(dAngle, kPi - dAngle) > angleGate) continue;
        const double offset = mid.x * std::cos(line.alpha) + mid.y * std::sin(line.alpha) - line.rho;
        if (std::abs(offset) > options.offsetGate) continue;
        double e0 = f.along(line.extentFrom.x, line.extentFrom.y);
        double e1 = f.along(line.extentTo.x, line.extentTo.y);
        if (e0 > e1) std::swap(e0, e1);
        const double overlap = std::max(0.0, std::min(e1, s1) - std::max(e0, s0)) / stretch.length;
        if (stretch.mapLine < 0 || overlap > stretch.overlapFraction)
        {
          stretch.mapLine = int(j);
          stretch.mapLineId = line.id;
          stretch.overlapFraction = overlap;
        }
      }
      stretch.mapped = stretch.mapLine >= 0 && stretch.overlapFraction >= options.minOverlapFraction;
      out.length += stretch.length;
      if (stretch.mapped)
      {
        ++out.mapped;
        out.mappedLength += stretch.length;
      }
      out.stretches.push_back(stretch);
    }
  }
  if (!out.stretches.empty()) out.mappedFraction = double(out.mapped) / double(out.stretches.size());
  return out;
}

LineExtentAgreement lineExtentAgreement(const std::vector<TrueFace>& faces,
                                        const std::vector<MapLine>& mapLines,
                                        const LineExtentOptions& options)
{
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(options.angleGateDeg) || options.angleGateDeg >= 90 ||
      !positive(options.offsetGate) || !positive(options.minFaceOverlap) ||
      !positive(options.sampleStep))
    throw std::invalid_argument(
        "lineExtentAgreement: gates and steps must be positive and finite, the angle below 90 "
        "degrees");
  const double angleGate = degToRad(options.angleGateDeg);
  std::vector<FaceFrame> frames;
  for (const TrueFace& f : faces) frames.emplace_back(f);
  // Per face, how many map lines overlap it by at least minFaceOverlap.
  std::vector<std::size_t> linesOnFace(faces.size(), 0);
  LineExtentAgreement out;
  for (const MapLine& line : mapLines)
  {
    ++out.lines;
    const double dx = line.extentTo.x - line.extentFrom.x, dy = line.extentTo.y - line.extentFrom.y;
    const double length = std::hypot(dx, dy);
    out.extentLength += length;
    const auto samples = std::size_t(std::ceil(length / options.sampleStep));
    std::vector<bool> gated(faces.size(), false);
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
      if (!(frames[i].length > 0)) continue;
      const double dAngle =
          std::abs(angleDifference(line.alpha, std::atan2(frames[i].ny, frames[i].nx)));
      gated[i] = std::min(dAngle, kPi - dAngle) <= angleGate;
    }
    // Per face, the interval along it that this line's on-face samples cover.
    std::vector<double> low(faces.size(), 1e300), high(faces.size(), -1e300);
    std::size_t off = 0;
    for (std::size_t k = 0; k < samples; ++k)
    {
      const double t = (double(k) + 0.5) / double(samples);
      const double x = line.extentFrom.x + t * dx, y = line.extentFrom.y + t * dy;
      bool on = false;
      for (std::size_t i = 0; i < faces.size(); ++i)
      {
        if (!gated[i]) continue;
        const double s = frames[i].along(x, y);
        if (s < 0 || s > frames[i].length || std::abs(frames[i].normal(x, y)) > options.offsetGate)
          continue;
        on = true;
        low[i] = std::min(low[i], s);
        high[i] = std::max(high[i], s);
      }
      if (!on) ++off;
    }
    if (samples > 0) out.offFaces += length * double(off) / double(samples);
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (high[i] - low[i] >= options.minFaceOverlap) ++linesOnFace[i];
  }
  for (const std::size_t n : linesOnFace)
  {
    if (n >= 1) ++out.facesMapped;
    if (n >= 2) ++out.facesMappedSeveralTimes;
  }
  return out;
}

}  // namespace sonarslam::eval
