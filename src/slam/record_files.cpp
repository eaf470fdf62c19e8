#include <sonarslam/eval/consistency.h>
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/slam/record_files.h>

#include <cmath>
#include <sstream>

namespace sonarslam::slam
{
RecordFiles::RecordFiles(const std::string& dir, const std::vector<Pose2>& truth, RecordMemory* keep)
    : ekfTum_(dir + "ekf.tum", true),
      outputTum_(dir + "output.tum"),
      covariance_(dir + "ekf_covariance.csv"),
      associations_(dir + "associations.csv"),
      innovations_(dir + "innovations.csv"),
      merges_(dir + "merges.csv"),
      readings_(dir + "readings.csv"),
      dir_(dir),
      truth_(truth),
      keep_(keep)
{
  covariance_.line(results::poseCovarianceHeader());
  associations_.line(results::associationsHeader());
  innovations_.line(results::innovationsHeader());
  merges_.line(results::mergesHeader());
  readings_.line(results::readingsHeader());
}

void RecordFiles::record(const results::PoseEstimate& pose, const StepReport& report)
{
  if (!started_ && !truth_.empty())  // decided at the first record: truth may arrive with it
  {
    nees_.emplace(dir_ + "nees.csv");
    nees_->line("step,time,nees\n");
  }
  started_ = true;
  ekfTum_.line(results::tumLine({pose.time, pose.pose}));
  outputTum_.line(results::tumLine({pose.time, report.output.pose}));
  covariance_.line(results::poseCovarianceRow({pose.step, pose.time, pose.covariance}));
  for (const auto& a : report.associations) associations_.line(results::associationRow(a));
  for (const auto& i : report.innovations)
  {
    innovations_.line(results::innovationRow(i));
    for (int k = 0; k < i.components; ++k)
      insideAlone_[index(i.type)] += std::abs(i.innovation[k]) <= i.bound2SigmaAlone[k];
    components_[index(i.type)] += std::size_t(i.components);
    // A raw reading (1 component) is only used inside the 1-dof individual gate, at most
    // 1.96 sigma with the default 95 %: inside 2 sigma by construction, so it is counted
    // apart and left out of the fraction.
    if (i.components == 1)
    {
      ++readingRows_;
      const double z = i.bound2Sigma[0] > 0 ? 2.0 * i.innovation[0] / i.bound2Sigma[0] : 0.0;
      readingZ2_[index(i.type)] += z * z;
      const double alone = i.bound2SigmaAlone[0] > 0 ? 2.0 * i.innovation[0] / i.bound2SigmaAlone[0] : 0.0;
      readingZ2Alone_[index(i.type)] += alone * alone;
      ++readingCount_[index(i.type)];
      continue;
    }
    for (int k = 0; k < i.components; ++k)
      innovationsInside_ += std::abs(i.innovation[k]) <= i.bound2Sigma[k];
    innovationComponents_ += std::size_t(i.components);
  }
  for (const auto& m : report.merges) merges_.line(results::mergeRow(m));
  for (const auto& r : report.readings) readings_.line(results::readingRow(r));
  associationRows_ += report.associations.size();
  innovationRows_ += report.innovations.size();
  if (nees_)
  {
    const std::size_t k = ekf_.size();
    neesValues_.push_back(eval::poseNees(pose.pose, pose.covariance, truth_.at(k)));
    std::ostringstream row;
    row.precision(17);
    row << (k < stepIndices_.size() ? stepIndices_[k] : k) << ',' << pose.time << ','
        << neesValues_.back() << '\n';
    nees_->line(row.str());
  }
  ekf_.push_back(pose.pose);
  output_.push_back(report.output.pose);
  outputResets_ += report.output.reset;
  if (keep_) keep_->record(pose, report);
}

void RecordFiles::recordFinalMerges(const std::vector<results::LandmarkMerge>& merges)
{
  for (const auto& m : merges) merges_.line(results::mergeRow(m));
  if (keep_) keep_->recordFinalMerges(merges);
}

void RecordFiles::commit()
{
  for (results::RowFile* file :
       {&ekfTum_, &outputTum_, &covariance_, &associations_, &innovations_, &merges_, &readings_})
    file->commit();
  if (nees_) nees_->commit();
}

double RecordFiles::innovationsWithin() const
{
  return innovationComponents_ ? double(innovationsInside_) / double(innovationComponents_) : 0.0;
}

double RecordFiles::withinAlone(results::LandmarkType type) const
{
  const std::size_t k = index(type);
  return components_[k] ? double(insideAlone_[k]) / double(components_[k]) : 0.0;
}

double RecordFiles::readingRmsNormalised(results::LandmarkType type) const
{
  const std::size_t k = index(type);
  return readingCount_[k] ? std::sqrt(readingZ2_[k] / double(readingCount_[k])) : 0.0;
}

double RecordFiles::readingRmsAlone(results::LandmarkType type) const
{
  const std::size_t k = index(type);
  return readingCount_[k] ? std::sqrt(readingZ2Alone_[k] / double(readingCount_[k])) : 0.0;
}

}  // namespace sonarslam::slam
