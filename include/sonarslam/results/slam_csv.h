#pragma once
/// The row files of an EKF-SLAM run (one codec each):
///
///  associations.csv:   step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised
///  innovations.csv:    step,time,landmark_id,type,nu0,nu1,bound0,bound1   (2-sigma bounds)
///  ekf_covariance.csv: step,time,pxx,pxy,pxt,pyy,pyt,ptt                 (robot pose)
///  merges.csv:         step,time,absorbed_id,into_id              (duplicate landmarks merged)
///
/// Numbers with 17 significant digits. The *Header() and *Row() functions give the text of a
/// file's lines, so that a run can stream its rows to a RowFile as they come; write*() writes
/// a whole file atomically. Readers throw FormatError naming the file, line and column.

#include <sonarslam/results/records.h>

#include <map>
#include <string>
#include <vector>

namespace sonarslam::results
{
std::string associationsHeader();
std::string associationRow(const Association& row);
void writeAssociationsCsv(const std::string& path, const std::vector<Association>& rows);
/// Rejects a wrong header, a field count other than 10, a malformed number, an unknown type,
/// a negative line rho or a covariance that is not symmetric positive definite.
std::vector<Association> readAssociationsCsv(const std::string& path);

/// The row as readAssociationsCsv reads it back: the file holds the covariance's upper
/// triangle, so the lower one becomes its mirror (the numbers themselves read back exactly).
Association asWrittenToCsv(const Association& row);

std::string innovationsHeader();
std::string innovationRow(const Innovation& row);
void writeInnovationsCsv(const std::string& path, const std::vector<Innovation>& rows);

/// The rows of innovations.csv, and the lines whose innovation or bound is NaN or infinite (a
/// filter fault worth showing, e.g. a negative innovation variance); those rows are set aside.
struct InnovationLog
{
  std::vector<Innovation> rows;
  std::vector<std::size_t> nonFiniteLines;
};
/// Rejects a missing column, text that is not a number, a negative bound or an unknown type.
InnovationLog readInnovationsCsv(const std::string& path);
/// What readInnovationsCsv gives for the file writeInnovationsCsv writes of `rows`.
InnovationLog innovationLog(const std::vector<Innovation>& rows);

std::string mergesHeader();
std::string mergeRow(const LandmarkMerge& row);
/// Rejects a wrong header, a malformed number, a landmark merged into itself or a merge that
/// is not in step order.
std::vector<LandmarkMerge> readMergesCsv(const std::string& path);
/// Relabels the associations of every absorbed landmark with the landmark it ended in
/// (following chains: a merged into b, later b into c, gives c).
void applyMerges(std::vector<Association>& associations, const std::vector<LandmarkMerge>& merges);
/// The landmark `id` ended in after `merges` (itself if it was never absorbed); throws
/// FormatError when the merges form a cycle.
int mergeSurvivor(int id, const std::vector<LandmarkMerge>& merges);
/// Relabels each row's `landmarkId` with the landmark it ended in (mergeSurvivor, once per
/// id): applyMerges for associations.csv and readings.csv rows.
template <typename Row>
void relabelMerged(std::vector<Row>& rows, const std::vector<LandmarkMerge>& merges)
{
  std::map<int, int> survivors;
  for (auto& row : rows)
  {
    auto [at, isNew] = survivors.emplace(row.landmarkId, 0);
    if (isNew) at->second = mergeSurvivor(row.landmarkId, merges);
    row.landmarkId = at->second;
  }
}

std::string poseCovarianceHeader();
std::string poseCovarianceRow(const PoseCovariance& row);
/// The row as readPoseCovarianceCsv reads it back (the upper triangle mirrored).
PoseCovariance asWrittenToCsv(const PoseCovariance& row);
void writePoseCovarianceCsv(const std::string& path, const std::vector<PoseCovariance>& rows);
/// Rejects a missing column, a non-number or a negative variance on the diagonal.
std::vector<PoseCovariance> readPoseCovarianceCsv(const std::string& path);

}  // namespace sonarslam::results
