#pragma once
/// The whole pipeline on one rawlog, in one call: what `sonarslam run` does, as a library.

#include <sonarslam/results/metrics.h>

#include <cstddef>
#include <stdexcept>
#include <string>

namespace sonarslam::pipeline
{
/// Bad input (a rawlog, a configuration, a result file): the message names the stage, the
/// file, the entry and the problem ("slam: poles.rawlog: entry 84 is truncated or corrupt").
struct InputError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// One run of the pipeline.
struct RunRequest
{
  std::string rawlogPath;
  std::string configPath;        ///< empty: built-in defaults (config/default.ini)
  std::string outDir;            ///< every output file of `sonarslam run` goes here
  bool mrptBaseline = false;     ///< also run MRPT's stock EKF peer
  bool allowTruncated = false;
  bool quiet = false;            ///< no progress bar, no summary on stdout (batch workers)
};

/// What a run did.
struct RunSummary
{
  std::size_t steps = 0;
  double seconds = 0;        ///< Wall time of the whole run.
  results::Metrics metrics;  ///< The contents of outDir/metrics.json.
};

/// Runs detect, slam, smooth and report on one rawlog, reading it once and passing results in
/// memory; safe to call concurrently from several threads on different requests. Throws
/// pipeline::InputError (a std::runtime_error; message names file/entry/problem) for bad input.
RunSummary run(const RunRequest& request);

/// The table `sonarslam run` prints after a run: final pose errors, ATE and RPE per estimate,
/// map size, innovation consistency and time per step (and a hint when nothing was mapped).
std::string summaryText(const results::Metrics& metrics);

/// The causal optimum's lines of a summary (metrics.json's `causal_optimum`, [smoother]
/// causal_every_steps): the ATE over its sampled steps of the EKF, the causal optimum and the
/// smoother, and the EKF's ratio to each; empty without it or without truth.
std::string causalOptimumText(const results::Metrics& metrics);

/// The line of a summary that measures the EKF's and the offline optimum's errors in the EKF's
/// own pose covariance (metrics.json's nees.in_ekf_covariance, with truth and
/// ekf_covariance.csv; and the causal optimum's, when it was solved): an EKF whose NEES is high
/// where the optimum's is as high was put off by the run's data, not by its own overconfidence.
/// Empty without those figures.
std::string optimumNeesText(const results::Metrics& metrics);

}  // namespace sonarslam::pipeline
