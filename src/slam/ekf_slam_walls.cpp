// EkfSlamFilter: the walls' geometry priors: walls turned about themselves, right angles
// squared, the two faces of a slab held a thickness apart.

#include <sonarslam/core/angle.h>
#include "slam/chi_square.h"
#include "slam/ekf_slam_filter.h"
#include "slam/wall_anchor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sonarslam::slam
{
std::vector<double> EkfSlamFilter::lineDirections() const
{
  // Only the turn about the walls' middles needs them (jacobians = current).
  if (options_.jacobians != JacobianPoint::Current) return {};
  std::vector<double> alpha(landmarks_.size(), 0.0);
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line) alpha[j] = m_xkk[landmarkOffset(j) + 1];
  return alpha;
}

// A wall's error is a turn about a point of the wall (its seen extent's middle A), not
// about the world origin. In (rho, alpha) the lines through A lie on the curve
// rho = A . n(alpha), so a Gaussian in (rho, alpha) knows the wall well near A only for the
// alpha it was computed at: when an update turns the estimate by d alpha, the point that
// (rho, alpha)'s covariance pins moves along the wall by about rho d alpha (1 degree of a
// wall 10 m from the origin: 17 cm), and readings taken at A then look like readings from
// that far away, a lever that tells alpha. From a turn in place the readings' only true
// lever is the ring's radius, so the walls became sure of a wrong direction and the robot
// heading followed (office seed 1: alpha 2.0 +- 0.48 degrees off where a least-squares fit
// of the same readings gives 0.8 +- 0.54). Kept in the chart (d, alpha) with
// rho = A . n(alpha) + d, an update is a turn about A: rho follows it exactly and the
// covariance is carried by the change of chart, a shear that adds A . (t(alpha1) -
// t(alpha0)) times alpha's row and column to rho's (t = dn / dalpha). The estimate and
// covariance then do not depend on where the world's origin is. Only with the current
// estimate's Jacobians: first estimates keep every wall's Jacobian at one alpha, so its
// readings' levers stay those of that linearisation and gain no such information (office
// seeds 1-10 with the transport under first estimates: NEES median 8.8 -> 39). Features
// (line_updates = features) keep the plain update. Nor with observability-constrained
// Jacobians, whose walls are tied to their first estimates in N: with the transport,
// pioneer_office seeds 1-20 (max_pairing_sigma_m = 0.2) went 0.132 -> 0.289 m, NEES median
// 3.3 -> 9.6.
void EkfSlamFilter::turnWallsAboutThemselves(const std::vector<double>& alphaBefore)
{
  if (options_.jacobians != JacobianPoint::Current) return;
  auto P = m_pkk.asEigen();
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    if (landmarks_[j].type != results::LandmarkType::Line) continue;
    const auto o = Eigen::Index(landmarkOffset(j));
    const double a0 = alphaBefore[j], a1 = m_xkk[std::size_t(o + 1)];
    if (a1 == a0) continue;
    // The middle, from the anchor the state writes the wall about.
    const Vector2 A = 0.5 * (landmarks_[j].extent.a + landmarks_[j].extent.b) - landmarks_[j].anchor;
    const Vector2 n0(std::cos(a0), std::sin(a0)), n1(std::cos(a1), std::sin(a1));
    const Vector2 t0(-n0.y(), n0.x()), t1(-n1.y(), n1.x());
    // The linear update moved rho by dd + (A . t0) d alpha; the turn about A moves it by
    // dd + A . (n1 - n0).
    m_xkk[std::size_t(o)] += A.dot(n1 - n0) - A.dot(t0) * (a1 - a0);
    const double shear = A.dot(t1 - t0);
    P.row(o) += shear * P.row(o + 1);
    P.col(o) += shear * P.col(o + 1);
  }
}

void EkfSlamFilter::squareWalls(StepReport& report)
{
  // Walls meeting at right angles (SlamOptions::rightAngleSigmaDeg): the constraint
  // wrap(alpha_j - alpha_ref) to the nearest multiple of 90 degrees = 0, a scalar measurement
  // of the two walls' directions only (H = +1 at alpha_j, -1 at alpha_ref), applied once per
  // wall. It involves no robot state, so it says nothing about the unobservable global
  // rotation and keeps any Jacobian scheme's consistency.
  if (!(options_.rightAngleSigmaDeg > 0)) return;
  const double minLength = options_.rightAngleMinLengthM;
  const auto length = [&](std::size_t j) { return (landmarks_[j].extent.b - landmarks_[j].extent.a).norm(); };
  std::optional<std::size_t> reference;
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line && (landmarks_[j].squared || length(j) >= minLength))
    {
      reference = j;
      break;
    }
  if (!reference) return;
  landmarks_[*reference].squared = true;
  const double quarter = 0.5 * kPi, sigma = degToRad(options_.rightAngleSigmaDeg),
               tolerance = degToRad(options_.rightAngleToleranceDeg);
  auto P = m_pkk.asEigen();
  const auto r = Eigen::Index(landmarkOffset(*reference) + 1);
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    if (landmarks_[j].type != results::LandmarkType::Line || landmarks_[j].squared || length(j) < minLength) continue;
    const auto i = Eigen::Index(landmarkOffset(j) + 1);
    const double d = m_xkk[std::size_t(i)] - m_xkk[std::size_t(r)];
    const double off = d - quarter * std::round(d / quarter);  // h: how far from square
    if (std::abs(off) > tolerance) continue;
    const Eigen::VectorXd a = P.col(i) - P.col(r);
    if (!wallPriorUpdate(a, a[i] - a[r] + sigma * sigma, -off, options_.rightAngleChi2Probability)) continue;
    landmarks_[j].squared = true;
    ++report.rightAngles;
  }
}

bool EkfSlamFilter::wallPriorUpdate(const Eigen::VectorXd& a, double S, double nu, double gateProbability)
{
  if (!(S > 0) || (gateProbability < 1 && nu * nu / S > chiSquareQuantile(gateProbability, 1))) return false;
  auto P = m_pkk.asEigen();
  const std::vector<double> alphaBefore = lineDirections();
  for (Eigen::Index i = 0; i < a.size(); ++i) m_xkk[std::size_t(i)] += a[i] * (nu / S);
  const Eigen::VectorXd c = a / std::sqrt(S);
  P.noalias() -= c * c.transpose();
  turnWallsAboutThemselves(alphaBefore);
  OnNormalizeStateVector();
  P.triangularView<Eigen::StrictlyLower>() = P.transpose();
  return true;
}

double EkfSlamFilter::slabThickness(const Vector2& lineJ, const Vector2& middleJ, const Vector2& lineK,
                                    const Vector2& facingK) const
{
  const Vector2 nJ(std::cos(lineJ.y()), std::sin(lineJ.y())), nK(std::cos(lineK.y()), std::sin(lineK.y()));
  const Vector2 p = middleJ - (middleJ.dot(nJ) - lineJ.x()) * nJ;  // on wall j
  return -(p.dot(nK) - lineK.x()) * (nK.dot(facingK) >= 0 ? 1.0 : -1.0);
}

void EkfSlamFilter::slabWalls(StepReport& report)
{
  // A slab's two faces (SlamOptions::slabMaxThicknessM), two scalar measurements of the two
  // walls' parameters only, applied once per pair of faces: the faces are parallel,
  // wrap(alpha_j - alpha_k) to the nearest multiple of 180 degrees = 0 (sigma
  // right_angle_sigma_deg, unless the right-angle prior already tied both), and wall j lies
  // slab_thickness_m behind wall k, its thickness t(rho_j, alpha_j, rho_k, alpha_k) measured at
  // the middle of j's seen extent (the Jacobian by central differences).
  if (!(options_.slabMaxThicknessM > 0)) return;
  const double minLength = options_.rightAngleMinLengthM;
  const double tolerance = degToRad(options_.rightAngleToleranceDeg);
  const auto length = [&](std::size_t j) { return (landmarks_[j].extent.b - landmarks_[j].extent.a).norm(); };
  auto P = m_pkk.asEigen();
  const auto alphaIndex = [](std::size_t j) { return Eigen::Index(landmarkOffset(j) + 1); };
  // The lines' angle apart from parallel, and its variance.
  const auto parallelOff = [&](std::size_t j, std::size_t k) {
    const double d = angleDifference(m_xkk[std::size_t(alphaIndex(j))], m_xkk[std::size_t(alphaIndex(k))]);
    return d - kPi * std::round(d / kPi);
  };
  const auto parallelVariance = [&](std::size_t j, std::size_t k) {
    const Eigen::Index aj = alphaIndex(j), ak = alphaIndex(k);
    return P(aj, aj) + P(ak, ak) - 2 * P(aj, ak);
  };
  // The thickness of j behind k, its Jacobian's product a = P H^T and H P H^T.
  struct Thickness
  {
    double value = 0, S = 0;
    Eigen::VectorXd a;
  };
  const auto thicknessOf = [&](std::size_t j, std::size_t k) {
    const Vector2 middle = 0.5 * (landmarks_[j].extent.a + landmarks_[j].extent.b);
    const Vector2 facingK = landmarks_[k].facing;
    const auto oj = Eigen::Index(landmarkOffset(j)), ok = Eigen::Index(landmarkOffset(k));
    const Eigen::Index index[4] = {oj, oj + 1, ok, ok + 1};
    const Vector2 &anchorJ = landmarks_[j].anchor, &anchorK = landmarks_[k].anchor;
    const auto t = [&](const Eigen::Vector4d& x) {
      return slabThickness(unanchored(x.head<2>(), anchorJ), middle, unanchored(x.tail<2>(), anchorK), facingK);
    };
    Eigen::Vector4d x;
    for (int i = 0; i < 4; ++i) x[i] = m_xkk[std::size_t(index[i])];
    Thickness result;
    result.value = t(x);
    result.a = Eigen::VectorXd::Zero(P.rows());
    Eigen::Vector4d H;
    for (int i = 0; i < 4; ++i)
    {
      const double step = 1e-6;
      Eigen::Vector4d up = x, down = x;
      up[i] += step;
      down[i] -= step;
      H[i] = (t(up) - t(down)) / (2 * step);
      result.a += P.col(index[i]) * H[i];
    }
    for (int i = 0; i < 4; ++i) result.S += H[i] * result.a[index[i]];
    return result;
  };
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    const LandmarkInfo& wj = landmarks_[j];
    if (wj.type != results::LandmarkType::Line || wj.slabbed || wj.facing.isZero() || length(j) < minLength)
      continue;
    // The nearest face behind j: facing the other way, overlapping it along the line, within
    // the tolerance of parallel, j behind it by at most slab_max_thickness_m, each give or
    // take 3 sigma of the walls' estimates.
    std::optional<std::size_t> partner;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < landmarks_.size(); ++k)
    {
      const LandmarkInfo& wk = landmarks_[k];
      if (k == j || wk.type != results::LandmarkType::Line || wk.slabbed || wk.facing.isZero() ||
          !(wj.facing.dot(wk.facing) < 0) || gapAlongLine(wk.extent, wj.extent, landmarkState(k)) > 0 ||
          std::abs(parallelOff(j, k)) > tolerance + 3.0 * std::sqrt(std::max(parallelVariance(j, k), 0.0)))
        continue;
      const Thickness t = thicknessOf(j, k);
      const double spread = 3.0 * std::sqrt(std::max(t.S, 0.0));
      if (t.value > -spread && t.value <= options_.slabMaxThicknessM + spread && t.value < nearest)
      {
        nearest = t.value;
        partner = k;
      }
    }
    if (!partner) continue;
    const std::size_t k = *partner;
    if (options_.rightAngleSigmaDeg > 0 && !(landmarks_[j].squared && landmarks_[k].squared))
    {
      Eigen::VectorXd a = P.col(alphaIndex(j)) - P.col(alphaIndex(k));
      const double sigma = degToRad(options_.rightAngleSigmaDeg);
      wallPriorUpdate(a, parallelVariance(j, k) + sigma * sigma, -parallelOff(j, k), options_.rightAngleChi2Probability);
    }
    const Thickness t = thicknessOf(j, k);
    const double sigma = options_.slabThicknessStdM;
    if (!wallPriorUpdate(t.a, t.S + sigma * sigma, options_.slabThicknessM - t.value, 0.99)) continue;
    landmarks_[j].slabbed = landmarks_[k].slabbed = true;
    ++report.slabs;
  }
}

}  // namespace sonarslam::slam
