#pragma once
/// The files a SLAM run writes (formats shared with the smoother and the report; keep them).
///
///  map.json:           {"landmarks":[{"id","type","params","covariance","extent"(lines),"observations"}]}
///  associations.csv:   step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised
///  innovations.csv:    step,time,landmark_id,type,nu0,nu1,bound0,bound1   (2-sigma bounds)
///  ekf_covariance.csv: step,time,pxx,pxy,pxt,pyy,pyt,ptt                 (robot pose)
/// Every file is written atomically; failures throw std::runtime_error naming the file.

#include <sonarslam/slam/slam_records.h>

#include <string>
#include <vector>

namespace sonarslam::slam
{
void writeMapJson(const std::string& path, const std::vector<LandmarkRecord>& landmarks);
/// Reads a map.json written by writeMapJson (or the smoother). Throws std::runtime_error naming
/// the file and the landmark entry: a missing file, malformed JSON, no "landmarks" list, a
/// missing or mistyped field, an unknown type, a non-finite number, a duplicate id.
std::vector<LandmarkRecord> readMapJson(const std::string& path);
void writeAssociationsCsv(const std::string& path, const std::vector<AssociationRecord>& rows);
void writeInnovationsCsv(const std::string& path, const std::vector<InnovationRecord>& rows);
void writePoseCovarianceCsv(const std::string& path, const std::vector<PoseRecord>& trajectory);

}  // namespace sonarslam::slam
