#include <sonarslam/core/atomic_file.h>
#include <sonarslam/slam/output_files.h>

#include <nlohmann/json.hpp>
#include <iomanip>
#include <sstream>

namespace sonarslam::slam
{
namespace
{
std::ostringstream csv(const std::string& header)
{
  std::ostringstream out;
  out << std::setprecision(17) << header << '\n';
  return out;
}
}  // namespace

void writeMapJson(const std::string& path, const std::vector<LandmarkRecord>& landmarks)
{
  nlohmann::json list = nlohmann::json::array();
  for (const auto& l : landmarks)
  {
    nlohmann::json entry{{"id", l.id},
                         {"type", toString(l.type)},
                         {"params", {l.params.x(), l.params.y()}},
                         {"covariance",
                          {{l.covariance(0, 0), l.covariance(0, 1)}, {l.covariance(1, 0), l.covariance(1, 1)}}},
                         {"observations", l.observations}};
    if (l.extent)
      entry["extent"] = {{l.extent->a.x(), l.extent->a.y()}, {l.extent->b.x(), l.extent->b.y()}};
    list.push_back(entry);
  }
  writeTextFileAtomically(path, nlohmann::json{{"landmarks", list}}.dump(1) + "\n");
}

void writeAssociationsCsv(const std::string& path, const std::vector<AssociationRecord>& rows)
{
  auto out = csv("step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised");
  for (const auto& r : rows)
    out << r.step << ',' << r.time << ',' << r.landmarkId << ',' << toString(r.type) << ',' << r.z.x()
        << ',' << r.z.y() << ',' << r.covariance(0, 0) << ',' << r.covariance(0, 1) << ','
        << r.covariance(1, 1) << ',' << (r.initialised ? 1 : 0) << '\n';
  writeTextFileAtomically(path, out.str());
}

void writeInnovationsCsv(const std::string& path, const std::vector<InnovationRecord>& rows)
{
  auto out = csv("step,time,landmark_id,type,nu0,nu1,bound0,bound1");
  for (const auto& r : rows)
    out << r.step << ',' << r.time << ',' << r.landmarkId << ',' << toString(r.type) << ','
        << r.innovation.x() << ',' << r.innovation.y() << ',' << r.bound2Sigma.x() << ','
        << r.bound2Sigma.y() << '\n';
  writeTextFileAtomically(path, out.str());
}

void writePoseCovarianceCsv(const std::string& path, const std::vector<PoseRecord>& trajectory)
{
  auto out = csv("step,time,pxx,pxy,pxt,pyy,pyt,ptt");
  for (const auto& p : trajectory)
  {
    const auto& c = p.covariance;
    out << p.step << ',' << p.time << ',' << c(0, 0) << ',' << c(0, 1) << ',' << c(0, 2) << ','
        << c(1, 1) << ',' << c(1, 2) << ',' << c(2, 2) << '\n';
  }
  writeTextFileAtomically(path, out.str());
}

}  // namespace sonarslam::slam
