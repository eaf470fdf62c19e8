// The divergence guard: what the quick and the full check see, and the full check spread over
// steps (CovarianceAudit, DivergenceGuard).
//
// Expected values: covariances built with known eigenvalues (Q diag(l) Q^T with a random
// orthogonal Q), so definiteness is known exactly; hand-placed entries for the rest.

#include "slam/divergence_guard.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <functional>
#include <limits>
#include <random>

using namespace sonarslam::slam;

namespace
{
/// Q diag(eigenvalues) Q^T with Q orthogonal (from the QR of a random matrix): symmetric with
/// exactly these eigenvalues, up to round-off.
StateCovariance withEigenvalues(const Eigen::VectorXd& eigenvalues, unsigned seed)
{
  const Eigen::Index n = eigenvalues.size();
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  Eigen::MatrixXd p = q * eigenvalues.asDiagonal() * q.transpose();
  p = 0.5 * (p + p.transpose());  // exactly symmetric
  return p;
}

/// Throws what the full check throws, or returns normally.
void full(const StateCovariance& p)
{
  checkFilterHealth(Eigen::VectorXd::Zero(p.rows()), p, 7, 0.7, 1e-6, HealthCheck::Full);
}

std::string errorOf(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const DivergenceError& e)
  {
    return e.what();
  }
  return "";
}

/// A healthy block-diagonal covariance: robot (3) and `landmarks` landmarks, each block well
/// conditioned, the robot correlated mildly with every landmark.
StateCovariance healthy(int landmarks)
{
  const Eigen::Index n = 3 + 2 * landmarks;
  StateCovariance p = StateCovariance::Identity(n, n);
  for (Eigen::Index i = 3; i < n; ++i) p(0, i) = p(i, 0) = 0.01;
  return p;
}
}  // namespace

TEST(SlamDivergenceGuard, TheFullCheckMatchesTheEigenvaluesAcrossTileSizes)
{
  // Sizes around the 64-entry tiles (one tile, exactly one, a tile and one entry, several
  // with a short last one). Smallest eigenvalue 1e-3: definite. Smallest -1e-6 of the
  // largest variance: indefinite beyond round-off, rejected. Smallest -1e-12: round-off of
  // a nearly singular covariance, accepted (the tolerance is -1e-9 of the largest variance).
  for (const Eigen::Index n : {Eigen::Index(5), Eigen::Index(64), Eigen::Index(65),
                               Eigen::Index(203)})
  {
    Eigen::VectorXd l = Eigen::VectorXd::LinSpaced(n, 1e-3, 2.0);
    EXPECT_NO_THROW(full(withEigenvalues(l, unsigned(n)))) << n;
    l[n / 2] = -1e-6 * 2.0;
    EXPECT_NE(errorOf([&] { full(withEigenvalues(l, unsigned(n))); }).find("not positive definite"),
              std::string::npos)
        << n;
    l[n / 2] = -1e-12 * 2.0;
    EXPECT_NO_THROW(full(withEigenvalues(l, unsigned(n)))) << n;
  }
}

TEST(SlamDivergenceGuard, TheQuickCheckSeesARobotLandmarkCorrelationBeyondOne)
{
  StateCovariance p = healthy(40);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(p.rows());
  EXPECT_NO_THROW(checkFilterHealth(x, p, 7, 0.7, 1e-6, HealthCheck::Quick));
  // Landmark 30's x (state entry 3 + 60) and the robot's y: correlation 1.2, every variance 1
  // and every 2x2 block fine; the 5x5 robot-landmark block has eigenvalue 1 - 1.2 < 0.
  p(1, 63) = p(63, 1) = 1.2;
  const std::string message =
      errorOf([&] { checkFilterHealth(x, p, 7, 0.7, 1e-6, HealthCheck::Quick); });
  EXPECT_NE(message.find("robot and landmark 30"), std::string::npos) << message;
  EXPECT_NE(message.find("step 7"), std::string::npos) << message;
}

TEST(SlamDivergenceGuard, OnlyTheFullCheckSeesWhatLiesBetweenLandmarks)
{
  // 100 landmarks: 203 entries, four tiles; the problems are placed between landmarks of
  // different tiles, where no block the quick check reads can see them.
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(203);
  const auto quickPasses = [&](const StateCovariance& p) {
    EXPECT_NO_THROW(checkFilterHealth(x, p, 7, 0.7, 1e-6, HealthCheck::Quick));
  };
  StateCovariance p = healthy(100);
  EXPECT_NO_THROW(full(p));

  p(13, 190) = p(190, 13) = 1.5;  // landmarks 5 and 93 correlated beyond 1
  quickPasses(p);
  EXPECT_NE(errorOf([&] { full(p); }).find("not positive definite"), std::string::npos);

  p = healthy(100);
  p(190, 13) = std::numeric_limits<double>::quiet_NaN();
  quickPasses(p);
  EXPECT_NE(errorOf([&] { full(p); }).find("non-finite"), std::string::npos);

  p = healthy(100);
  p(190, 13) = 1e-3;  // P(13, 190) = 0: asymmetric by 1e-3 of the largest variance (1)
  quickPasses(p);
  const std::string message = errorOf([&] { full(p); });
  EXPECT_NE(message.find("not symmetric"), std::string::npos) << message;
  EXPECT_NE(message.find("rows 128-191, columns 0-63"), std::string::npos) << message;
  p(190, 13) = 1e-7;  // within the tolerance, 1e-6
  EXPECT_NO_THROW(full(p));
}

TEST(SlamDivergenceGuard, TheSpreadFullCheckNamesTheStepItsCopyWasTakenAt)
{
  // Every 25 steps the covariance is copied; its audit is spread over that step and the 24
  // after. A covariance that turns indefinite at step 50 (between landmarks 5 and 93, where
  // only the full check sees it) is reported while the audit of step 50's copy runs, naming
  // step 50, and not before step 50.
  DivergenceGuard guard(1e-6, 25, 3);
  const StateCovariance good = healthy(100);
  StateCovariance bad = good;
  bad(13, 190) = bad(190, 13) = 1.5;
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(good.rows());
  std::size_t reportedAt = 0;
  std::string message;
  for (std::size_t done = 1; done <= 100 && reportedAt == 0; ++done)
    try
    {
      guard.afterStep(x, done >= 50 ? bad : good, done, 0.1 * double(done), done);
    }
    catch (const DivergenceError& e)
    {
      reportedAt = done;
      message = e.what();
    }
  EXPECT_GE(reportedAt, 50u);
  EXPECT_LT(reportedAt, 75u);
  EXPECT_NE(message.find("step 50 "), std::string::npos) << message;
}

TEST(SlamDivergenceGuard, TheFullCheckIsSpreadOverTheSteps)
{
  // The audit of one copy does about 1/25 of its work per step: a problem in the last tile
  // (landmark 499, the last entries of 1003) is found only in a later step than the copy's,
  // and by the 25th step, before the next copy. (At 500 landmarks one tile operation is
  // about 1/30 of a step's share; on small maps the shares are coarser and the audit ends
  // in fewer steps.)
  CovarianceAudit audit;
  StateCovariance p = healthy(500);
  p(1001, 1001) = p(1002, 1002) = 0.5;
  p(1001, 1002) = p(1002, 1001) = 0.6;  // det < 0 in the full check's last diagonal tile
  // (the quick check would see this block too; the audit is tested on its own here)
  audit.start(p, 50, 5.0, 1e-6);
  const double share = audit.totalWork() / 25;
  int calls = 0;
  std::string message;
  try
  {
    while (audit.advance(share)) ++calls;
  }
  catch (const DivergenceError& e)
  {
    message = e.what();
  }
  EXPECT_NE(message.find("step 50 "), std::string::npos) << message;
  EXPECT_GE(calls, 22);  // the work before the last tile is nearly all of it
  EXPECT_LT(calls, 25);
  EXPECT_FALSE(audit.active());
}
