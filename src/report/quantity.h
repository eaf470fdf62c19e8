#pragma once
/// Numbers in the report rounded to what they mean (issue 9): the one formatter every table,
/// note and caption of report.md / report.html uses.

#include <string>

namespace sonarslam::report
{
/// What a number measures, which decides its rounding.
enum class Unit
{
  Millimetres,         ///< 0.1 mm: "13.2"
  Metres,              ///< With its unit: below 1 m as millimetres ("6.5 mm"), else "1.234 m"
  MillimetresPerMetre, ///< Drift per metre driven (a m/m figure), as "11.9 mm/m"
  Degrees,             ///< 0.01 deg: "1.01"
  Ratio,               ///< 2 decimals: "0.96", "2.35"
  Percent,             ///< A fraction shown as a percentage, 0.1 %: "99.7 %"
  Milliseconds,        ///< 0.001 ms: "0.071"
  Seconds,             ///< 0.001 s: "0.063"
  Plain                ///< Whole numbers as they are; others 4 significant digits
};

/// `value` in `unit`'s rounding; "-" for NaN or infinity.
std::string formatQuantity(double value, Unit unit);

/// The unit a metrics.json / detection.json key names by its suffix, looked for from the last
/// part of the dotted path to the first ("final_pose_error.ekf.x_mm": mm; "ate_rmse_m.ekf": m;
/// "rpe_per_m.ekf": mm/m; "theta_deg", "*_deg_per_m": deg; "*fraction*", "within_2sigma",
/// "precision", "recall": percent; "*ms_per_step": ms; "*seconds": s); Plain otherwise.
Unit unitOfKey(const std::string& dottedPath);

}  // namespace sonarslam::report
