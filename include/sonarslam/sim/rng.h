#pragma once
/// The simulator's random number generator: one fixed, portable engine, so that a seed gives
/// the same run bit for bit.

#include <cstdint>
#include <random>

namespace sonarslam::sim
{
using Rng = std::mt19937_64;

/// An independent stream for one part of the simulation (`stream` = 1 for odometry, 2 for the
/// sonar, ...), so that changing how one part draws numbers leaves the others' draws alone.
inline Rng makeStream(std::uint64_t seed, std::uint64_t stream)
{
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream)};
  return Rng(sequence);
}

}  // namespace sonarslam::sim
