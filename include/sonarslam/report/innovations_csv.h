#pragma once
/// innovations.csv: one row per EKF update, `step,time,landmark_id,type,nu0,nu1,bound0,bound1`,
/// the bounds being two standard deviations of the innovation (2 sqrt(S_kk)).

#include <array>
#include <string>
#include <vector>

namespace sonarslam::report
{
/// One update's innovation (nu0, nu1) with its 2-sigma bounds.
struct InnovationRow
{
  std::size_t step = 0;
  double time = 0;
  int landmarkId = 0;
  std::string type;  ///< "point" or "line".
  std::array<double, 2> innovation{};
  std::array<double, 2> bound2Sigma{};
};

/// The rows of innovations.csv, and the lines whose innovation or bound is NaN or infinite (a
/// filter fault worth showing, e.g. a negative innovation variance); those rows are set aside.
struct InnovationLog
{
  std::vector<InnovationRow> rows;
  std::vector<std::size_t> nonFiniteLines;
};

/// Reads innovations.csv (columns found by name). Throws ReportInputError naming the file,
/// line and column for a missing column, text that is not a number, a negative bound or an
/// unknown type.
InnovationLog readInnovations(const std::string& path);

/// Fraction of the components |nu_k| <= bound_k over the rows of one type ("" for all); NaN
/// when there are none. A consistent filter keeps about 95 % inside its 2-sigma bounds.
double fractionWithinBounds(const std::vector<InnovationRow>& rows, const std::string& type);

}  // namespace sonarslam::report
