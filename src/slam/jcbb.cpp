#include "slam/chi_square.h"
#include "slam/jcbb.h"

#include <Eigen/Cholesky>
#include <limits>
#include <stdexcept>

namespace sonarslam::slam
{
AssociationProblem::AssociationProblem(std::vector<Measurement> measurements,
                                       std::vector<LandmarkPrediction> predictions,
                                       StateCovarianceRef covariance)
    : measurements_(std::move(measurements)),
      predictions_(std::move(predictions)),
      covariance_(covariance),
      forbidden_(measurements_.size(), std::vector<bool>(predictions_.size(), false))
{
  if (covariance_.rows() < 3 || covariance_.rows() != covariance_.cols())
    throw std::invalid_argument("association: the state covariance must be square, robot first");
  for (const auto& p : predictions_)
    if (p.stateOffset < 3 || p.stateOffset + 2 > std::size_t(covariance_.rows()))
      throw std::invalid_argument("association: a landmark's state offset lies outside the state");
  for (std::size_t i = 0; i < measurements_.size(); ++i)
    for (std::size_t j = 0; j < predictions_.size(); ++j)
      if (measurements_[i].type != predictions_[j].type) forbidden_[i][j] = true;
}

void AssociationProblem::forbid(std::size_t measurement, std::size_t prediction)
{
  forbidden_.at(measurement).at(prediction) = true;
}

bool AssociationProblem::allowed(std::size_t measurement, std::size_t prediction) const
{
  return !forbidden_.at(measurement).at(prediction);
}

Vector2 AssociationProblem::innovation(std::size_t measurement, std::size_t prediction) const
{
  const auto& m = measurements_.at(measurement);
  return slam::innovation(m.type == results::LandmarkType::Line, m.z, predictions_.at(prediction).prediction.h);
}

// H_a P H_b^T for predictions a and b, exploiting that each H has only a robot block and one
// landmark block.
Matrix2 AssociationProblem::predictionCrossCovariance(std::size_t a, std::size_t b) const
{
  const auto& pa = predictions_[a];
  const auto& pb = predictions_[b];
  const auto& P = covariance_;
  const Eigen::Index ia = Eigen::Index(pa.stateOffset), ib = Eigen::Index(pb.stateOffset);
  const auto& Hxa = pa.prediction.dhByRobot;
  const auto& Hya = pa.prediction.dhByLandmark;
  const auto& Hxb = pb.prediction.dhByRobot;
  const auto& Hyb = pb.prediction.dhByLandmark;
  return Hxa * P.block<3, 3>(0, 0) * Hxb.transpose() +
         Hya * P.block<2, 3>(ia, 0) * Hxb.transpose() +
         Hxa * P.block<3, 2>(0, ib) * Hyb.transpose() +
         Hya * P.block<2, 2>(ia, ib) * Hyb.transpose();
}

Matrix2 AssociationProblem::innovationCovariance(std::size_t measurement,
                                                 std::size_t prediction) const
{
  return predictionCrossCovariance(prediction, prediction) + measurements_.at(measurement).covariance +
         predictions_.at(prediction).modelCovariance;
}

double AssociationProblem::individualDistance(std::size_t measurement, std::size_t prediction) const
{
  const Vector2 nu = innovation(measurement, prediction);
  const Eigen::LDLT<Matrix2> S(innovationCovariance(measurement, prediction));
  if (S.info() != Eigen::Success || !S.isPositive())
    return std::numeric_limits<double>::infinity();
  return nu.dot(S.solve(nu));
}

Eigen::MatrixXd AssociationProblem::jointInnovationCovariance(
    const std::vector<std::pair<std::size_t, std::size_t>>& pairings) const
{
  const Eigen::Index k = Eigen::Index(pairings.size());
  Eigen::MatrixXd S(2 * k, 2 * k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = a; b < k; ++b)
    {
      const auto [ma, pa] = pairings[std::size_t(a)];
      Matrix2 block = predictionCrossCovariance(pa, pairings[std::size_t(b)].second);
      if (a == b) block += measurements_.at(ma).covariance + predictions_.at(pa).modelCovariance;
      S.block<2, 2>(2 * a, 2 * b) = block;
      S.block<2, 2>(2 * b, 2 * a) = block.transpose();
    }
  return S;
}

double AssociationProblem::jointDistance(
    const std::vector<std::pair<std::size_t, std::size_t>>& pairings) const
{
  if (pairings.empty()) return 0.0;
  Eigen::VectorXd nu(2 * pairings.size());
  for (std::size_t a = 0; a < pairings.size(); ++a)
    nu.segment<2>(Eigen::Index(2 * a)) = innovation(pairings[a].first, pairings[a].second);
  const Eigen::LDLT<Eigen::MatrixXd> factor(jointInnovationCovariance(pairings));
  if (factor.info() != Eigen::Success || !factor.isPositive())
    return std::numeric_limits<double>::infinity();
  return nu.dot(factor.solve(nu));
}

namespace
{
/// The recursive search of Neira and Tardos' JCBB over measurements in order.
class BranchAndBound
{
 public:
  BranchAndBound(const AssociationProblem& problem, const JcbbGates& gates)
      : problem_(problem),
        maxNodes_(gates.maxNodes),
        used_(problem.predictions().size(), false),
        current_(problem.measurements().size())
  {
    best_.pairing.assign(problem.measurements().size(), std::nullopt);
    compatible_.resize(problem.measurements().size());
    const double individualGate = chiSquareQuantile(gates.individualProbability, 2);
    for (std::size_t i = 0; i < problem.measurements().size(); ++i)
      for (std::size_t j = 0; j < problem.predictions().size(); ++j)
        if (problem.allowed(i, j) && problem.individualDistance(i, j) < individualGate)
          compatible_[i].push_back(j);
    jointGate_.assign(problem.measurements().size() + 1, 0.0);
    for (std::size_t k = 1; k < jointGate_.size(); ++k)
      jointGate_[k] = chiSquareQuantile(gates.jointProbability, int(2 * k));
  }

  JcbbResult run()
  {
    search(0);
    return best_;
  }

 private:
  void search(std::size_t measurement)
  {
    ++best_.nodesVisited;
    if (maxNodes_ > 0 && best_.nodesVisited > maxNodes_) return;
    const std::size_t m = problem_.measurements().size();
    if (measurement == m)
    {
      record();
      return;
    }
    for (std::size_t j : compatible_[measurement])
    {
      if (used_[j]) continue;
      pairs_.emplace_back(measurement, j);
      const double d2 = problem_.jointDistance(pairs_);
      if (d2 < jointGate_[pairs_.size()])
      {
        used_[j] = true;
        current_[measurement] = j;
        search(measurement + 1);
        used_[j] = false;
        current_[measurement].reset();
      }
      pairs_.pop_back();
    }
    // Leaving this measurement unpaired can only win if the rest could still beat the best.
    if (pairs_.size() + (m - measurement - 1) >= best_.pairings) search(measurement + 1);
  }

  void record()
  {
    const double d2 = problem_.jointDistance(pairs_);
    if (pairs_.size() > best_.pairings ||
        (pairs_.size() == best_.pairings && pairs_.size() > 0 && d2 < best_.jointDistance))
    {
      best_.pairing = current_;
      best_.pairings = pairs_.size();
      best_.jointDistance = d2;
    }
  }

  const AssociationProblem& problem_;
  std::size_t maxNodes_;
  std::vector<std::vector<std::size_t>> compatible_;  ///< Individually compatible predictions.
  std::vector<double> jointGate_;  ///< Joint chi-square gate by number of pairings.
  std::vector<bool> used_;
  std::vector<std::optional<std::size_t>> current_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  JcbbResult best_;
};
}  // namespace

JcbbResult jointCompatibilityBranchAndBound(const AssociationProblem& problem,
                                            const JcbbGates& gates)
{
  return BranchAndBound(problem, gates).run();
}

}  // namespace sonarslam::slam
