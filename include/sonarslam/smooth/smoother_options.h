#pragma once
/// The options of the Ceres smoother (INI section `[smoother]`).

#include <mrpt/config/CLoadableOptions.h>

#include <string>

namespace sonarslam::smooth
{
/// How the smoother builds and solves its least-squares problem. Defaults equal the
/// `[smoother]` block of config/default.ini; loading rejects unknown keys and values out of
/// range (sonarslam::ConfigError).
struct SmootherOptions : public mrpt::config::CLoadableOptions
{
  /// Robust loss on the whitened observation residuals: "none", "huber" or "cauchy". The
  /// odometry factors are never robustified: odometry has no association errors.
  std::string loss = "huber";
  /// Where the loss leaves the quadratic, in whitened units (standard deviations).
  double lossScale = 2.0;
  int maxIterations = 100;
  double functionTolerance = 1e-8;
  double gradientTolerance = 1e-10;
  double parameterTolerance = 1e-8;
  /// "sparse_normal_cholesky", "sparse_schur", "dense_schur", "dense_qr" or "iterative_schur".
  /// The dense ones factor a matrix of (3 x poses)^2 entries: only for short runs.
  std::string linearSolver = "sparse_normal_cholesky";
  int threads = 1;
  /// Also recover the 2x2 covariance of every landmark (the final pose's is always recovered).
  bool landmarkCovariance = true;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::smooth
