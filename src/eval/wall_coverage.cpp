#include <sonarslam/core/angle.h>
#include <sonarslam/eval/wall_coverage.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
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
/// The stretches of every face: (face index, from, to) along the face, by face then along it.
struct StretchSpan
{
  std::size_t face;
  double s0, s1;
};
std::vector<StretchSpan> drivenStretches(const std::vector<FaceFrame>& frames, const std::vector<Pose2>& path,
                                         const WallCoverageOptions& o)
{
  std::vector<StretchSpan> out;
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    if (!(frames[i].length > 0)) continue;
    for (const auto& [s0, s1] : drivenAlong(frames[i], path, o))
      if (s1 - s0 >= o.minLength) out.push_back({i, s0, s1});
  }
  return out;
}

WallStretch stretchOf(const FaceFrame& f, const StretchSpan& span)
{
  WallStretch stretch;
  stretch.face = span.face;
  stretch.from = f.at(span.s0);
  stretch.to = f.at(span.s1);
  stretch.length = span.s1 - span.s0;
  return stretch;
}

void count(WallCoverage& out, const WallStretch& stretch)
{
  out.length += stretch.length;
  if (stretch.mapped)
  {
    ++out.mapped;
    out.mappedLength += stretch.length;
  }
  out.stretches.push_back(stretch);
}
}  // namespace

WallCoverage wallCoverage(const std::vector<TrueFace>& faces, const std::vector<Pose2>& truePath,
                          const std::vector<MapLine>& mapLines, const WallCoverageOptions& options)
{
  checkOptions(options);
  WallCoverage out;
  const double angleGate = degToRad(options.angleGateDeg);
  std::vector<FaceFrame> frames;
  for (const TrueFace& face : faces) frames.emplace_back(face);
  for (const StretchSpan& span : drivenStretches(frames, truePath, options))
  {
    const FaceFrame& f = frames[span.face];
    const double faceNormalAngle = std::atan2(f.ny, f.nx);
    const double s0 = span.s0, s1 = span.s1;
    WallStretch stretch = stretchOf(f, span);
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
    count(out, stretch);
  }
  if (!out.stretches.empty()) out.mappedFraction = double(out.mapped) / double(out.stretches.size());
  return out;
}

WallCoverage wallCoverageByReadings(const std::vector<TrueFace>& faces, const std::vector<Pose2>& truePath,
                                    const std::vector<TrueFrameReading>& readings,
                                    const ReadingCoverageOptions& options)
{
  checkOptions(options.stretches);
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(options.wallLobeDeg) || options.wallLobeDeg >= 90 || !positive(options.rangeGateSigmas))
    throw std::invalid_argument(
        "wallCoverageByReadings: the wall lobe must lie in (0, 90) degrees and the range gate be "
        "positive and finite");
  std::vector<FaceFrame> frames;
  for (const TrueFace& face : faces) frames.emplace_back(face);
  const double lobe = degToRad(options.wallLobeDeg);
  // Each reading's face (the nearest echo that passes the gates) and its foot along it.
  struct Echo
  {
    int landmarkId;
    std::size_t face;
    double along;
  };
  std::vector<Echo> echoes;
  for (const TrueFrameReading& r : readings)
  {
    if (!std::isfinite(r.range) || !positive(r.sigma)) continue;
    std::optional<Echo> best;
    double bestDistance = 0;
    for (std::size_t i = 0; i < frames.size(); ++i)
    {
      const FaceFrame& f = frames[i];
      if (!(f.length > 0)) continue;
      const double d = f.normal(r.transducer.x, r.transducer.y);
      const double s = f.along(r.transducer.x, r.transducer.y);
      if (!(d > 0) || s < 0 || s > f.length) continue;
      // The beam travels against the face's normal to reach it.
      if (std::abs(angleDifference(std::atan2(-f.ny, -f.nx), r.axis)) > lobe) continue;
      if (std::abs(r.range - d) > options.rangeGateSigmas * r.sigma) continue;
      if (!best || d < bestDistance)
      {
        best = Echo{r.landmarkId, i, s};
        bestDistance = d;
      }
    }
    if (best) echoes.push_back(*best);
  }
  WallCoverage out;
  for (const StretchSpan& span : drivenStretches(frames, truePath, options.stretches))
  {
    WallStretch stretch = stretchOf(frames[span.face], span);
    // Per landmark, the feet of its echoes on this stretch: their span.
    std::map<int, std::pair<double, double>> feet;
    for (const Echo& e : echoes)
    {
      if (e.face != span.face || e.along < span.s0 || e.along > span.s1) continue;
      auto [it, added] = feet.try_emplace(e.landmarkId, e.along, e.along);
      it->second.first = std::min(it->second.first, e.along);
      it->second.second = std::max(it->second.second, e.along);
    }
    for (const auto& [id, interval] : feet)
    {
      const double fraction = (interval.second - interval.first) / stretch.length;
      if (stretch.mapLineId < 0 || fraction > stretch.overlapFraction)
      {
        stretch.mapLineId = id;
        stretch.overlapFraction = fraction;
      }
    }
    stretch.mapped =
        stretch.mapLineId >= 0 && stretch.overlapFraction >= options.stretches.minOverlapFraction;
    count(out, stretch);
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
