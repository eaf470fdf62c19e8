#pragma once
/// Joint compatibility branch and bound data association (Neira and Tardos, 2001).

#include <sonarslam/results/landmark.h>
#include "slam/observation_models.h"

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

namespace sonarslam::slam
{
/// The full state covariance, row-major like MRPT's CMatrixDynamic so that the filter's
/// covariance is read in place, without a copy.
using StateCovariance = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using StateCovarianceRef = Eigen::Ref<const StateCovariance>;

/// One measurement of a step: its type, robot-frame value and covariance.
struct Measurement
{
  results::LandmarkType type = results::LandmarkType::Point;
  Vector2 z = Vector2::Zero();
  Matrix2 covariance = Matrix2::Identity();
  /// How many sightings it stands for in the tentative list: a triplet line or a point is one;
  /// a line fitted to n readings of one sonar in motion stands for n / 3 (a triplet line's
  /// three readings are one sighting), its consistency already tested by its own chi-square.
  int sightings = 1;
};

/// A map landmark's predicted measurement, linearised at the current state: h, and the
/// Jacobian blocks with respect to the robot pose and to the landmark at `stateOffset`.
struct LandmarkPrediction
{
  std::size_t landmark = 0;  ///< Caller's landmark index (returned in pairings).
  results::LandmarkType type = results::LandmarkType::Point;
  std::size_t stateOffset = 0;  ///< Index of the landmark's first parameter in the state.
  PredictedMeasurement prediction;
  /// What the model leaves out for this landmark (a cylinder's radius not yet or not exactly
  /// known), in the measurement's frame: added to the innovation covariance of every pairing
  /// with it.
  Matrix2 modelCovariance = Matrix2::Zero();
};

/// The association problem of one step: measurements, candidate landmarks, and the state
/// covariance the Jacobians refer to (robot pose at indices 0..2). `allowed(i, j)` can veto
/// pairs for reasons other than statistics (a line whose extent the observed segment does not
/// reach); by default every pair of equal types is allowed.
class AssociationProblem
{
 public:
  AssociationProblem(std::vector<Measurement> measurements,
                     std::vector<LandmarkPrediction> predictions, StateCovarianceRef covariance);

  const std::vector<Measurement>& measurements() const { return measurements_; }
  const std::vector<LandmarkPrediction>& predictions() const { return predictions_; }

  /// Forbids pairing measurement i with prediction j.
  void forbid(std::size_t measurement, std::size_t prediction);
  bool allowed(std::size_t measurement, std::size_t prediction) const;

  /// Innovation z_i - h_j (line angles wrapped).
  Vector2 innovation(std::size_t measurement, std::size_t prediction) const;
  /// Innovation covariance H_j P H_j^T + R_i + M_j (M: LandmarkPrediction::modelCovariance).
  Matrix2 innovationCovariance(std::size_t measurement, std::size_t prediction) const;
  /// Squared Mahalanobis distance of one pairing.
  double individualDistance(std::size_t measurement, std::size_t prediction) const;

  /// Covariance H_a P H_b^T between the predictions of landmarks a and b (prediction indices).
  Matrix2 predictionCrossCovariance(std::size_t a, std::size_t b) const;
  /// The stacked innovation covariance of a set of pairings (measurement, prediction).
  Eigen::MatrixXd jointInnovationCovariance(
      const std::vector<std::pair<std::size_t, std::size_t>>& pairings) const;

  /// Joint squared Mahalanobis distance of a set of pairings (measurement, prediction): the
  /// stacked innovation against the full stacked covariance, cross terms included.
  double jointDistance(const std::vector<std::pair<std::size_t, std::size_t>>& pairings) const;

 private:
  std::vector<Measurement> measurements_;
  std::vector<LandmarkPrediction> predictions_;
  StateCovarianceRef covariance_;
  std::vector<std::vector<bool>> forbidden_;
};

/// The chi-square probabilities of the two gates.
struct JcbbGates
{
  double individualProbability = 0.95;
  double jointProbability = 0.95;
  /// The search stops after visiting this many nodes (0: no limit), keeping the best found.
  std::size_t maxNodes = 0;
};

/// The best hypothesis: for each measurement the prediction index it pairs with (or none).
struct JcbbResult
{
  std::vector<std::optional<std::size_t>> pairing;
  std::size_t pairings = 0;
  double jointDistance = 0;  ///< Of the chosen pairings (0 when there are none).
  std::size_t nodesVisited = 0;
};

/// Finds the largest set of pairings that is jointly compatible (joint distance below the
/// chi-square quantile with 2k dof), every pairing also individually compatible, no landmark
/// used twice; among sets of equal size the one with the smallest joint distance. Exhaustive
/// with the branch-and-bound pruning of Neira and Tardos: a branch is cut when even pairing
/// every remaining measurement could not beat the best hypothesis found.
JcbbResult jointCompatibilityBranchAndBound(const AssociationProblem& problem,
                                            const JcbbGates& gates);

}  // namespace sonarslam::slam
