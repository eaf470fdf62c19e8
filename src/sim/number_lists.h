#pragma once
/// Reading lists of numbers from scenario keys (private to src/sim): `x y heading`,
/// `x y, x y, ...`. Errors are sonarslam::ConfigError naming the section and key.

#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/pose.h>

#include <string>
#include <vector>

namespace sonarslam::sim
{
/// The value of a key that must be present.
std::string requiredText(OptionReader& in, const std::string& key);

/// Whitespace-separated numbers; exactly `count` of them unless count is 0.
std::vector<double> parseNumbers(OptionReader& in, const std::string& key, std::size_t count);

/// Comma-separated groups of `groupSize` whitespace-separated numbers.
std::vector<std::vector<double>> parseGroups(OptionReader& in, const std::string& key,
                                             std::size_t groupSize);

/// Comma-separated `x y` points (at least one).
std::vector<Point2> parsePoints(OptionReader& in, const std::string& key);

}  // namespace sonarslam::sim
