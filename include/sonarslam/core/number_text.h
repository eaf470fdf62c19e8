#pragma once
/// Reading numbers from text strictly: the whole word must be a finite number.

#include <optional>
#include <string>

namespace sonarslam
{
/// The number `text` spells, or nothing when it is empty, has trailing characters, or is not
/// finite ("1.5" -> 1.5; "1.5m", "abc", "nan", "" -> nothing). Leading blanks are allowed.
std::optional<double> parseNumber(const std::string& text);

}  // namespace sonarslam
