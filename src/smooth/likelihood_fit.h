#pragma once
// Private to the smooth stage (Ceres headers stay out of the public ones): the minimisation the
// calibrations share (odometry_calibration.cpp, residual_calibration.cpp).

#include <sonarslam/smooth/odometry_calibration.h>

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/manifold.h>

#include <cmath>
#include <string>
#include <vector>

namespace sonarslam::smooth::detail
{
/// Minimises `function` (a negative log-likelihood of `count` parameters; the problem owns it)
/// from `parameters`, the entries listed in `held` kept as given. The function is a sum over
/// thousands of terms (-1e5 and below on a long log): Ceres's default relative tolerances stop
/// far from the optimum, so they are tight. Throws CalibrationError naming `what` when the
/// solve gives nothing usable.
inline void minimiseNegativeLogLikelihood(ceres::FirstOrderFunction* function, double* parameters,
                                          int count, const std::vector<int>& held,
                                          const std::string& what)
{
  ceres::GradientProblem problem =
      held.empty() ? ceres::GradientProblem(function)
                   : ceres::GradientProblem(function, new ceres::SubsetManifold(count, held));
  ceres::GradientProblemSolver::Options options;
  options.max_num_iterations = 5000;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, parameters, &summary);
  if (!summary.IsSolutionUsable() || !std::isfinite(summary.final_cost))
    throw CalibrationError("the " + what + " fit did not converge: " + summary.message);
}

}  // namespace sonarslam::smooth::detail
