#pragma once
/// @file
/// The exhaustive-search closed loop with another team, for the tests that walk or search it.
/// The including test defines CUVTRACK_SOURCE_DIR.

#include <cstdint>
#include <string>

#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim::test {

/// scenarios/robot_loop_exhaustive.json with `robots` robots, placed from `seed`.
inline SimScenario ExhaustiveLoop(int robots, std::uint64_t seed) {
  std::string path = CUVTRACK_SOURCE_DIR;
  path += "/scenarios/robot_loop_exhaustive.json";
  SimScenario s = ReadSimScenario(path);
  s.robots.count = robots;
  s.seed = seed;
  return s;
}

}  // namespace cuvtrack::sim::test
