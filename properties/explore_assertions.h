#pragma once
/// @file
/// What the protocol and PHD property suites share: explore a model under one strategy and
/// fail the property with the first deadlock or violation found.

#include <algorithm>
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

/// Why a search fails its property, empty when it does not: the delivery budget ran out (a
/// search that blows up fails with a reason), the first deadlock, else the first violation
/// (property and detail).
[[nodiscard]] inline std::string FailureOf(const network::ExploreResult& result) {
  if (result.budget_exceeded) {
    return "exploration budget exceeded: " + std::to_string(result.deliveries) + " deliveries in " +
           std::to_string(result.schedules_run) + " schedules";
  }
  if (!result.deadlocks.empty()) return result.deadlocks.front().detail;
  if (!result.violations.empty()) return result.violations.front().property + ": " + result.violations.front().detail;
  return "";
}

/// RC_FAIL naming the budget when an exhaustive search did not cover its space.
inline void AssertComplete(const network::ExploreOptions& options, const network::ExploreResult& result) {
  if (!result.complete) RC_FAIL("exhaustive search incomplete: " + network::DescribeStop(options, result));
}

/// RC_FAIL with FailureOf(result) when it is not empty.
inline void AssertClean(const network::ExploreResult& result) {
  if (std::string failure = FailureOf(result); !failure.empty()) RC_FAIL(failure);
}

/// Deliveries left for shrinking a property's failure. RapidCheck shrinks a failure by running
/// ever smaller cases; when each is an exhaustive search of up to its own budget, shrinking
/// alone outlasts any test timeout (a mutant of Alg. 7's turn logic did, at 5·10⁶ deliveries
/// a case). Keep one as a function-local `static` in the property. Cases before the first
/// failure run with their own budget only, so a passing run never depends on it; after it,
/// every case draws on what is left, and once that is spent every further case fails at once
/// with a message that names the first failure and its case: the property fails fast, and
/// the message (not the last shrunk case) says where to look.
class ShrinkBudget {
 public:
  explicit ShrinkBudget(std::uint64_t deliveries) : left_(deliveries), total_(deliveries) {}

  /// After a failure: caps options->max_deliveries at what is left, RC_FAIL when nothing is.
  void Cap(network::ExploreOptions* options) const {
    if (first_failure_.empty()) return;
    if (left_ == 0) {
      RC_FAIL("the " + std::to_string(total_) + " deliveries for shrinking are spent; the first failure was: " + first_failure_);
    }
    options->max_deliveries = std::min(options->max_deliveries, left_);
  }

  /// Books what `result` spent after a failure, or records its failure (an incomplete search
  /// counts; `description` is the case) when it is the first.
  void Book(const network::ExploreOptions& options, const network::ExploreResult& result, const std::string& description) {
    if (!first_failure_.empty()) {
      left_ -= std::min(left_, result.deliveries);
      return;
    }
    std::string failure = FailureOf(result);
    if (failure.empty() && !result.complete) failure = "exhaustive search incomplete: " + network::DescribeStop(options, result);
    if (!failure.empty()) first_failure_ = failure + " (case: " + description + ")";
  }

 private:
  std::uint64_t left_;
  std::uint64_t total_;
  std::string first_failure_;
};

}  // namespace cuvtrack::properties
