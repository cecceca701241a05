#pragma once
/// @file
/// What the protocol and PHD property suites share: explore a model under one strategy and
/// fail the property with the first deadlock or violation found.

#include <algorithm>
#include <cstdint>
#include <string>

#include <rapidcheck.h>
#include <rapidcheck/detail/Configuration.h>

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

/// Deliveries shared by every case of one property, shrinking included. RapidCheck shrinks a
/// failure by running ever smaller cases; when each is an exhaustive search that runs up to its
/// own budget, shrinking alone outlasts any test timeout (a mutant of Alg. 7's turn logic did,
/// at 5·10⁶ deliveries a case). Keep one as a function-local `static` in the property: once it
/// is spent, every further case fails at once with a message that names the first failure
/// seen, so the property fails fast, and the message says where to look.
class SharedDeliveryBudget {
 public:
  explicit SharedDeliveryBudget(std::uint64_t total) : left_(total), total_(total) {}

  /// `per_case` deliveries for every case the run is configured for (RC_PARAMS max_success),
  /// so a deeper search (ci/deep) gets a proportionally larger budget.
  [[nodiscard]] static SharedDeliveryBudget PerCase(std::uint64_t per_case) {
    const int cases = rc::detail::configuration().testParams.maxSuccess;
    return SharedDeliveryBudget(per_case * static_cast<std::uint64_t>(std::max(cases, 1)));
  }

  /// Caps options->max_deliveries at what is left; RC_FAIL when nothing is left.
  void Cap(network::ExploreOptions* options) const {
    if (left_ == 0) {
      RC_FAIL("the property's " + std::to_string(total_) + " deliveries over all cases, shrinking included, are spent" +
              (first_failure_.empty() ? std::string() : "; first failure: " + first_failure_));
    }
    options->max_deliveries = std::min(options->max_deliveries, left_);
  }

  /// Books what `result` spent, and its failure when it is the first.
  void Book(const network::ExploreResult& result) {
    left_ -= std::min(left_, result.deliveries);
    if (first_failure_.empty()) first_failure_ = FailureOf(result);
  }

  /// Deliveries not spent yet.
  [[nodiscard]] std::uint64_t left() const { return left_; }

 private:
  std::uint64_t left_;
  std::uint64_t total_;
  std::string first_failure_;
};

}  // namespace cuvtrack::properties
