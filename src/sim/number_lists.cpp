#include "number_lists.h"

#include <sonarslam/core/number_text.h>

#include <cmath>
#include <sstream>

namespace sonarslam::sim
{
namespace
{
std::vector<double> numbersIn(const std::string& text, const std::string& where)
{
  std::vector<double> numbers;
  std::istringstream words(text);
  std::string word;
  while (words >> word)
  {
    const auto value = parseNumber(word);
    if (!value) throw ConfigError(where + ": '" + word + "' is not a number");
    numbers.push_back(*value);
  }
  return numbers;
}
}  // namespace

std::string requiredText(OptionReader& in, const std::string& key)
{
  const std::string value = in.text(key, "");
  if (!in.present(key) || value.empty()) throw ConfigError(in.where(key) + ": missing value");
  return value;
}

std::vector<double> parseNumbers(OptionReader& in, const std::string& key, std::size_t count)
{
  const auto numbers = numbersIn(requiredText(in, key), in.where(key));
  if (count > 0 && numbers.size() != count)
    throw ConfigError(in.where(key) + ": expected " + std::to_string(count) + " numbers, got " +
                      std::to_string(numbers.size()));
  return numbers;
}

std::vector<std::vector<double>> parseGroups(OptionReader& in, const std::string& key,
                                             std::size_t groupSize)
{
  const std::string text = requiredText(in, key);
  std::vector<std::vector<double>> groups;
  std::istringstream items(text);
  std::string item;
  while (std::getline(items, item, ','))
  {
    const std::string where = in.where(key) + " entry " + std::to_string(groups.size() + 1);
    auto numbers = numbersIn(item, where);
    if (numbers.size() != groupSize)
      throw ConfigError(where + ": expected " + std::to_string(groupSize) +
                        " numbers separated by spaces, got '" + item + "'");
    groups.push_back(std::move(numbers));
  }
  return groups;
}

std::vector<Point2> parsePoints(OptionReader& in, const std::string& key)
{
  std::vector<Point2> points;
  for (const auto& xy : parseGroups(in, key, 2)) points.push_back({xy[0], xy[1]});
  return points;
}

}  // namespace sonarslam::sim
