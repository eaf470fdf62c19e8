#include <sonarslam/core/angle.h>
#include <sonarslam/eval/trajectory_metrics.h>

#include <cmath>
#include <stdexcept>

namespace sonarslam::eval
{
namespace
{
void requireAssociated(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  if (estimate.empty() || truth.empty())
    throw std::invalid_argument("trajectory metrics: empty trajectory");
  if (estimate.size() != truth.size())
    throw std::invalid_argument("trajectory metrics: the estimate has " + std::to_string(estimate.size()) +
                                " poses but the truth " + std::to_string(truth.size()));
}
}  // namespace

FinalPoseError finalPoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  requireAssociated(estimate, truth);
  // The estimate's final pose relative to its start, replayed from the truth's start.
  const Pose2 anchored = compose(truth.front(), between(estimate.front(), estimate.back()));
  const Pose2& t = truth.back();
  return {1000.0 * std::abs(anchored.x - t.x), 1000.0 * std::abs(anchored.y - t.y),
          radToDeg(std::abs(angleDifference(anchored.phi, t.phi)))};
}

Pose2 alignPositions(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  requireAssociated(estimate, truth);
  const double n = double(estimate.size());
  double ex = 0, ey = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i)
  {
    ex += estimate[i].x / n;
    ey += estimate[i].y / n;
    tx += truth[i].x / n;
    ty += truth[i].y / n;
  }
  // The rotation maximising sum t_i . R e_i (centred): angle = atan2(sum e x t, sum e . t).
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i)
  {
    const double ax = estimate[i].x - ex, ay = estimate[i].y - ey;
    const double bx = truth[i].x - tx, by = truth[i].y - ty;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  const double angle = std::atan2(cross, dot);
  const double c = std::cos(angle), s = std::sin(angle);
  return Pose2(tx - (c * ex - s * ey), ty - (s * ex + c * ey), angle);
}

double absoluteTrajectoryRmse(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  const Pose2 align = alignPositions(estimate, truth);
  const double c = std::cos(align.phi), s = std::sin(align.phi);
  double sum = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i)
  {
    const double x = align.x + c * estimate[i].x - s * estimate[i].y;
    const double y = align.y + s * estimate[i].x + c * estimate[i].y;
    sum += std::pow(x - truth[i].x, 2) + std::pow(y - truth[i].y, 2);
  }
  return std::sqrt(sum / double(estimate.size()));
}

RelativePoseError relativePoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth,
                                    double segmentLength)
{
  requireAssociated(estimate, truth);
  if (!(segmentLength > 0)) throw std::invalid_argument("relative pose error: segment length must be positive");
  std::vector<double> travelled(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i)
    travelled[i] = travelled[i - 1] + planarDistance(truth[i - 1], truth[i]);
  RelativePoseError out;
  double sumT = 0, sumR = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    if (j < i) j = i;
    // A nanometre of slack so that a path sampled exactly at the segment length is not
    // pushed one pose further by rounding in the running sum.
    while (j < truth.size() && travelled[j] - travelled[i] < segmentLength - 1e-9) ++j;
    if (j == truth.size()) break;
    const Pose2 error = between(between(truth[i], truth[j]), between(estimate[i], estimate[j]));
    sumT += error.x * error.x + error.y * error.y;
    sumR += std::pow(radToDeg(wrapToPi(error.phi)), 2);
    ++out.pairs;
  }
  if (out.pairs > 0)
  {
    out.translationRmse = std::sqrt(sumT / double(out.pairs));
    out.rotationRmseDeg = std::sqrt(sumR / double(out.pairs));
  }
  return out;
}

TrajectoryFigures trajectoryFigures(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  return {finalPoseError(estimate, truth), absoluteTrajectoryRmse(estimate, truth),
          relativePoseError(estimate, truth, 1.0)};
}

}  // namespace sonarslam::eval
