#include <sonarslam/core/atomic_file.h>
#include <sonarslam/slam/output_files.h>

#include <nlohmann/json.hpp>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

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

std::vector<LandmarkRecord> readMapJson(const std::string& path)
{
  using nlohmann::json;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the map file");
  json document;
  try
  {
    document = json::parse(in);
  }
  catch (const json::exception& e)  // parse_error, and out_of_range for a number beyond a double
  {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  if (!document.is_object() || !document.contains("landmarks") || !document["landmarks"].is_array())
    throw std::runtime_error(path + ": expected an object with a 'landmarks' array");
  std::vector<LandmarkRecord> map;
  std::set<int> ids;
  const json& entries = document["landmarks"];
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    const json& entry = entries[i];
    const auto fail = [&](const std::string& problem) {
      throw std::runtime_error(path + ": landmarks[" + std::to_string(i) + "]: " + problem);
    };
    const auto field = [&](const std::string& key) -> const json& {
      if (!entry.is_object()) fail("not an object");
      if (!entry.contains(key)) fail("missing field '" + key + "'");
      return entry.at(key);
    };
    const auto number = [&](const json& v, const std::string& what) {
      if (!v.is_number()) fail("'" + what + "' is not a number");
      const double x = v.get<double>();
      if (!std::isfinite(x)) fail("'" + what + "' is not finite");
      return x;
    };
    const auto pair = [&](const json& v, const std::string& what) {
      if (!v.is_array() || v.size() != 2) fail("'" + what + "' is not an array of 2 numbers");
      return Eigen::Vector2d(number(v[0], what + "[0]"), number(v[1], what + "[1]"));
    };
    LandmarkRecord l;
    const json& id = field("id");
    if (!id.is_number_integer()) fail("'id' is not an integer");
    l.id = id.get<int>();
    if (!ids.insert(l.id).second) fail("duplicate id " + std::to_string(l.id));
    const json& type = field("type");
    if (type != "point" && type != "line") fail("'type' is neither \"point\" nor \"line\"");
    l.type = type == "point" ? LandmarkType::Point : LandmarkType::Line;
    l.params = pair(field("params"), "params");
    const json& covariance = field("covariance");
    if (!covariance.is_array() || covariance.size() != 2) fail("'covariance' is not 2x2");
    l.covariance.row(0) = pair(covariance[0], "covariance[0]").transpose();
    l.covariance.row(1) = pair(covariance[1], "covariance[1]").transpose();
    if (l.type == LandmarkType::Line)
    {
      const json& extent = field("extent");
      if (!extent.is_array() || extent.size() != 2) fail("'extent' is not two points");
      l.extent = Segment{pair(extent[0], "extent[0]"), pair(extent[1], "extent[1]")};
    }
    if (entry.contains("observations"))
    {
      const json& observations = entry.at("observations");
      if (!observations.is_number_integer() || observations.get<long long>() < 0)
        fail("'observations' is not a non-negative integer");
      l.observations = observations.get<int>();
    }
    map.push_back(l);
  }
  return map;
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
