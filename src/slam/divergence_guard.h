#pragma once
/// The check that stops a run when the filter's Gaussian stops being one.
///
/// Two depths. The quick check is O(n) and runs every step: a finite mean, a finite positive
/// diagonal, and definite robot and robot-landmark blocks. The full check adds what only the
/// whole covariance shows: every entry finite, symmetric within a tolerance, and the whole
/// matrix positive definite; it is O(n^3) (a Cholesky factorisation: 30-50 ms at 500
/// landmarks), so a run does not do it in one step: CovarianceAudit takes a copy of the
/// covariance and factorises it tile by tile, a share of the work per step (DivergenceGuard).

#include "slam/jcbb.h"
#include <sonarslam/slam/slam_records.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace sonarslam::slam
{
/// How thoroughly checkFilterHealth checks.
enum class HealthCheck
{
  /// O(n): finite mean, finite positive diagonal, a positive definite robot block, and for
  /// every landmark a positive definite joint block of the vehicle entries and the landmark's
  /// two (which catches a robot-landmark correlation beyond 1, the usual first sign).
  Quick,
  /// O(n^3) in addition: every entry finite, symmetric within the tolerance, and the whole
  /// matrix positive definite up to round-off: no eigenvalue of (P + P^T) / 2 below -1e-9 of
  /// the largest diagonal entry (a Cholesky factorisation of it plus that shift on the
  /// diagonal succeeds: a long SLAM run's covariance is nearly singular, landmarks seen from
  /// one pose being almost fully correlated, so exact definiteness is not the test).
  Full
};

/// Throws DivergenceError naming `step` and `time` and what is wrong when the state is not
/// finite or the covariance is not symmetric positive definite. `symmetryTolerance` is
/// relative to the largest diagonal entry. The state is `vehicleSize` vehicle entries (the
/// pose first) followed by two per landmark.
void checkFilterHealth(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef covariance,
                       std::size_t step, double time, double symmetryTolerance, HealthCheck depth,
                       Eigen::Index vehicleSize = 3);

/// The full check (HealthCheck::Full's part beyond Quick) of one covariance, done in pieces:
/// start() copies the matrix (O(n^2), a memory copy), advance() does the next share of the
/// work on the copy (symmetry and finiteness of each 64x64 tile, then a right-looking tile
/// Cholesky factorisation), so that the O(n^3) cost can be spread over many filter steps. A
/// failure is a DivergenceError naming the step and time the copy was taken at.
class CovarianceAudit
{
 public:
  /// Starts auditing a copy of `covariance`, the state's at `step` / `time`; drops an audit
  /// that was not finished. Throws DivergenceError for a matrix that is not square.
  /// `symmetryTolerance` is relative to the largest diagonal entry.
  void start(StateCovarianceRef covariance, std::size_t step, double time, double symmetryTolerance);
  /// Does at least `work` more units of the audit (see totalWork()), fewer when it finishes;
  /// throws DivergenceError on what it finds. Returns true while work is left.
  bool advance(double work);
  /// Does all that is left.
  void finish() { advance(totalWork_); }
  bool active() const { return active_; }
  /// The work of a whole audit of the current copy (about the factorisation's flops).
  double totalWork() const { return totalWork_; }
  /// The step whose covariance is being audited.
  std::size_t step() const { return step_; }

 private:
  /// One tile operation; false when there is none left.
  bool nextOperation(double& work);
  [[noreturn]] void fail(const std::string& problem);
  Eigen::Index tileStart(Eigen::Index t) const { return t * kTile; }
  Eigen::Index tileSize(Eigen::Index t) const;

  static constexpr Eigen::Index kTile = 64;
  /// The work units of checking and symmetrising one tile (see start()).
  static constexpr double kSymmetriseWork = 80.0 * kTile * kTile;
  /// The copy: column-major, holding P^T (P is row-major); its lower triangle becomes
  /// (P + P^T) / 2 + shift I, then the Cholesky factor.
  Eigen::MatrixXd copy_;
  Eigen::Index tiles_ = 0;
  double largestDiagonal_ = 0, symmetryTolerance_ = 0;
  std::size_t step_ = 0;
  double time_ = 0;
  bool active_ = false;
  double totalWork_ = 0;
  // Where the audit is: first every lower tile (i, j) is checked and symmetrised; then, per
  // tile column k, the diagonal tile is factorised, the tiles below solved, the trailing
  // tiles updated.
  enum class Stage
  {
    Symmetrise,
    Factor,
    Solve,
    Update,
    Done
  };
  Stage stage_ = Stage::Done;
  Eigen::Index k_ = 0, i_ = 0, j_ = 0;
};

/// The divergence guard of a filter run: the quick check at every call, and the full check of
/// the covariance every `fullCheckEverySteps` steps, spread evenly over the steps until the
/// next one (the covariance of step s is copied at s, its checks done in equal shares at
/// steps s + 1 to s + fullCheckEverySteps - 1). A problem only the full check sees is
/// therefore reported up to that many steps late,
/// naming the step whose covariance showed it. The covariances checked are those the full
/// check in one step saw (every fullCheckEverySteps-th step's), with the same verdicts.
class DivergenceGuard
{
 public:
  DivergenceGuard(double symmetryTolerance, int fullCheckEverySteps, Eigen::Index vehicleSize)
      : symmetryTolerance_(symmetryTolerance),
        fullCheckEverySteps_(fullCheckEverySteps < 1 ? 1 : fullCheckEverySteps),
        vehicleSize_(vehicleSize)
  {
  }

  /// The quick check only (e.g. after the prediction).
  void quick(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef covariance,
             std::size_t step, double time) const;
  /// After the `stepsDone`-th step: the quick check, then this step's share of the full check
  /// (a new copy when `stepsDone` is a multiple of fullCheckEverySteps).
  void afterStep(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef covariance,
                 std::size_t step, double time, std::size_t stepsDone);
  /// Finishes an audit in progress and audits the given covariance completely, now.
  void fullNow(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef covariance,
               std::size_t step, double time);
  /// Drops an audit in progress (a filter restarted).
  void reset() { audit_ = CovarianceAudit(); }

 private:
  double symmetryTolerance_;
  int fullCheckEverySteps_;
  Eigen::Index vehicleSize_;
  CovarianceAudit audit_;
  double workPerStep_ = 0;
};

}  // namespace sonarslam::slam
