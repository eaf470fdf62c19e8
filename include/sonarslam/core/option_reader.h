#pragma once
/// Strict reading of one INI section: typed values with ranges, and no unknown keys.

#include <sonarslam/core/enum_names.h>

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
}

namespace sonarslam
{
/// A configuration problem: names the file (when known), the section, the key and the issue.
struct ConfigError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Reads the options of one INI section and remembers which keys it asked for, so that a key
/// nobody reads (a typo such as `theta_t_dg`) is reported instead of silently ignored.
///
/// Every options struct of sonarslam is an mrpt::config::CLoadableOptions whose
/// loadFromConfigFile() reads through an OptionReader and ends with rejectUnknownKeys():
///
///     OptionReader in(config, section);
///     thetaT = degToRad(in.real("theta_t_deg", radToDeg(thetaT), 0.0, 90.0));
///     in.rejectUnknownKeys();
///
/// A missing key keeps the default; a value outside [min, max] or not a number is a
/// ConfigError naming file, section and key.
class OptionReader
{
 public:
  OptionReader(const mrpt::config::CConfigFileBase& config, std::string section);

  double real(const std::string& key, double defaultValue, double min, double max);
  /// A number within [min, max], or the word `auto` (returned as no value): a threshold the
  /// caller derives from the data (e.g. the beam aperture from the observation) unless set.
  std::optional<double> realOrAuto(const std::string& key, std::optional<double> defaultValue,
                                   double min, double max);
  /// An angle in degrees within [minDeg, maxDeg], or `auto`; radians in and out.
  std::optional<double> degreesOrAuto(const std::string& key, std::optional<double> defaultRad,
                                      double minDeg, double maxDeg);
  int integer(const std::string& key, int defaultValue, int min, int max);
  /// A whole number within [min, max], or the word `auto` (returned as no value).
  std::optional<int> integerOrAuto(const std::string& key, std::optional<int> defaultValue,
                                   int min, int max);
  bool flag(const std::string& key, bool defaultValue);
  /// A word from `choices`.
  std::string choice(const std::string& key, const std::string& defaultValue,
                     const std::vector<std::string>& choices);
  /// An enum option: one of the words of `names` (see core/enum_names.h), as its value.
  template <typename Enum, std::size_t N>
  Enum choice(const std::string& key, Enum defaultValue, const EnumNames<Enum, N>& names)
  {
    std::vector<std::string> words;
    for (const auto& name : names) words.emplace_back(name.word);
    return *fromString(choice(key, toString(defaultValue, names), words), names);
  }
  std::string text(const std::string& key, const std::string& defaultValue);
  /// A whitespace- or comma-separated list of numbers, each within [min, max].
  std::vector<double> reals(const std::string& key, const std::vector<double>& defaultValue,
                            double min, double max);

  /// Throws ConfigError listing the keys of the section that were never read.
  void rejectUnknownKeys() const;

  /// "file.ini [section] key" for messages.
  std::string where(const std::string& key) const;

  bool present(const std::string& key) const;

 private:
  std::string raw(const std::string& key) const;

  const mrpt::config::CConfigFileBase& config_;
  std::string section_;
  std::string source_;
  std::set<std::string> known_;
};

/// Throws ConfigError when the INI file at `path` gives a key twice in one section, naming the
/// file, both lines, the section and the key: MRPT's CConfigFile silently keeps the last
/// value, so editing the first would change nothing. Sections and keys compare without case,
/// as MRPT reads them; a section opened twice is one section. A file that cannot be read
/// passes (the caller's open reports it).
void rejectDuplicateKeys(const std::string& path);

/// How an angle read by OptionReader::degreesOrAuto is written back: degrees, or `auto`.
std::string degreesOrAutoText(std::optional<double> radians);

/// How a whole number read by OptionReader::integerOrAuto is written back: it, or `auto`.
std::string integerOrAutoText(std::optional<int> value);

}  // namespace sonarslam
