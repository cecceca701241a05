#pragma once
/// @file
/// What the protocol and PHD property suites share: explore a model under one strategy and
/// fail the property with the first deadlock or violation found.

#include <cstdint>

#include <rapidcheck.h>

#include "harness/network/explorer.h"

namespace cuvtrack::properties {

/// Explores `model` with `strategy` and a budget of `schedules`, keeping one report at most.
[[nodiscard]] inline network::ExploreResult ExploreModel(const network::Model& model, network::Strategy strategy,
                                                         std::uint64_t schedules, std::uint64_t seed) {
  network::ExploreOptions options;
  options.strategy = strategy;
  options.schedules = schedules;
  options.seed = seed;
  options.max_reports = 1;
  return network::Explore(model, options);
}

/// RC_FAIL with the first deadlock, else the first violation (property and detail).
inline void AssertClean(const network::ExploreResult& result) {
  if (!result.deadlocks.empty()) RC_FAIL(result.deadlocks.front().detail);
  if (!result.violations.empty()) RC_FAIL(result.violations.front().property + ": " + result.violations.front().detail);
}

}  // namespace cuvtrack::properties
