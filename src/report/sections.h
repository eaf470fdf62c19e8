#pragma once
/// The sections of the report, one function each; buildDocument puts them in order.

#include <sonarslam/report/figure.h>
#include <sonarslam/report/report_document.h>
#include <sonarslam/report/result_folder.h>

#include <string>
#include <vector>

namespace sonarslam::report
{
/// How metrics.json names an estimator ("ekf") -> how the report names it ("EKF-SLAM").
std::string estimatorLabel(const std::string& key);

/// Which result files were found and what their absence leaves out.
Section inputsSection(const ResultFolder& folder, const std::string& worldStatus);
/// The paper's Table I for this run: final |x|, |y|, |theta| per estimator, and the paper's own.
Section finalPoseErrorSection(const ResultFolder& folder);
/// ATE RMSE and RPE per metre per estimator.
Section trajectoryAccuracySection(const ResultFolder& folder);
/// The EKF's trajectory and map against the smoother's (works without ground truth).
Section comparisonSection(const ResultFolder& folder);
/// Says which updates of innovations.csv had non-finite values and were set aside.
std::string nonFiniteNote(const results::InnovationLog& log);
/// Innovations inside their 2-sigma bounds, NEES.
Section consistencySection(const ResultFolder& folder);
/// Landmark counts, associations, smoother statistics and timing.
Section mapAndSolverSection(const ResultFolder& folder);
/// detection.json: point and line feature figures.
Section detectionSection(const ResultFolder& folder);
/// Every figure with its caption, or a note saying why it was left out.
Section figuresSection(const std::vector<FigureOutcome>& figures);
/// What scene.3Dscene holds and how to open it.
Section sceneSection(const std::vector<std::string>& sceneObjects);
/// Every value of metrics.json (so nothing it holds goes unshown) and the run's configuration.
Section appendixSection(const ResultFolder& folder);

}  // namespace sonarslam::report
