#include "angle_manifold.h"
#include "factors.h"

#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/smoother.h>
#include "smooth/whitening.h"

#include <SuiteSparse_config.h>
#include <ceres/ceres.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <tuple>

namespace sonarslam::smooth
{
namespace
{
// SuiteSparse's memory on 64-byte boundaries. SuiteSparseQR (the covariances below) does its
// dense work in BLAS (ATLAS on Debian), whose kernels take different paths, and so round
// differently, by the alignment of the arrays they get; glibc's malloc aligns to 16 bytes
// only, so the smoother's covariances changed in the last bits with the heap's layout (the
// length of the output folder's name changed them; so did `sonarslam run` against the four
// subcommands one after the other). Every SuiteSparse allocation starting on a cache line
// makes them a function of the problem alone. Installed before main (no thread runs yet);
// memory from glibc's malloc and from posix_memalign are both released by free.
constexpr std::size_t kSuiteSparseAlignment = 64;

void* alignedMalloc(std::size_t size)
{
  void* p = nullptr;
  return posix_memalign(&p, kSuiteSparseAlignment, size > 0 ? size : 1) == 0 ? p : nullptr;
}

void* alignedCalloc(std::size_t count, std::size_t size)
{
  if (size > 0 && count > std::size_t(-1) / size) return nullptr;
  void* p = alignedMalloc(count * size);
  if (p) std::memset(p, 0, count * size);
  return p;
}

void* alignedRealloc(void* old, std::size_t size)
{
  if (!old) return alignedMalloc(size);
  void* p = alignedMalloc(size);
  if (!p) return nullptr;  // realloc's contract: the old block stays valid
  std::memcpy(p, old, std::min(size, malloc_usable_size(old)));
  std::free(old);
  return p;
}

const bool kSuiteSparseAligned = [] {
  SuiteSparse_config.malloc_func = alignedMalloc;
  SuiteSparse_config.calloc_func = alignedCalloc;
  SuiteSparse_config.realloc_func = alignedRealloc;
  SuiteSparse_config.free_func = std::free;
  return true;
}();

bool isFinite(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.phi); }

/// Throws std::invalid_argument naming the first inconsistency of the input.
void validate(const SmootherInput& input)
{
  if (input.initialPoses.empty()) throw std::invalid_argument("smoother: the run has no poses");
  if (input.odometry.size() != input.initialPoses.size())
    throw std::invalid_argument("smoother: " + std::to_string(input.odometry.size()) +
                                " odometry poses but " + std::to_string(input.initialPoses.size()) +
                                " initial poses");
  for (std::size_t i = 0; i < input.initialPoses.size(); ++i)
    if (!isFinite(input.initialPoses[i]) || !isFinite(input.odometry[i]))
      throw std::invalid_argument("smoother: pose of step " + std::to_string(i) + " is not finite");
  for (const auto& landmark : input.landmarks)
    if (!landmark.params.allFinite())
      throw std::invalid_argument("smoother: landmark " + std::to_string(landmark.id) +
                                  " has non-finite parameters");
}

std::unique_ptr<ceres::LossFunction> makeLoss(const SmootherOptions& options)
{
  // Ceres's scale a puts the knee at squared norm a^2; ours is in standard deviations.
  const double a = options.lossScale;
  switch (options.loss)
  {
    case RobustLoss::Huber: return std::make_unique<ceres::HuberLoss>(a);
    case RobustLoss::Cauchy: return std::make_unique<ceres::CauchyLoss>(a);
    case RobustLoss::None: break;
  }
  return nullptr;
}

ceres::LinearSolverType linearSolverType(LinearSolver solver)
{
  switch (solver)
  {
    case LinearSolver::SparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
    case LinearSolver::SparseSchur: return ceres::SPARSE_SCHUR;
    case LinearSolver::DenseSchur: return ceres::DENSE_SCHUR;
    case LinearSolver::DenseQr: return ceres::DENSE_QR;
    case LinearSolver::IterativeSchur: return ceres::ITERATIVE_SCHUR;
  }
  throw std::invalid_argument("smoother: linear solver " +
                              std::to_string(static_cast<int>(solver)) + " is not one of Ceres's");
}

/// The parameter blocks Ceres optimises in place, and the problem over them.
class SmoothingProblem
{
 public:
  SmoothingProblem(const SmootherInput& input, const SmootherOptions& options)
      : input_(input), options_(options), loss_(makeLoss(options))
  {
    // The loss is shared by every observation factor: the problem must not delete it.
    ceres::Problem::Options problemOptions;
    problemOptions.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(problemOptions);
    addPoses();
    addOdometryFactors();
    indexLandmarks();
    addObservationFactors();
    addReadingFactors();
    addRightAngleFactors();
  }

  ceres::Problem& problem() { return *problem_; }
  std::size_t odometryFactors() const { return odometryFactors_; }
  std::size_t pointFactors() const { return pointFactors_; }
  std::size_t lineFactors() const { return lineFactors_; }
  std::size_t readingFactors() const { return readingFactors_; }
  std::size_t rightAngleFactors() const { return rightAngleFactors_; }
  /// The range scale error k's block, when readings use it.
  double* rangeScaleBlock() { return readingFactors_ > 0 ? rangeScale_ : nullptr; }
  /// The odometry's turn scale error s and heading drift c, when estimated (else 0).
  double turnScale() const { return *turnScale_; }
  double headingDrift() const { return *headingDrift_; }
  /// The odometry factor of step i + 1 and the reading factor of input row i.
  const std::vector<ceres::ResidualBlockId>& odometryBlocks() const { return odometryBlocks_; }
  const std::vector<ceres::ResidualBlockId>& readingBlocks() const { return readingBlocks_; }
  /// The sigmas that whiten odometry factor i (its covariance is diagonal).
  Eigen::Vector3d odometrySigmas(std::size_t i) const { return odometrySigmas_[i]; }

  Pose2 pose(std::size_t i) const { return {poses_[i][0], poses_[i][1], wrapToPi(poses_[i][2])}; }
  double* poseBlock(std::size_t i) { return poses_[i]; }
  double* landmarkBlock(std::size_t i) { return landmarks_[i]; }
  double radius(std::size_t i) const { return radii_[i][0]; }
  /// Holds every estimated radius at its value (before the covariance recovery).
  void holdRadii()
  {
    for (double* radius : radii_)
      if (problem_->HasParameterBlock(radius) && !problem_->IsParameterBlockConstant(radius))
        problem_->SetParameterBlockConstant(radius);
  }
  bool observed(std::size_t i) const { return observationCount_[i] > 0; }
  int observationCount(std::size_t i) const { return observationCount_[i]; }

 private:
  void addPoses()
  {
    // One buffer for every parameter block, poses first: Ceres orders the columns of its
    // sparse solve by the blocks' addresses, so they must follow the blocks' indices (a
    // result that depended on where the heap put two vectors would differ between runs in
    // one process).
    storage_.assign(3 * input_.initialPoses.size() + 3 * input_.landmarks.size() + 3, 0.0);
    double* next = storage_.data();
    for (const auto& p : input_.initialPoses)
    {
      next[0] = p.x, next[1] = p.y, next[2] = wrapToPi(p.phi);
      poses_.push_back(next);
      next += 3;
    }
    for (std::size_t i = 0; i < input_.landmarks.size(); ++i, next += 2) landmarks_.push_back(next);
    for (std::size_t i = 0; i < input_.landmarks.size(); ++i, next += 1) radii_.push_back(next);
    rangeScale_ = next++;  // k starts at 0, its prior's mean
    turnScale_ = next++;   // s and c likewise
    headingDrift_ = next;
    ceres::Manifold* manifold = detail::newPoseManifold();  // shared; the problem owns it
    for (double* block : poses_) problem_->AddParameterBlock(block, 3, manifold);
    // Gauge: the first pose is where the run starts; everything else is relative to it.
    problem_->SetParameterBlockConstant(poses_.front());
  }

  void addOdometryFactors()
  {
    for (std::size_t i = 1; i < poses_.size(); ++i)
    {
      const Pose2 increment = between(input_.odometry[i - 1], input_.odometry[i]);
      const Eigen::Matrix3d covariance =
          input_.odometryNoise.incrementCovariance(increment.x, increment.y, increment.phi);
      const Eigen::Vector3d measured(increment.x, increment.y, increment.phi);
      const Eigen::Matrix3d sqrtInformation = squareRootInformation<3>(covariance);
      odometryBlocks_.push_back(
          options_.estimateOdometryBias
              ? problem_->AddResidualBlock(
                    detail::BiasedOdometryResidual::create(measured, sqrtInformation), nullptr,
                    poses_[i - 1], poses_[i], turnScale_, headingDrift_)
              : problem_->AddResidualBlock(detail::OdometryResidual::create(measured, sqrtInformation),
                                           nullptr, poses_[i - 1], poses_[i]));
      odometrySigmas_.push_back(covariance.diagonal().cwiseSqrt());
      ++odometryFactors_;
    }
    if (!options_.estimateOdometryBias || odometryBlocks_.empty()) return;
    // s and c under the filter's priors; a prior of 1e-6 or less holds the term at 0.
    *turnScale_ = options_.turnScalePriorMean;  // s starts at its prior's mean, c at 0
    for (const auto& [block, sigma, mean] :
         {std::tuple{turnScale_, options_.turnScalePriorStd, options_.turnScalePriorMean},
          std::tuple{headingDrift_, options_.headingDriftPriorStd, 0.0}})
    {
      if (!(sigma > 0 && std::isfinite(sigma)))
        throw std::invalid_argument("smoother: the odometry bias priors' sigmas must be positive");
      if (sigma <= 1e-6)
        problem_->SetParameterBlockConstant(block);
      else
        problem_->AddResidualBlock(detail::RadiusPriorResidual::create(sigma, mean), nullptr, block);
    }
  }

  void indexLandmarks()
  {
    for (std::size_t i = 0; i < input_.landmarks.size(); ++i)
    {
      const results::Landmark& landmark = input_.landmarks[i];
      if (!indexOfId_.emplace(landmark.id, i).second)
        throw std::invalid_argument("smoother: duplicate landmark id " + std::to_string(landmark.id));
      landmarks_[i][0] = landmark.params[0];
      landmarks_[i][1] = landmark.params[1];
      if (!(std::isfinite(landmark.radius) && landmark.radius >= 0))
        throw std::invalid_argument("smoother: landmark " + std::to_string(landmark.id) +
                                    " has a radius that is not finite and non-negative");
      radii_[i][0] = landmark.radius;
    }
    observationCount_.assign(landmarks_.size(), 0);
  }

  void addObservationFactors()
  {
    for (std::size_t row = 0; row < input_.associations.size(); ++row)
    {
      const results::Association& a = input_.associations[row];
      const std::string where = "smoother: association " + std::to_string(row) + " (step " +
                                std::to_string(a.step) + ", landmark " +
                                std::to_string(a.landmarkId) + "): ";
      if (a.step >= poses_.size())
        throw std::invalid_argument(where + "step beyond the " + std::to_string(poses_.size()) +
                                    " poses of the run");
      const auto found = indexOfId_.find(a.landmarkId);
      if (found == indexOfId_.end()) throw std::invalid_argument(where + "no such landmark in the map");
      const std::size_t index = found->second;
      if (input_.landmarks[index].type != a.type)
        throw std::invalid_argument(where + "type " + toString(a.type) + " but the landmark is a " +
                                    toString(input_.landmarks[index].type));
      if (!a.measurement.allFinite()) throw std::invalid_argument(where + "measurement not finite");
      Eigen::Matrix2d sqrtInformation;
      try
      {
        sqrtInformation = squareRootInformation<2>(a.covariance);
      }
      catch (const std::invalid_argument& e)
      {
        throw std::invalid_argument(where + e.what());
      }
      double* landmark = landmarks_[index];
      if (a.type == results::LandmarkType::Point)
      {
        // A cylinder (radius 0: a point); the radius is estimated, or held at the map's.
        problem_->AddResidualBlock(
            detail::CylinderObservationResidual::create(a.measurement, sqrtInformation,
                                                        Eigen::Vector2d(-options_.cylinderViewLagM, 0.0)),
            loss_.get(),
            poses_[a.step], landmark, radii_[index]);
        ++pointFactors_;
      }
      else
      {
        problem_->AddResidualBlock(
            detail::LineObservationResidual::create(a.measurement, sqrtInformation), loss_.get(),
            poses_[a.step], landmark);
        ++lineFactors_;
      }
      countObservation(index);
    }
  }

  /// A range factor per reading, on the landmark's blocks and the run's k.
  void addReadingFactors()
  {
    for (std::size_t row = 0; row < input_.readings.size(); ++row)
    {
      const results::ReadingUpdate& r = input_.readings[row];
      const std::string where = "smoother: reading " + std::to_string(row) + " (step " +
                                std::to_string(r.step) + ", landmark " +
                                std::to_string(r.landmarkId) + "): ";
      if (r.step >= poses_.size())
        throw std::invalid_argument(where + "step beyond the " + std::to_string(poses_.size()) +
                                    " poses of the run");
      const auto found = indexOfId_.find(r.landmarkId);
      if (found == indexOfId_.end()) throw std::invalid_argument(where + "no such landmark in the map");
      const std::size_t index = found->second;
      if (input_.landmarks[index].type != r.type)
        throw std::invalid_argument(where + "type " + toString(r.type) + " but the landmark is a " +
                                    toString(input_.landmarks[index].type));
      if (!(std::isfinite(r.range) && r.range > 0 && std::isfinite(r.sigma) && r.sigma > 0 &&
            std::isfinite(r.transducer.x) && std::isfinite(r.transducer.y)))
        throw std::invalid_argument(where + "range, sigma or transducer position not finite and positive");
      const Eigen::Vector2d mount(r.transducer.x, r.transducer.y);
      if (r.type == results::LandmarkType::Point)
        readingBlocks_.push_back(problem_->AddResidualBlock(
            detail::PointReadingResidual::create(mount, r.range, r.sigma), loss_.get(),
            poses_[r.step], landmarks_[index], radii_[index], rangeScale_));
      else
        readingBlocks_.push_back(problem_->AddResidualBlock(
            detail::WallReadingResidual::create(mount, r.range, r.sigma), loss_.get(),
            poses_[r.step], landmarks_[index], rangeScale_));
      if (readingFactors_++ == 0)
      {
        // k, shared by every reading, under the filter's prior N(0, sigma^2).
        if (!(options_.rangeScalePriorStd > 0 && std::isfinite(options_.rangeScalePriorStd)))
          throw std::invalid_argument("smoother: the range scale prior's sigma must be positive");
        problem_->AddResidualBlock(detail::RadiusPriorResidual::create(options_.rangeScalePriorStd),
                                   nullptr, rangeScale_);
      }
      countObservation(index);
    }
  }

  /// The filter's prior that walls meet at right angles (SmootherOptions::rightAngleSigmaDeg),
  /// on the map the smoother starts from: the first observed wall whose seen extent reaches the
  /// minimum length is the reference, and each other such wall within the tolerance of square to
  /// it is tied to it at that multiple of 90 degrees.
  void addRightAngleFactors()
  {
    if (!(options_.rightAngleSigmaDeg > 0)) return;
    const auto longEnough = [&](std::size_t i) {
      const results::Landmark& l = input_.landmarks[i];
      if (l.type != results::LandmarkType::Line || !observed(i) || !l.extent) return false;
      const auto& [a, b] = *l.extent;
      return std::hypot(b.x - a.x, b.y - a.y) >= options_.rightAngleMinLengthM;
    };
    std::optional<std::size_t> reference;
    for (std::size_t i = 0; i < input_.landmarks.size() && !reference; ++i)
      if (longEnough(i)) reference = i;
    if (!reference) return;
    const double quarter = 0.5 * kPi, sigma = degToRad(options_.rightAngleSigmaDeg);
    for (std::size_t i = 0; i < input_.landmarks.size(); ++i)
    {
      if (i == *reference || !longEnough(i)) continue;
      const double d = landmarks_[i][1] - landmarks_[*reference][1];
      const double turns = std::round(d / quarter);
      if (std::abs(d - quarter * turns) > degToRad(options_.rightAngleToleranceDeg)) continue;
      problem_->AddResidualBlock(detail::RightAngleResidual::create(int(turns), sigma), nullptr, landmarks_[i],
                                 landmarks_[*reference]);
      ++rightAngleFactors_;
    }
  }

  /// Counts an observation of landmark `index`; at the first, sets up its blocks: a line's
  /// wrapping manifold, a cylinder's radius prior (or the radius held at the map's).
  void countObservation(std::size_t index)
  {
    if (observationCount_[index]++ > 0) return;
    double* landmark = landmarks_[index];
    if (input_.landmarks[index].type == results::LandmarkType::Line)
    {
      // One manifold for every line (the problem owns it).
      if (!lineManifold_) lineManifold_ = detail::newLineManifold();
      problem_->SetManifold(landmark, lineManifold_);
      return;
    }
    double* radius = radii_[index];
    if (options_.radiusPriorStdM > 0)
    {
      problem_->AddResidualBlock(detail::RadiusPriorResidual::create(options_.radiusPriorStdM), nullptr,
                                 radius);
      problem_->SetParameterLowerBound(radius, 0, 0.0);
    }
    else
      problem_->SetParameterBlockConstant(radius);
  }

  const SmootherInput& input_;
  const SmootherOptions& options_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<double> storage_;   ///< Every block's parameters: poses (3 each), landmarks (2), radii (1).
  std::vector<double*> poses_;     ///< Into storage_.
  std::vector<double*> landmarks_;
  std::vector<double*> radii_;  ///< Into storage_: one per landmark (points' cylinder radius).
  double* rangeScale_ = nullptr;  ///< Into storage_, after the radii: the range scale error k.
  double* turnScale_ = nullptr;   ///< Into storage_, last two: the odometry's s and c.
  double* headingDrift_ = nullptr;
  ceres::Manifold* lineManifold_ = nullptr;  ///< Shared by the line blocks; the problem owns it.
  std::vector<ceres::ResidualBlockId> odometryBlocks_, readingBlocks_;
  std::vector<Eigen::Vector3d> odometrySigmas_;
  std::map<int, std::size_t> indexOfId_;
  std::vector<int> observationCount_;
  std::size_t odometryFactors_ = 0, pointFactors_ = 0, lineFactors_ = 0, readingFactors_ = 0, rightAngleFactors_ = 0;
};

ceres::Solver::Options solverOptions(const SmootherOptions& options)
{
  ceres::Solver::Options solver;
  solver.linear_solver_type = linearSolverType(options.linearSolver);
  solver.max_num_iterations = options.maxIterations;
  solver.function_tolerance = options.functionTolerance;
  solver.gradient_tolerance = options.gradientTolerance;
  solver.parameter_tolerance = options.parameterTolerance;
  solver.num_threads = options.threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

/// The landmark as the solver left it: parameters normalised, extent moved onto the new line.
results::Landmark smoothedLandmark(const results::Landmark& initial, const double* params,
                                   double radius, int observations)
{
  results::Landmark landmark = initial;
  landmark.observations = observations;
  if (initial.type == results::LandmarkType::Point)
  {
    landmark.params = {params[0], params[1]};
    landmark.radius = radius;
    return landmark;
  }
  landmark.params = normalisedLine(params[0], params[1]);
  if (initial.extent)
    for (Point2& end : *landmark.extent)
      end = projectOntoLine(end, landmark.params[0], landmark.params[1]);
  return landmark;
}

/// Recovers the final pose's covariance and (optionally) the landmarks'. Returns false when
/// the Jacobian is rank deficient (some block not determined by the data).
bool recoverCovariances(SmoothingProblem& smoothing, const SmootherInput& input,
                        const SmootherOptions& options, SmootherResult& result)
{
  ceres::Covariance::Options covarianceOptions;
  covarianceOptions.num_threads = options.threads;
  covarianceOptions.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(covarianceOptions);
  const std::size_t last = result.poses.size() - 1;
  std::vector<std::pair<const double*, const double*>> blocks{
      {smoothing.poseBlock(last), smoothing.poseBlock(last)}};
  if (options.landmarkCovariance)
    for (std::size_t i = 0; i < input.landmarks.size(); ++i)
      if (smoothing.observed(i)) blocks.emplace_back(smoothing.landmarkBlock(i), smoothing.landmarkBlock(i));
  if (const double* k = smoothing.rangeScaleBlock()) blocks.emplace_back(k, k);
  // The covariances are those given the radii: with the radius blocks in the Jacobian, SPQR's
  // result varied in the last bits between a run alone and two at once (its threading), and
  // outputs must not depend on what else runs.
  smoothing.holdRadii();
  if (!covariance.Compute(blocks, &smoothing.problem())) return false;

  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> pose;
  covariance.GetCovarianceBlockInTangentSpace(smoothing.poseBlock(last), smoothing.poseBlock(last),
                                              pose.data());
  result.finalPoseCovariance = Eigen::Matrix3d(pose);
  if (const double* k = smoothing.rangeScaleBlock())
  {
    double variance = 0;
    covariance.GetCovarianceBlock(k, k, &variance);
    result.rangeScaleErrorSigma = std::sqrt(variance);
  }
  if (!options.landmarkCovariance) return true;
  for (std::size_t i = 0; i < input.landmarks.size(); ++i)
  {
    if (!smoothing.observed(i)) continue;
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> block;
    covariance.GetCovarianceBlockInTangentSpace(smoothing.landmarkBlock(i), smoothing.landmarkBlock(i),
                                                block.data());
    result.landmarks[i].covariance = Eigen::Matrix2d(block);
  }
  return true;
}

/// The redundancy numbers 1 - diag(J_b C J_b') of one residual block b (whitened, its loss
/// applied as in the solve), C the covariance of the free blocks it touches.
Eigen::VectorXd redundancy(const ceres::Problem& problem, ceres::ResidualBlockId block,
                           const ceres::Covariance& covariance)
{
  std::vector<double*> parameters;
  problem.GetParameterBlocksForResidualBlock(block, &parameters);
  const int rows = problem.GetCostFunctionForResidualBlock(block)->num_residuals();
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobians;
  std::vector<double*> pointers;
  for (double* p : parameters)
  {
    const bool constant = problem.IsParameterBlockConstant(p);
    jacobians.emplace_back(rows, constant ? 0 : problem.ParameterBlockTangentSize(p));
    pointers.push_back(constant ? nullptr : jacobians.back().data());
  }
  Eigen::VectorXd residual(rows);
  double cost = 0;
  if (!problem.EvaluateResidualBlock(block, true, &cost, residual.data(), pointers.data()))
    throw std::runtime_error("smoother: a factor could not be evaluated at the solution");
  Eigen::MatrixXd hat = Eigen::MatrixXd::Zero(rows, rows);
  for (std::size_t i = 0; i < parameters.size(); ++i)
  {
    if (!pointers[i]) continue;
    for (std::size_t j = 0; j < parameters.size(); ++j)
    {
      if (!pointers[j]) continue;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(jacobians[i].cols(),
                                                                             jacobians[j].cols());
      covariance.GetCovarianceBlockInTangentSpace(parameters[i], parameters[j], c.data());
      hat += jacobians[i] * c * jacobians[j].transpose();
    }
  }
  return (Eigen::VectorXd::Ones(rows) - hat.diagonal()).cwiseMax(0.0).cwiseMin(1.0);
}

/// The whitened residual of one block (its loss off).
Eigen::VectorXd whitenedResidual(const ceres::Problem& problem, ceres::ResidualBlockId block)
{
  const int rows = problem.GetCostFunctionForResidualBlock(block)->num_residuals();
  Eigen::VectorXd residual(rows);
  double cost = 0;
  if (!problem.EvaluateResidualBlock(block, false, &cost, residual.data(), nullptr))
    throw std::runtime_error("smoother: a factor could not be evaluated at the solution");
  return residual;
}

/// The odometry and reading residuals with their redundancies (SmootherResiduals), radii held.
SmootherResiduals residualsWithRedundancy(SmoothingProblem& smoothing, const SmootherInput& input,
                                          const SmootherOptions& options)
{
  ceres::Problem& problem = smoothing.problem();
  smoothing.holdRadii();
  std::vector<ceres::ResidualBlockId> blocks = smoothing.odometryBlocks();
  blocks.insert(blocks.end(), smoothing.readingBlocks().begin(), smoothing.readingBlocks().end());
  // Every pair of free blocks a factor touches, once (Ceres takes (a, b) for (b, a) too).
  std::set<std::pair<const double*, const double*>> pairs;
  for (ceres::ResidualBlockId block : blocks)
  {
    std::vector<double*> parameters;
    problem.GetParameterBlocksForResidualBlock(block, &parameters);
    for (std::size_t i = 0; i < parameters.size(); ++i)
      for (std::size_t j = i; j < parameters.size(); ++j)
        if (!problem.IsParameterBlockConstant(parameters[i]) &&
            !problem.IsParameterBlockConstant(parameters[j]))
          pairs.insert(std::minmax<const double*>(parameters[i], parameters[j]));
  }
  ceres::Covariance::Options covarianceOptions;
  covarianceOptions.num_threads = options.threads;
  covarianceOptions.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(covarianceOptions);
  if (!covariance.Compute(std::vector<std::pair<const double*, const double*>>(pairs.begin(), pairs.end()),
                          &problem))
    throw std::runtime_error(
        "smoother: the residuals' redundancies need the covariance of the solution, and its "
        "Jacobian is rank deficient (some pose or landmark is not determined by the data)");

  SmootherResiduals out;
  for (std::size_t i = 0; i < smoothing.odometryBlocks().size(); ++i)
  {
    const ceres::ResidualBlockId block = smoothing.odometryBlocks()[i];
    IncrementResidual r;
    r.step = i + 1;
    r.error = whitenedResidual(problem, block).cwiseProduct(smoothing.odometrySigmas(i));
    r.redundancy = redundancy(problem, block, covariance);
    out.increments.push_back(r);
  }
  for (std::size_t row = 0; row < smoothing.readingBlocks().size(); ++row)
  {
    const ceres::ResidualBlockId block = smoothing.readingBlocks()[row];
    ReadingResidual r;
    r.row = row;
    r.error = whitenedResidual(problem, block)[0] * input.readings[row].sigma;
    r.redundancy = redundancy(problem, block, covariance)[0];
    out.readings.push_back(r);
  }
  return out;
}
}  // namespace

std::size_t useReadingsInPlaceOfFeatures(SmootherInput& input)
{
  std::map<int, std::size_t> lastReading;  // the landmarks the EKF updated with raw readings
  for (const auto& r : input.readings)
  {
    auto [at, added] = lastReading.emplace(r.landmarkId, r.step);
    if (!added) at->second = std::max(at->second, r.step);
  }
  const auto replaced = [&](const results::Association& a) {
    if (a.initialised) return false;
    const auto last = lastReading.find(a.landmarkId);
    if (last == lastReading.end()) return false;
    // A point landmark's features after its last reading share no echo with a reading the
    // smoother has: the filter updated a column with them once its radius passed [slam]
    // point_readings_max_radius_m. A wall read by readings is never handed to its features.
    return a.type == results::LandmarkType::Line || a.step <= last->second;
  };
  const std::size_t before = input.associations.size();
  input.associations.erase(std::remove_if(input.associations.begin(), input.associations.end(), replaced),
                           input.associations.end());
  return before - input.associations.size();
}

SmootherResult smoothRun(const SmootherInput& input, const SmootherOptions& options,
                         SmootherResiduals* residuals)
{
  const auto start = std::chrono::steady_clock::now();
  validate(input);
  SmoothingProblem smoothing(input, options);

  ceres::Solver::Summary summary;
  ceres::Solve(solverOptions(options), &smoothing.problem(), &summary);

  SmootherResult result;
  result.odometryFactors = smoothing.odometryFactors();
  result.pointFactors = smoothing.pointFactors();
  result.lineFactors = smoothing.lineFactors();
  result.readingFactors = smoothing.readingFactors();
  result.rightAngleFactors = smoothing.rightAngleFactors();
  if (const double* k = smoothing.rangeScaleBlock()) result.rangeScaleError = *k;
  if (options.estimateOdometryBias)
  {
    result.turnScaleError = smoothing.turnScale();
    result.headingDrift = smoothing.headingDrift();
  }
  for (std::size_t i = 0; i < input.initialPoses.size(); ++i) result.poses.push_back(smoothing.pose(i));
  for (std::size_t i = 0; i < input.landmarks.size(); ++i)
  {
    result.landmarks.push_back(
        smoothedLandmark(input.landmarks[i], smoothing.landmarkBlock(i), smoothing.radius(i),
                         smoothing.observationCount(i)));
    if (!smoothing.observed(i)) ++result.unobservedLandmarks;
  }

  result.summary.initialCost = summary.initial_cost;
  result.summary.finalCost = summary.final_cost;
  result.summary.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.summary.converged = summary.termination_type == ceres::CONVERGENCE;
  result.summary.report = summary.BriefReport();
  const auto covarianceStart = std::chrono::steady_clock::now();
  if (options.recoverCovariances && summary.IsSolutionUsable() &&
      !recoverCovariances(smoothing, input, options, result))
    result.summary.report += " (covariance recovery failed: rank-deficient Jacobian)";
  if (residuals) *residuals = residualsWithRedundancy(smoothing, input, options);
  result.summary.covarianceSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - covarianceStart).count();
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

SmootherInput prefixOf(const SmootherInput& input, std::size_t lastStep)
{
  if (lastStep >= input.initialPoses.size() || lastStep >= input.odometry.size())
    throw std::invalid_argument("smoother: step " + std::to_string(lastStep) + " is beyond the run's " +
                                std::to_string(input.initialPoses.size()) + " steps");
  SmootherInput prefix;
  prefix.odometry.assign(input.odometry.begin(), input.odometry.begin() + std::ptrdiff_t(lastStep + 1));
  prefix.initialPoses.assign(input.initialPoses.begin(),
                             input.initialPoses.begin() + std::ptrdiff_t(lastStep + 1));
  prefix.landmarks = input.landmarks;
  std::copy_if(input.associations.begin(), input.associations.end(), std::back_inserter(prefix.associations),
               [lastStep](const results::Association& a) { return a.step <= lastStep; });
  std::copy_if(input.readings.begin(), input.readings.end(), std::back_inserter(prefix.readings),
               [lastStep](const results::ReadingUpdate& r) { return r.step <= lastStep; });
  prefix.odometryNoise = input.odometryNoise;
  // A wall's right-angle factor needs its seen extent to reach right_angle_min_length_m, and the
  // map's extent is the whole run's: walls the filter squared late would tie a prefix's
  // heading with what comes after it (poles seed 9: causal optimum 1.4 mm with the map's
  // extents, 5.0 mm without the factors, the EKF 5.7 mm). A prefix's wall is seen as far as
  // the feet of its readings up to the last step reach (none: no extent, no factor).
  for (results::Landmark& wall : prefix.landmarks)
  {
    if (wall.type != results::LandmarkType::Line) continue;
    wall.extent.reset();
    const double c = std::cos(wall.params.y()), s = std::sin(wall.params.y());
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const results::ReadingUpdate& r : prefix.readings)
    {
      if (r.landmarkId != wall.id || r.type != results::LandmarkType::Line) continue;
      const Pose2 transducer = compose(prefix.initialPoses[r.step], r.transducer);
      const double along = -transducer.x * s + transducer.y * c;  // along the wall's direction
      low = std::min(low, along);
      high = std::max(high, along);
    }
    if (!(low <= high)) continue;
    const Point2 foot(wall.params.x() * c, wall.params.x() * s);
    wall.extent = std::array<Point2, 2>{Point2(foot.x - low * s, foot.y + low * c),
                                        Point2(foot.x - high * s, foot.y + high * c)};
  }
  return prefix;
}

CausalOptimum smoothCausally(const SmootherInput& input, const SmootherOptions& options,
                             std::size_t everySteps,
                             const std::function<void(std::size_t, std::size_t)>& progress)
{
  if (everySteps == 0) throw std::invalid_argument("smoother: the causal optimum needs a step interval above 0");
  validate(input);
  const auto start = std::chrono::steady_clock::now();
  CausalOptimum causal;
  causal.everySteps = everySteps;
  const std::size_t last = input.initialPoses.size() - 1;
  for (std::size_t k = everySteps; k < last; k += everySteps) causal.steps.push_back(k);
  causal.steps.push_back(last);
  SmootherOptions prefixOptions = options;
  prefixOptions.recoverCovariances = false;
  for (std::size_t i = 0; i < causal.steps.size(); ++i)
  {
    const SmootherResult result = smoothRun(prefixOf(input, causal.steps[i]), prefixOptions);
    causal.poses.push_back(result.poses.back());
    causal.converged += result.summary.converged;
    if (progress) progress(i + 1, causal.steps.size());
  }
  causal.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return causal;
}

}  // namespace sonarslam::smooth
