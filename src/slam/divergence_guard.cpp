#include "slam/divergence_guard.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace sonarslam::slam
{
namespace
{
/// Definiteness up to round-off: eigenvalues down to -kShift times the largest diagonal
/// entry pass (see HealthCheck::Full).
constexpr double kShift = 1e-9;

[[noreturn]] void diverged(std::size_t step, double time, const std::string& problem)
{
  std::ostringstream msg;
  msg.precision(15);
  msg << "EKF diverged at step " << step << " (time " << time << " s): " << problem
      << ". The run is stopped; check the odometry and the feature covariances of this step.";
  throw DivergenceError(msg.str());
}

bool definite(const Eigen::Matrix2d& block)
{
  return block(0, 0) > 0 && block.determinant() > 0;
}

/// The O(n) checks; returns the largest diagonal entry.
double quickCheck(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef P,
                  std::size_t step, double time, Eigen::Index vehicleSize)
{
  const Eigen::Index n = state.size();
  if (P.rows() != n || P.cols() != n)
    diverged(step, time, "the covariance does not match the state size");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(state[i]))
      diverged(step, time, "state entry " + std::to_string(i) + " is not finite");
  double largestDiagonal = 0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!std::isfinite(P(i, i)) || P(i, i) <= 0)
      diverged(step, time, "covariance diagonal entry " + std::to_string(i) + " is not a positive number");
    largestDiagonal = std::max(largestDiagonal, P(i, i));
  }
  const Eigen::Matrix3d robot = P.block<3, 3>(0, 0);
  Eigen::LLT<Eigen::Matrix3d> robotFactor(0.5 * (robot + robot.transpose()));
  if (robotFactor.info() != Eigen::Success)
    diverged(step, time, "the robot pose covariance is not positive definite");
  // The joint block of the vehicle and each landmark, shifted as the full check's matrix: a
  // principal block of a positive definite matrix is positive definite, so this only reports
  // what the full check would (earlier, and for the landmark concerned).
  //
  // [A B; B^T C] (A = vehicle, C = landmark, both shifted by eps I) is positive definite iff A
  // is and the Schur complement C - B^T A^-1 B is: A is factored once per step (A = L L^T) and
  // each landmark costs one triangular solve W = L^-1 B and a 2x2 test of C - W^T W, not a
  // factorisation of its own 5x5 block (which was a sixth of a filter step's time).
  // Fixed-capacity types: no allocation, and Eigen's small-matrix code paths.
  constexpr int kMaxVehicle = 8;
  if (vehicleSize > kMaxVehicle)
    diverged(step, time, "the vehicle state has more than 8 entries");
  using Vehicle = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVehicle, kMaxVehicle>;
  using Cross = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxVehicle, 2>;
  const double shift = kShift * largestDiagonal;
  Vehicle vehicle = 0.5 * (P.topLeftCorner(vehicleSize, vehicleSize) +
                           P.topLeftCorner(vehicleSize, vehicleSize).transpose());
  vehicle.diagonal().array() += shift;
  const Eigen::LLT<Vehicle> vehicleFactor(vehicle);
  if (vehicleFactor.info() != Eigen::Success)
    diverged(step, time, "the vehicle covariance is not positive definite");
  const Vehicle L = vehicleFactor.matrixL();
  Cross cross(vehicleSize, 2);
  for (Eigen::Index i = vehicleSize; i + 1 < n; i += 2)
  {
    const Eigen::Matrix2d own = P.block<2, 2>(i, i);
    if (!definite(own))
      diverged(step, time, "the covariance of landmark " + std::to_string((i - vehicleSize) / 2) +
                               " is not positive definite");
    cross = 0.5 * (P.block(0, i, vehicleSize, 2) + P.block(i, 0, 2, vehicleSize).transpose());
    if (!cross.allFinite())
      diverged(step, time, "the robot-landmark " + std::to_string((i - vehicleSize) / 2) +
                               " covariance has non-finite entries");
    // Forward substitution, W = L^-1 B.
    for (Eigen::Index r = 0; r < vehicleSize; ++r)
    {
      for (Eigen::Index k = 0; k < r; ++k) cross.row(r) -= L(r, k) * cross.row(k);
      cross.row(r) /= L(r, r);
    }
    const Eigen::Matrix2d schur = 0.5 * (own + own.transpose()) +
                                  shift * Eigen::Matrix2d::Identity() -
                                  cross.transpose() * cross;
    if (!definite(schur))
      diverged(step, time, "the joint covariance of the robot and landmark " +
                               std::to_string((i - vehicleSize) / 2) + " is not positive definite");
  }
  return largestDiagonal;
}
}  // namespace

void checkFilterHealth(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef P,
                       std::size_t step, double time, double symmetryTolerance, HealthCheck depth,
                       Eigen::Index vehicleSize)
{
  quickCheck(state, P, step, time, vehicleSize);
  if (depth == HealthCheck::Quick) return;
  CovarianceAudit audit;
  audit.start(P, step, time, symmetryTolerance);
  audit.finish();
}

// ---------------------------------------------------------------------------------------------
// CovarianceAudit

Eigen::Index CovarianceAudit::tileSize(Eigen::Index t) const
{
  return std::min(kTile, copy_.rows() - t * kTile);
}

void CovarianceAudit::fail(const std::string& problem)
{
  active_ = false;  // reported once
  stage_ = Stage::Done;
  diverged(step_, time_, problem);
}

void CovarianceAudit::start(StateCovarianceRef P, std::size_t step, double time,
                            double symmetryTolerance)
{
  step_ = step;
  time_ = time;
  active_ = false;
  stage_ = Stage::Done;
  if (P.rows() != P.cols()) diverged(step, time, "the covariance is not square");
  const Eigen::Index n = P.rows();
  // The row-major P's memory read column-major is P^T: one straight copy (0.6 ms at 500
  // landmarks; checking and symmetrising it tile by tile takes 6 times that, so it is left
  // to advance()).
  copy_.resize(n, n);
  if (P.outerStride() == n)
    std::copy(P.data(), P.data() + n * n, copy_.data());
  else  // a block of a larger matrix: row by row
    for (Eigen::Index r = 0; r < n; ++r) copy_.col(r) = P.row(r).transpose();
  largestDiagonal_ = n > 0 ? copy_.diagonal().maxCoeff() : 0.0;
  symmetryTolerance_ = symmetryTolerance;
  tiles_ = (n + kTile - 1) / kTile;
  // Work units: about the flops of each tile operation of the factorisation (b = tile size):
  // a diagonal factorisation b^3 / 3, a solve b^3, an update 2 b^3. Checking and symmetrising
  // a tile is memory-bound: measured at about what 80 b^2 flops of the factorisation take.
  const double b = double(kTile), T = double(tiles_);
  totalWork_ = kSymmetriseWork * T * (T + 1) / 2 + T * b * b * b / 3 +
               b * b * b * T * (T - 1) / 2 + 2 * b * b * b * (T - 1) * T * (T + 1) / 6;
  stage_ = Stage::Symmetrise;
  i_ = j_ = k_ = 0;
  active_ = tiles_ > 0;
  if (!active_) stage_ = Stage::Done;
}

bool CovarianceAudit::advance(double work)
{
  double done = 0;
  while (active_ && done < work)
    if (!nextOperation(done)) active_ = false;
  return active_;
}

bool CovarianceAudit::nextOperation(double& work)
{
  const double b = double(kTile);
  switch (stage_)
  {
    case Stage::Symmetrise:
    {
      // Lower tile (i_, j_) and its mirror: finite, equal within the tolerance; the lower tile
      // becomes their mean (plus the shift on the diagonal).
      const Eigen::Index r = tileStart(i_), c = tileStart(j_), nr = tileSize(i_), nc = tileSize(j_);
      auto lower = copy_.block(r, c, nr, nc);
      const auto upper = copy_.block(c, r, nc, nr);
      if (!lower.allFinite() || !upper.allFinite()) fail("the covariance has non-finite entries");
      const double asymmetry = (lower - upper.transpose()).cwiseAbs().maxCoeff();
      if (asymmetry > symmetryTolerance_ * largestDiagonal_)
      {
        std::ostringstream msg;
        msg << "the covariance is not symmetric (|P - P^T| = " << asymmetry << " at rows " << r
            << "-" << r + nr - 1 << ", columns " << c << "-" << c + nc - 1 << ")";
        fail(msg.str());
      }
      if (i_ != j_)
        lower = 0.5 * (lower + upper.transpose());
      else
      {
        Eigen::MatrixXd mean = 0.5 * (lower + upper.transpose());
        mean.diagonal().array() += kShift * largestDiagonal_;
        lower = mean;
      }
      work += kSymmetriseWork;
      if (j_ < i_)
        ++j_;
      else if (++i_, j_ = 0; i_ == tiles_)
      {
        stage_ = Stage::Factor;
        k_ = 0;
      }
      return true;
    }
    case Stage::Factor:
    {
      const Eigen::Index s = tileStart(k_), m = tileSize(k_);
      Eigen::LLT<Eigen::MatrixXd> factor(copy_.block(s, s, m, m));
      // LLT reports a pivot that is not positive; the entries are finite (checked above).
      if (factor.info() != Eigen::Success)
        fail("the covariance is not positive definite (an eigenvalue below -" +
             std::to_string(kShift) + " times the largest variance)");
      copy_.block(s, s, m, m) = factor.matrixL();
      work += b * b * b / 3;
      if (k_ + 1 == tiles_)
        stage_ = Stage::Done;
      else
      {
        stage_ = Stage::Solve;
        i_ = k_ + 1;
      }
      return true;
    }
    case Stage::Solve:
    {
      // L_ik = A_ik L_kk^-T.
      const Eigen::Index s = tileStart(k_), m = tileSize(k_);
      auto tile = copy_.block(tileStart(i_), s, tileSize(i_), m);
      copy_.block(s, s, m, m).triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(tile);
      work += b * b * b;
      if (++i_ == tiles_)
      {
        stage_ = Stage::Update;
        i_ = j_ = k_ + 1;
      }
      return true;
    }
    case Stage::Update:
    {
      // A_ij -= L_ik L_jk^T for the trailing lower tiles.
      const Eigen::Index s = tileStart(k_), m = tileSize(k_);
      const Eigen::Index r = tileStart(i_), c = tileStart(j_);
      copy_.block(r, c, tileSize(i_), tileSize(j_)).noalias() -=
          copy_.block(r, s, tileSize(i_), m) * copy_.block(c, s, tileSize(j_), m).transpose();
      work += 2 * b * b * b;
      if (j_ < i_)
        ++j_;
      else if (++i_; i_ < tiles_)
        j_ = k_ + 1;
      else
      {
        stage_ = Stage::Factor;
        ++k_;
      }
      return true;
    }
    case Stage::Done:
      return false;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// DivergenceGuard

void DivergenceGuard::quick(const Eigen::Ref<const Eigen::VectorXd>& state,
                            StateCovarianceRef covariance, std::size_t step, double time) const
{
  quickCheck(state, covariance, step, time, vehicleSize_);
}

void DivergenceGuard::afterStep(const Eigen::Ref<const Eigen::VectorXd>& state,
                                StateCovarianceRef covariance, std::size_t step, double time,
                                std::size_t stepsDone)
{
  quickCheck(state, covariance, step, time, vehicleSize_);
  if (stepsDone % std::size_t(fullCheckEverySteps_) == 0)
  {
    // The previous audit was given all its work by now; finish it for certain (a no-op
    // unless the work estimate fell short) before taking the new copy. Taking the copy is
    // this step's share; the checks of the copy are spread over the steps until the next.
    audit_.finish();
    audit_.start(covariance, step, time, symmetryTolerance_);
    if (fullCheckEverySteps_ == 1) audit_.finish();
    workPerStep_ = audit_.totalWork() / double(std::max(1, fullCheckEverySteps_ - 1));
  }
  else if (audit_.active())
    audit_.advance(workPerStep_);
}

void DivergenceGuard::fullNow(const Eigen::Ref<const Eigen::VectorXd>& state,
                              StateCovarianceRef covariance, std::size_t step, double time)
{
  audit_.finish();
  checkFilterHealth(state, covariance, step, time, symmetryTolerance_, HealthCheck::Full,
                    vehicleSize_);
}

}  // namespace sonarslam::slam
