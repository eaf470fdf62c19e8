#pragma once
/// Private to the batch stage: the summary statistics, number formatting, batch.md/batch.html
/// and the figures.

#include <sonarslam/batch/aggregate.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::batch
{
/// The median of `values` (none for an empty list).
std::optional<double> median(std::vector<double> values);

/// A metric value with its column's decimals; empty text without a value.
std::string formatMetric(const std::optional<double>& value, const std::string& column);

/// Statistics of one metric column over the jobs that have a value (ok and skipped ones).
struct MetricSummary
{
  std::string column;
  std::size_t count = 0;
  std::optional<double> median, mean, min, max;
};

/// One summary per metric column, in column order.
std::vector<MetricSummary> summarise(const std::vector<JobRow>& rows);

/// One drawn or omitted figure of the batch report.
struct BatchFigure
{
  std::string file, title, caption;
  std::string omittedBecause;  ///< Non-empty when the figure was not drawn.
};

/// Draws the figures (per-log ATE, EKF against the smoother, the configurations compared) into
/// `outDir` and says what each shows or why it was left out.
std::vector<BatchFigure> drawBatchFigures(const Aggregate& aggregate, const std::string& outDir);

/// Writes batch.md and batch.html (and the figures) into `outDir`.
void writeBatchDocument(const Aggregate& aggregate, const std::string& outDir);

}  // namespace sonarslam::batch
