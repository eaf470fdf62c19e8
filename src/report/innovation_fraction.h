#pragma once
/// The consistency figure the report computes from innovations.csv.

#include <sonarslam/results/records.h>

#include <string>
#include <vector>

namespace sonarslam::report
{
/// Fraction of the components |nu_k| <= bound_k over the rows of one type ("point", "line";
/// "" for all); NaN when there are none. A consistent filter keeps about 95 % inside its
/// 2-sigma bounds.
double fractionWithinBounds(const std::vector<results::Innovation>& rows, const std::string& type);

}  // namespace sonarslam::report
