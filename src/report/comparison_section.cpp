// The section comparing the online estimate (EKF) with the offline optimum (the smoother).

#include "json_values.h"
#include "quantity.h"
#include "sections.h"

#include "report/estimate_comparison.h"

namespace sonarslam::report
{
namespace
{
std::vector<std::string> row(std::initializer_list<std::string> cells) { return cells; }

void addTrajectoryTable(Section& section, const ResultFolder& folder, const Trajectory& reference)
{
  Table table{
      "Trajectories against the smoother's (smoother.tum, interpolated at each pose's "
      "time; no alignment, all start in the frame of the first pose).",
      {"Estimate", "Poses", "RMS position", "Largest position", "RMS heading [deg]",
       "Final |x| [mm]", "Final |y| [mm]", "Final |theta| [deg]"},
      {}};
  for (const auto& trajectory : folder.trajectories)
  {
    if (trajectory.source.key == reference.source.key) continue;
    const auto d = compareTrajectories(trajectory.poses, reference.poses);
    if (!d) continue;
    table.rows.push_back(row({trajectory.source.label, std::to_string(d->poses),
                              formatQuantity(d->rmsPositionM, Unit::Metres),
                              formatQuantity(d->largestPositionM, Unit::Metres),
                              formatQuantity(d->rmsHeadingDeg, Unit::Degrees),
                              formatQuantity(d->finalXMm, Unit::Millimetres),
                              formatQuantity(d->finalYMm, Unit::Millimetres),
                              formatQuantity(d->finalHeadingDeg, Unit::Degrees)}));
  }
  if (table.rows.empty())
    section.blocks.emplace_back(Note{"No other trajectory overlaps smoother.tum in time."});
  else
    section.blocks.emplace_back(table);
}

void addMapTable(Section& section, const std::vector<results::Landmark>& ekf,
                 const std::vector<results::Landmark>& smoothed)
{
  const MapDifference d = compareMaps(ekf, smoothed);
  Table table{
      "The EKF's map (map.json) against the smoothed map (smoothed_map.json), landmark "
      "by landmark of equal id and type; a line's offset and angle difference take the "
      "closer of its two (rho, alpha) forms.",
      {"Figure", "Value"},
      {}};
  // An RMS over no pairs is no number.
  const auto rms = [](std::size_t pairs, double value, Unit unit) {
    return pairs ? formatQuantity(value, unit) : std::string("-");
  };
  table.rows = {row({"paired point landmarks", std::to_string(d.pairedPoints)}),
                row({"RMS point distance", rms(d.pairedPoints, d.rmsPointDistanceM, Unit::Metres)}),
                row({"paired line landmarks", std::to_string(d.pairedLines)}),
                row({"RMS line offset difference", rms(d.pairedLines, d.rmsLineOffsetM, Unit::Metres)}),
                row({"RMS line angle difference [deg]", rms(d.pairedLines, d.rmsLineAngleDeg, Unit::Degrees)}),
                row({"landmarks without a partner", std::to_string(d.unpaired)})};
  section.blocks.emplace_back(table);
}
std::optional<double> ateOf(const ResultFolder& folder, const std::string& estimate)
{
  const nlohmann::json* value = lookup(folder.metrics, "ate_rmse_m." + estimate);
  if (!value || !value->is_number()) return std::nullopt;
  return value->get<double>();
}

}  // namespace

Section comparisonSection(const ResultFolder& folder)
{
  Section section{"Online estimate against the offline optimum", {}};
  const auto ekf = ateOf(folder, "ekf"), smoother = ateOf(folder, "smoother");
  if (ekf && smoother && *smoother > 0)
    section.blocks.emplace_back(
        Note{comparisonVerdict(*ekf, *smoother, ateOf(folder, "smoother_oracle"))});
  if (const Trajectory* smoother = folder.trajectory("smoother"))
    addTrajectoryTable(section, folder, *smoother);
  else
    section.blocks.emplace_back(
        Note{"smoother.tum is not in the result folder: no trajectory comparison."});
  if (folder.ekfMap && folder.smoothedMap)
    addMapTable(section, *folder.ekfMap, *folder.smoothedMap);
  else
    section.blocks.emplace_back(
        Note{"map.json and smoothed_map.json are both needed for the map "
             "comparison."});
  return section;
}

}  // namespace sonarslam::report
