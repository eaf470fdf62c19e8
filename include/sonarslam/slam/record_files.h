#pragma once
/// A run's records streamed to their files as the filter produces them (`sonarslam slam`).

#include <sonarslam/results/row_file.h>
#include <sonarslam/slam/slam_run.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::slam
{
/// The filter's records as they come: rows to ekf.tum (flushed line by line, for a follower),
/// output.tum (the navigation output pose, StepReport::output), ekf_covariance.csv,
/// associations.csv, innovations.csv, merges.csv, readings.csv and, with truth, nees.csv, each a temporary
/// file renamed at commit() (destroyed without commit(), it leaves no file). Keeps only what
/// the run's figures need: the EKF and output poses (for ATE and RPE), the output's resets, the
/// NEES per step and the innovation counts; with `keep`, also hands every record on to it.
class RecordFiles : public RecordSink
{
 public:
  /// `dir` ends with '/'; `truth` is every step's true pose (empty at the first record: no
  /// truth, no nees.csv) and must outlive this object. It may grow as steps arrive (a followed
  /// rawlog), as long as it holds the k-th step's pose when the k-th record comes.
  RecordFiles(const std::string& dir, const std::vector<Pose2>& truth, RecordMemory* keep);

  void record(const results::PoseEstimate& pose, const StepReport& report) override;
  void recordFinalMerges(const std::vector<results::LandmarkMerge>& merges) override;

  /// The step index nees.csv names for the k-th record (the rawlog's step numbering).
  void setStepIndices(std::vector<std::size_t> indices) { stepIndices_ = std::move(indices); }
  /// The same for the next step only (steps that arrive one at a time).
  void addStepIndex(std::size_t index) { stepIndices_.push_back(index); }

  /// Renames every file onto its target.
  void commit();

  const std::vector<Pose2>& ekf() const { return ekf_; }
  const std::vector<Pose2>& output() const { return output_; }
  /// Steps at which the output pose jumped onto the EKF's (OutputPoseStep::reset).
  std::size_t outputResets() const { return outputResets_; }
  const std::vector<double>& nees() const { return neesValues_; }
  std::size_t associationRows() const { return associationRows_; }
  std::size_t innovationRows() const { return innovationRows_; }
  /// The rows of raw-reading updates (1 component) among them.
  std::size_t readingRows() const { return readingRows_; }
  /// As eval::fractionWithinBounds: the fraction of the features' innovation components inside
  /// their bound (readings, gated inside it, are left out).
  double innovationsWithin() const;
  /// The root mean square of the raw readings' normalised innovations (innovation / sigma) of
  /// one landmark type, 0 with none. Each reading passed a 1-dof gate of 1.96 sigma (the
  /// default 95 %), so for a consistent filter this is that truncated normal's, 0.87; far below
  /// it, the readings' predicted sigma is too large and they carry less than they could.
  double readingRmsNormalised(results::LandmarkType type) const;
  /// The same with each reading's own sigma (Innovation::bound2SigmaAlone: without the count
  /// of the landmark's recent readings). A reading gated on its own variance at probability p
  /// gives a consistent filter eval::truncatedNormalRms(p) here (0.871 at 0.95, 0.962 at 0.99);
  /// below it, the readings' own sigma is too large, above it too small.
  double readingRmsAlone(results::LandmarkType type) const;
  std::size_t readingRows(results::LandmarkType type) const { return readingCount_[index(type)]; }
  /// The fraction of one landmark type's innovation components, the features' and the
  /// readings', inside their bounds alone (Innovation::bound2SigmaAlone); 0 with none. About
  /// 0.95 for a consistent filter.
  double withinAlone(results::LandmarkType type) const;
  std::size_t components(results::LandmarkType type) const { return components_[index(type)]; }

 private:
  results::RowFile ekfTum_, outputTum_, covariance_, associations_, innovations_, merges_, readings_;
  std::string dir_;
  std::optional<results::RowFile> nees_;
  bool started_ = false;  ///< The first record came (and nees.csv was opened if there is truth).
  const std::vector<Pose2>& truth_;
  RecordMemory* keep_;
  std::vector<std::size_t> stepIndices_;
  std::vector<Pose2> ekf_, output_;
  std::size_t outputResets_ = 0;
  std::vector<double> neesValues_;
  std::size_t associationRows_ = 0, innovationRows_ = 0, innovationsInside_ = 0;
  std::size_t innovationComponents_ = 0;  ///< Components of the feature rows (2 each).
  std::size_t readingRows_ = 0;
  static std::size_t index(results::LandmarkType type) { return type == results::LandmarkType::Point ? 0 : 1; }
  double readingZ2_[2] = {0.0, 0.0};  ///< Sum of (innovation / sigma)^2, points and lines.
  double readingZ2Alone_[2] = {0.0, 0.0};  ///< The same with the sigma alone.
  std::size_t readingCount_[2] = {0, 0};
  std::size_t components_[2] = {0, 0}, insideAlone_[2] = {0, 0};  ///< Features' and readings'.
};

}  // namespace sonarslam::slam
