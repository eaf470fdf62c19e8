#include <sonarslam/core/atomic_file.h>
#include <sonarslam/results/map_json.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

namespace sonarslam::results
{
namespace
{
using nlohmann::json;

/// Reads one landmark entry; every error names the file and the entry.
class EntryReader
{
 public:
  EntryReader(const std::string& path, std::size_t index, const json& entry)
      : path_(path), index_(index), entry_(entry)
  {
  }

  [[noreturn]] void fail(const std::string& problem) const
  {
    throw FormatError(path_ + ": landmarks[" + std::to_string(index_) + "]: " + problem);
  }

  const json& field(const std::string& key) const
  {
    if (!entry_.contains(key)) fail("missing field '" + key + "'");
    return entry_.at(key);
  }

  double number(const json& value, const std::string& what) const
  {
    if (!value.is_number()) fail("'" + what + "' is not a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail("'" + what + "' is not finite");
    return x;
  }

  Eigen::Vector2d pair(const json& value, const std::string& what) const
  {
    if (!value.is_array() || value.size() != 2) fail("'" + what + "' is not an array of 2 numbers");
    return {number(value[0], what + "[0]"), number(value[1], what + "[1]")};
  }

  Landmark read() const
  {
    if (!entry_.is_object()) fail("not an object");
    Landmark landmark;
    const json& id = field("id");
    if (!id.is_number_integer()) fail("'id' is not an integer");
    landmark.id = id.get<int>();
    const json& type = field("type");
    if (!type.is_string()) fail("'type' is not a string");
    try
    {
      landmark.type = parseLandmarkType(type.get<std::string>());
    }
    catch (const std::invalid_argument& e)
    {
      fail(e.what());
    }
    landmark.params = pair(field("params"), "params");
    const json& covariance = field("covariance");
    if (!covariance.is_array() || covariance.size() != 2) fail("'covariance' is not 2x2");
    landmark.covariance.row(0) = pair(covariance[0], "covariance[0]").transpose();
    landmark.covariance.row(1) = pair(covariance[1], "covariance[1]").transpose();
    if (landmark.type == LandmarkType::Line && entry_.contains("extent"))
    {
      const json& extent = entry_.at("extent");
      if (!extent.is_array() || extent.size() != 2) fail("'extent' is not two points");
      const Eigen::Vector2d a = pair(extent[0], "extent[0]"), b = pair(extent[1], "extent[1]");
      landmark.extent = std::array<Point2, 2>{Point2{a[0], a[1]}, Point2{b[0], b[1]}};
    }
    if (entry_.contains("observations"))
    {
      const json& observations = entry_.at("observations");
      if (!observations.is_number_integer() || observations.get<long long>() < 0)
        fail("'observations' is not a non-negative integer");
      landmark.observations = observations.get<int>();
    }
    // Lines may carry the side they were seen from; maps without it take either side.
    if (entry_.contains("facing"))
    {
      if (landmark.type != LandmarkType::Line) fail("'facing' on a point (only lines have one)");
      const Eigen::Vector2d facing = pair(entry_.at("facing"), "facing");
      if (!(std::abs(facing.norm() - 1.0) < 1e-3)) fail("'facing' is not a unit vector");
      landmark.facing = Point2{facing.x(), facing.y()};  // as written: a reader gives back what was saved
    }
    // Points may carry a radius (cylinder landmarks); maps without one have radius 0.
    if (entry_.contains("radius"))
    {
      if (landmark.type != LandmarkType::Point) fail("'radius' on a line (only points have one)");
      landmark.radius = number(entry_.at("radius"), "radius");
      if (landmark.radius < 0) fail("'radius' is negative");
    }
    return landmark;
  }

 private:
  const std::string& path_;
  std::size_t index_;
  const json& entry_;
};

/// Why a document without "version" is not a map written by sonarslam before versions
/// existed (exactly {"landmarks": [...]}, every entry with exactly id, type, params,
/// covariance, observations and, for some lines, extent); empty when it is one.
std::string notAnUnversionedMap(const json& document)
{
  if (document.size() != 1 || !document.contains("landmarks"))
    return "it has keys other than 'landmarks'";
  const json& entries = document["landmarks"];
  if (!entries.is_array()) return "'landmarks' is not an array";
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    const json& entry = entries[i];
    const std::string where = "landmarks[" + std::to_string(i) + "]";
    if (!entry.is_object()) return where + " is not an object";
    for (const char* key : {"id", "type", "params", "covariance", "observations"})
      if (!entry.contains(key)) return where + " has no '" + key + "'";
    const bool line = entry["type"] == "line";
    for (const auto& item : entry.items())
      if (item.key() != "id" && item.key() != "type" && item.key() != "params" &&
          item.key() != "covariance" && item.key() != "observations" &&
          !(line && item.key() == "extent"))
        return where + " has a field '" + item.key() + "' sonarslam never wrote";
  }
  return "";
}

/// Checks the format and version fields; a document without them is accepted only when it is
/// a map an earlier sonarslam wrote (same layout and map frame as version 1).
void checkVersion(const std::string& path, const json& document)
{
  if (!document.contains("version"))
  {
    const std::string why = notAnUnversionedMap(document);
    if (why.empty()) return;
    throw FormatError(path + ": no 'version' field: not a sonarslam map.json (one starts {\"format\": \"" +
                      std::string(kMapFormat) + "\", \"version\": " + std::to_string(kMapVersion) +
                      "}), nor a map written before versions existed (" + why + ")");
  }
  const json& version = document["version"];
  if (!version.is_number_integer())
    throw FormatError(path + ": 'version' is " + version.dump() + ", not an integer");
  if (version.get<long long>() != kMapVersion)
    throw FormatError(path + ": map version " + version.dump() + " is not supported (this sonarslam reads version " +
                      std::to_string(kMapVersion) + ")");
  if (!document.contains("format") || document["format"] != kMapFormat)
    throw FormatError(path + ": 'format' is " +
                      (document.contains("format") ? document["format"].dump() : std::string("missing")) +
                      ", not \"" + kMapFormat + "\"");
}
}  // namespace

std::vector<Landmark> readMapJson(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot open the map file");
  json document;
  try
  {
    document = json::parse(in);
  }
  catch (const json::exception& e)  // parse_error, and out_of_range for a number too large for a double
  {
    throw FormatError(path + ": not valid JSON: " + e.what());
  }
  if (!document.is_object()) throw FormatError(path + ": expected a JSON object (a map.json)");
  checkVersion(path, document);
  if (!document.contains("landmarks") || !document["landmarks"].is_array())
    throw FormatError(path + ": expected an object with a 'landmarks' array");
  std::vector<Landmark> landmarks;
  std::set<int> ids;
  const json& entries = document["landmarks"];
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    const EntryReader reader(path, i, entries[i]);
    landmarks.push_back(reader.read());
    if (!ids.insert(landmarks.back().id).second)
      reader.fail("duplicate id " + std::to_string(landmarks.back().id));
  }
  return landmarks;
}

void writeMapJson(const std::string& path, const std::vector<Landmark>& landmarks)
{
  json entries = json::array();
  for (const auto& landmark : landmarks)
  {
    const Eigen::Matrix2d& c = landmark.covariance;
    json entry = {{"id", landmark.id},
                  {"type", toString(landmark.type)},
                  {"params", {landmark.params[0], landmark.params[1]}},
                  {"covariance", {{c(0, 0), c(0, 1)}, {c(1, 0), c(1, 1)}}}};
    if (landmark.type == LandmarkType::Line && landmark.extent)
    {
      const auto& [a, b] = *landmark.extent;
      entry["extent"] = {{a.x, a.y}, {b.x, b.y}};
    }
    if (landmark.type == LandmarkType::Line && landmark.facing)
      entry["facing"] = {landmark.facing->x, landmark.facing->y};
    entry["observations"] = landmark.observations;
    if (landmark.type == LandmarkType::Point) entry["radius"] = landmark.radius;
    entries.push_back(std::move(entry));
  }
  // Format and version first, for a reader looking at the file's head.
  nlohmann::ordered_json document;
  document["format"] = kMapFormat;
  document["version"] = kMapVersion;
  document["landmarks"] = std::move(entries);
  writeTextFileAtomically(path, document.dump(1) + "\n");
}

}  // namespace sonarslam::results
