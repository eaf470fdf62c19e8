#include <sonarslam/report/input_error.h>
#include <sonarslam/report/map_json.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace sonarslam::report
{
namespace
{
using nlohmann::json;

/// Reads the landmark entries of one file; `where` says which file and entry for messages.
class LandmarkParser
{
 public:
  explicit LandmarkParser(std::string path) : path_(std::move(path)) {}

  MapLandmark parse(const json& entry, std::size_t index)
  {
    where_ = path_ + ": landmarks[" + std::to_string(index) + "]";
    if (!entry.is_object()) fail("is not an object");
    MapLandmark landmark;
    landmark.id = integer(field(entry, "id"), "id");
    const json& type = field(entry, "type");
    if (type == "point")
      landmark.type = MapLandmark::Type::Point;
    else if (type == "line")
      landmark.type = MapLandmark::Type::Line;
    else
      fail("\"type\" must be \"point\" or \"line\"");
    landmark.params = pair(field(entry, "params"), "params");
    const json& covariance = field(entry, "covariance");
    if (!covariance.is_array() || covariance.size() != 2) fail("\"covariance\" must be 2x2");
    landmark.covariance = {pair(covariance[0], "covariance"), pair(covariance[1], "covariance")};
    if (landmark.type == MapLandmark::Type::Line && entry.contains("extent"))
    {
      const json& extent = entry["extent"];
      if (!extent.is_array() || extent.size() != 2) fail("\"extent\" must be two points");
      const auto a = pair(extent[0], "extent"), b = pair(extent[1], "extent");
      landmark.extent = std::array<Point2, 2>{Point2(a[0], a[1]), Point2(b[0], b[1])};
    }
    if (entry.contains("observations"))
      landmark.observations = integer(entry["observations"], "observations");
    return landmark;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const
  {
    throw ReportInputError(where_ + ": " + problem);
  }

  const json& field(const json& entry, const char* name) const
  {
    if (!entry.contains(name)) fail(std::string("no \"") + name + "\"");
    return entry[name];
  }

  int integer(const json& value, const char* name) const
  {
    if (!value.is_number_integer()) fail(std::string("\"") + name + "\" must be an integer");
    return value.get<int>();
  }

  std::array<double, 2> pair(const json& value, const char* name) const
  {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      fail(std::string("\"") + name + "\" must hold two numbers");
    const std::array<double, 2> numbers{value[0].get<double>(), value[1].get<double>()};
    if (!std::isfinite(numbers[0]) || !std::isfinite(numbers[1]))
      fail(std::string("\"") + name + "\" holds a non-finite number");
    return numbers;
  }

  std::string path_, where_;
};
}  // namespace

std::vector<MapLandmark> readMapJson(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw ReportInputError(path + ": cannot open");
  json document;
  try
  {
    document = json::parse(in);
  }
  catch (const json::exception& e)  // parse_error, and out_of_range for a number too large for a double
  {
    throw ReportInputError(path + ": not valid JSON: " + e.what());
  }
  if (!document.is_object() || !document.contains("landmarks") || !document["landmarks"].is_array())
    throw ReportInputError(path + ": expected an object with a \"landmarks\" array");
  LandmarkParser parser(path);
  std::vector<MapLandmark> landmarks;
  for (std::size_t i = 0; i < document["landmarks"].size(); ++i)
    landmarks.push_back(parser.parse(document["landmarks"][i], i));
  return landmarks;
}

}  // namespace sonarslam::report
