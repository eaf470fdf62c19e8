#pragma once
/// The INI spelling of an enum option's values: one table per enum serves both directions (the
/// idea of Ceres's StringToLinearSolverType / LinearSolverTypeToString), so an option is a typed
/// value in code and a word only in the file:
///
///     inline constexpr EnumNames<RingFiring, 2> kRingFiringNames{
///         {{"simultaneous", RingFiring::Simultaneous}, {"sequential", RingFiring::Sequential}}};
///     firing = in.choice("firing", firing, kRingFiringNames);             // OptionReader
///     config.write(section, "firing", toString(firing, kRingFiringNames));

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sonarslam
{
/// One value of an enum and its word.
template <typename Enum>
struct EnumName
{
  const char* word;
  Enum value;
};

/// Every value of an enum with its word, in the order help text and errors list them.
template <typename Enum, std::size_t N>
using EnumNames = std::array<EnumName<Enum>, N>;

/// The word of `value`. A value missing from its table is a programming error
/// (std::logic_error); the tests print every value of every table.
template <typename Enum, std::size_t N>
std::string toString(Enum value, const EnumNames<Enum, N>& names)
{
  for (const auto& name : names)
    if (name.value == value) return name.word;
  throw std::logic_error("enum value " + std::to_string(static_cast<long long>(value)) +
                         " has no name in its table");
}

/// The value named `word`, or none.
template <typename Enum, std::size_t N>
std::optional<Enum> fromString(std::string_view word, const EnumNames<Enum, N>& names)
{
  for (const auto& name : names)
    if (word == name.word) return name.value;
  return std::nullopt;
}

}  // namespace sonarslam
