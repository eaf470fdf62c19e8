// The report's sections that are not drawn from metrics.json: inputs, detection, figures,
// the 3D scene and the appendix.

#include "json_values.h"
#include "sections.h"

#include <map>
#include <set>

namespace sonarslam::report
{
namespace
{
/// What the report leaves out when a result file is absent.
const std::map<std::string, std::string>& consequences()
{
  static const std::map<std::string, std::string> leftOut{
      {"odometry.tum", "no odometry trajectory"},
      {"ekf.tum", "no EKF trajectory"},
      {"output.tum", "no navigation output pose (older result folders have none)"},
      {"smoother.tum", "no smoother trajectory"},
      {"smoother_oracle.tum", "no oracle-association smoother trajectory (optional)"},
      {"ground_truth.tum", "no pose error figure and no final errors computed from the files"},
      {"map.json", "no EKF landmarks in the map figure and the 3D scene"},
      {"smoothed_map.json", "no smoothed landmarks in the map figure and the 3D scene"},
      {"innovations.csv", "no innovations figure and no innovation statistics of our own"},
      {"ekf_covariance.csv", "no EKF 2-sigma bounds in the pose error figure"},
      {"metrics.json", "no metric tables from the SLAM, smoother and eval stages"},
      {"detection.json", "no detection statistics"},
      {"features.csv", "no detections figure"},
  };
  return leftOut;
}

std::vector<std::string> row(std::initializer_list<std::string> cells) { return cells; }
}  // namespace

Section inputsSection(const ResultFolder& folder, const std::string& worldStatus)
{
  Section section{"Inputs", {}};
  section.blocks.emplace_back(Paragraph{"Result folder: " + folder.path + ". " + worldStatus});
  if (folder.missing.empty())
  {
    section.blocks.emplace_back(Paragraph{"Every result file the report reads was present."});
    return section;
  }
  Table table{"Result files not found, and what the report leaves out because of them.",
              {"File", "Left out"},
              {}};
  for (const auto& file : folder.missing)
    table.rows.push_back(row({file, consequences().at(file)}));
  section.blocks.emplace_back(
      Note{std::to_string(folder.missing.size()) + " result file(s) not found; see the table."});
  section.blocks.emplace_back(table);
  return section;
}

Section detectionSection(const ResultFolder& folder)
{
  Section section{"Feature detection", {}};
  if (!folder.detection)
  {
    section.blocks.emplace_back(
        Note{"detection.json is not in the result folder: no detection "
             "statistics."});
    return section;
  }
  const auto* points = lookup(folder.detection, "point");
  const auto* lines = lookup(folder.detection, "line");
  std::set<std::string> keys;
  for (const auto* group : {points, lines})
    if (group && group->is_object())
      for (const auto& [key, value] : group->items()) keys.insert(key);
  if (const auto* steps = lookup(folder.detection, "steps"))
    section.blocks.emplace_back(
        Paragraph{"Steps processed by the detectors: " + formatValue(*steps) +
                  " (the paper: point features at 418 of 565 steps with "
                  "stable intersections and the new window update)."});
  Table table{
      "Detector figures (precision: fraction of detections near a true reflector or "
      "wall; recall, errors against ground truth when the log had it).",
      {"Figure", "Point features", "Line features"},
      {}};
  auto cell = [](const nlohmann::json* group, const std::string& key) {
    return group && group->is_object() && group->contains(key) ? formatValue((*group)[key], key)
                                                               : std::string("-");
  };
  for (const auto& key : keys)
    table.rows.push_back(row({key, cell(points, key), cell(lines, key)}));
  if (table.rows.empty())
    section.blocks.emplace_back(Note{"detection.json has no point or line entries."});
  else
    section.blocks.emplace_back(table);
  return section;
}

Section figuresSection(const std::vector<FigureOutcome>& figures)
{
  Section section{"Figures", {}};
  for (const auto& outcome : figures)
  {
    if (outcome.figure)
      section.blocks.emplace_back(
          FigureBlock{outcome.figure->file, outcome.figure->title, outcome.figure->caption});
    else
      section.blocks.emplace_back(
          Note{outcome.file + " left out: " + outcome.omittedBecause + "."});
  }
  return section;
}

Section sceneSection(const std::vector<std::string>& sceneObjects)
{
  Section section{"3D scene", {}};
  std::string names;
  for (const auto& name : sceneObjects) names += (names.empty() ? "" : ", ") + name;
  section.blocks.emplace_back(
      Paragraph{"scene.3Dscene holds the run for MRPT's SceneViewer3D (open it with "
                "`SceneViewer3D scene.3Dscene`): " +
                names + "."});
  return section;
}

Section appendixSection(const ResultFolder& folder)
{
  Section section{"Appendix: all metrics and the configuration", {}};
  if (!folder.metrics)
  {
    section.blocks.emplace_back(Note{"metrics.json is not in the result folder."});
    return section;
  }
  Table table{"Every entry of metrics.json.", {"Key", "Value"}, {}};
  for (const auto& [key, value] : folder.metrics->items())
  {
    if (key == "config") continue;
    for (const auto& [path, text] : flatten(value, key)) table.rows.push_back(row({path, text}));
  }
  section.blocks.emplace_back(table);
  for (const auto& [document, file] :
       {std::pair{&folder.metrics, "metrics.json"}, std::pair{&folder.detection, "detection.json"}})
    if (const auto* config = lookup(*document, "config"))
      section.blocks.emplace_back(
          Preformatted{std::string("Configuration recorded in ") + file + ":\n" +
                       (config->is_string() ? config->get<std::string>() : config->dump(2))});
  return section;
}

}  // namespace sonarslam::report
