#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/number_text.h>
#include <sonarslam/core/option_reader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace sonarslam
{
namespace
{
std::string lowercase(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s)
{
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}
}  // namespace

OptionReader::OptionReader(const mrpt::config::CConfigFileBase& config, std::string section)
    : config_(config), section_(std::move(section))
{
  if (const auto* file = dynamic_cast<const mrpt::config::CConfigFile*>(&config))
    source_ = file->getAssociatedFile();
}

std::string OptionReader::where(const std::string& key) const
{
  return (source_.empty() ? std::string() : source_ + " ") + "[" + section_ + "] " + key;
}

bool OptionReader::present(const std::string& key) const
{
  return config_.keyExists(section_, key);
}

std::string OptionReader::raw(const std::string& key) const
{
  return trim(config_.read_string(section_, key, "", false));
}

double OptionReader::real(const std::string& key, double defaultValue, double min, double max)
{
  known_.insert(key);
  double value = defaultValue;
  if (present(key))
  {
    const std::string text = raw(key);
    const auto number = parseNumber(text);
    if (!number) throw ConfigError(where(key) + ": '" + text + "' is not a number");
    value = *number;
  }
  if (!std::isfinite(value) || value < min || value > max)
  {
    std::ostringstream msg;
    msg << where(key) << ": " << value << " is outside the allowed range [" << min << ", "
        << max << "]";
    throw ConfigError(msg.str());
  }
  return value;
}

std::optional<double> OptionReader::realOrAuto(const std::string& key,
                                              std::optional<double> defaultValue, double min,
                                              double max)
{
  known_.insert(key);
  if (present(key) ? lowercase(raw(key)) == "auto" : !defaultValue) return std::nullopt;
  return real(key, defaultValue.value_or(min), min, max);
}

std::optional<double> OptionReader::degreesOrAuto(const std::string& key,
                                                 std::optional<double> defaultRad,
                                                 double minDeg, double maxDeg)
{
  const auto deg = realOrAuto(
      key, defaultRad ? std::optional<double>(*defaultRad * 180.0 / M_PI) : std::nullopt,
      minDeg, maxDeg);
  return deg ? std::optional<double>(*deg * M_PI / 180.0) : std::nullopt;
}

std::string degreesOrAutoText(std::optional<double> radians)
{
  if (!radians) return "auto";
  std::ostringstream text;
  text << *radians * 180.0 / M_PI;
  return text.str();
}

int OptionReader::integer(const std::string& key, int defaultValue, int min, int max)
{
  const double value = real(key, defaultValue, min, max);
  if (value != std::floor(value))
    throw ConfigError(where(key) + ": " + std::to_string(value) + " is not a whole number");
  return static_cast<int>(value);
}

std::optional<int> OptionReader::integerOrAuto(const std::string& key,
                                              std::optional<int> defaultValue, int min, int max)
{
  known_.insert(key);
  if (present(key) ? lowercase(raw(key)) == "auto" : !defaultValue) return std::nullopt;
  return integer(key, defaultValue.value_or(min), min, max);
}

std::string integerOrAutoText(std::optional<int> value)
{
  return value ? std::to_string(*value) : std::string("auto");
}

bool OptionReader::flag(const std::string& key, bool defaultValue)
{
  known_.insert(key);
  if (!present(key)) return defaultValue;
  const std::string text = lowercase(raw(key));
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw ConfigError(where(key) + ": '" + text + "' is not a boolean (true/false)");
}

std::string OptionReader::choice(const std::string& key, const std::string& defaultValue,
                                 const std::vector<std::string>& choices)
{
  known_.insert(key);
  const std::string value = present(key) ? raw(key) : defaultValue;
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw ConfigError(where(key) + ": '" + value + "' is not one of: " + list);
}

std::string OptionReader::text(const std::string& key, const std::string& defaultValue)
{
  known_.insert(key);
  return present(key) ? raw(key) : defaultValue;
}

std::vector<double> OptionReader::reals(const std::string& key,
                                        const std::vector<double>& defaultValue, double min,
                                        double max)
{
  known_.insert(key);
  std::vector<double> values = defaultValue;
  if (present(key))
  {
    values.clear();
    std::string text = raw(key);
    std::replace(text.begin(), text.end(), ',', ' ');
    std::istringstream items(text);
    std::string item;
    while (items >> item)
    {
      const auto value = parseNumber(item);
      if (!value) throw ConfigError(where(key) + ": '" + item + "' in the list is not a number");
      values.push_back(*value);
    }
  }
  for (const double value : values)
    if (!std::isfinite(value) || value < min || value > max)
    {
      std::ostringstream msg;
      msg << where(key) << ": list value " << value << " is outside the allowed range [" << min
          << ", " << max << "]";
      throw ConfigError(msg.str());
    }
  return values;
}

void OptionReader::rejectUnknownKeys() const
{
  std::vector<std::string> keys;
  config_.getAllKeys(section_, keys);
  std::string unknown;
  for (const auto& key : keys)
    if (!known_.count(key)) unknown += (unknown.empty() ? "" : ", ") + key;
  if (unknown.empty()) return;
  std::string knownList;
  for (const auto& key : known_) knownList += (knownList.empty() ? "" : ", ") + key;
  throw ConfigError((source_.empty() ? std::string() : source_ + " ") + "[" + section_ +
                    "]: unknown key(s) " + unknown + " (known: " + knownList + ")");
}

void rejectDuplicateKeys(const std::string& path)
{
  std::ifstream in(path);
  const auto trimmed = [](const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) return std::string();
    return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
  };
  std::map<std::pair<std::string, std::string>, int> firstLine;  // (section, key) -> line
  std::string line, section, sectionName;
  for (int number = 1; std::getline(in, line); ++number)
  {
    const std::string text = trimmed(line);
    if (text.empty() || text[0] == ';' || text[0] == '#') continue;
    if (text[0] == '[')
    {
      sectionName = trimmed(text.substr(1, text.find(']') - 1));
      section = lowercase(sectionName);
      continue;
    }
    const auto equals = text.find('=');
    if (equals == std::string::npos) continue;
    const std::string key = trimmed(text.substr(0, equals));
    const auto [where, inserted] = firstLine.try_emplace({section, lowercase(key)}, number);
    if (!inserted)
      throw ConfigError(path + ":" + std::to_string(number) + ": [" + sectionName + "] " + key +
                        " is given twice (first on line " + std::to_string(where->second) +
                        "); only the last value would count, so remove one");
  }
}

}  // namespace sonarslam
