#pragma once
/// @file
/// What the protocol and PHD property suites share: explore a model under one strategy and
/// fail the property with the first deadlock or violation found.

#include <cstdint>
#include <string>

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

/// RC_FAIL naming the budget when an exhaustive search did not cover its space.
inline void AssertComplete(const network::ExploreOptions& options, const network::ExploreResult& result) {
  if (!result.complete) RC_FAIL("exhaustive search incomplete: " + network::DescribeStop(options, result));
}

/// RC_FAIL with the first deadlock, else the first violation (property and detail); also
/// when the delivery budget ran out, so that a search that blows up fails with a reason.
inline void AssertClean(const network::ExploreResult& result) {
  if (result.budget_exceeded) {
    RC_FAIL("exploration budget exceeded: " + std::to_string(result.deliveries) + " deliveries in " +
            std::to_string(result.schedules_run) + " schedules");
  }
  if (!result.deadlocks.empty()) RC_FAIL(result.deadlocks.front().detail);
  if (!result.violations.empty()) RC_FAIL(result.violations.front().property + ": " + result.violations.front().detail);
}

}  // namespace cuvtrack::properties
