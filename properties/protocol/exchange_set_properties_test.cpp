/// @file
/// FindExgSet (Alg. 3) against the brute-force exchange set E_r(S) = {i : S ∩ C_i ≠ ∅}.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"
#include "properties/protocol/protocol_generators.h"

namespace cuvtrack::properties {
namespace {

using network::Protocol;

// Runs one random schedule of the protocol on the case; returns the findings.
network::RunOutcome RunOnce(const ExchangeCase& value, Protocol protocol, const network::ProtocolSetup& setup,
                            std::uint64_t seed) {
  const network::Scenario scenario = ToNetworkScenario(value, protocol);
  const network::Model model = network::BuildModel(scenario, setup);
  network::RandomPolicy policy(seed);
  return network::RunWithPolicy(model, policy, nullptr, 10'000'000);
}

// The shipped protocol equals brute force on every case, under a random delivery order.
RC_GTEST_PROP(ExchangeSetProperties, ExactProtocolEqualsBruteForce, ()) {
  const ExchangeCase value = *GenExchangeCase(25);
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  const network::Scenario scenario = ToNetworkScenario(value, Protocol::kFindExchangeSet);
  const network::ProtocolSetup setup = network::ComputeSetup(scenario);
  const network::RunOutcome run = RunOnce(value, Protocol::kFindExchangeSet, setup, seed);
  RC_TAG(value.team.family.substr(0, value.team.family.find('/')));
  RC_ASSERT(!run.deadlock.has_value());
  RC_ASSERT(!run.step_limit_hit);
  if (!run.violations.empty()) RC_FAIL(run.violations.front().detail);

  // Where the paper's versions differ from brute force, for the record (not a failure).
  const network::RunOutcome paper = RunOnce(value, Protocol::kFindExchangeSetPaper, setup, seed);
  const network::RunOutcome text = RunOnce(value, Protocol::kFindExchangeSetPaperFixedRegion, setup, seed);
  auto has = [](const network::RunOutcome& o, const char* word) {
    for (const network::Finding& f : o.violations) {
      if (f.detail.find(word) != std::string::npos && f.detail.find(std::string(word) + " []") == std::string::npos) return true;
    }
    return false;
  };
  RC_CLASSIFY(has(paper, "extra"), "Alg. 3 as printed (C_i in line 8): extra robots");
  RC_CLASSIFY(has(paper, "missing"), "Alg. 3 as printed: missing robots");
  RC_CLASSIFY(has(text, "missing"), "Voronoi walk with S (Thm. 1): missing robots");
}

// Walks of all robots interleave; PCT schedules (which favour long runs of one channel) give
// the same, exact result.
RC_GTEST_PROP(ExchangeSetProperties, ExactProtocolResultIsIndependentOfTheSchedule, ()) {
  const ExchangeCase value = *GenExchangeCase(12);
  const network::Scenario scenario = ToNetworkScenario(value, Protocol::kFindExchangeSet);
  const network::Model model = network::BuildModel(scenario);
  network::ExploreOptions options;
  options.strategy = network::Strategy::kPct;
  options.schedules = 5;
  options.seed = *rc::gen::arbitrary<std::uint64_t>();
  const network::ExploreResult result = network::Explore(model, options);
  RC_ASSERT(result.deadlocks.empty());
  if (!result.violations.empty()) RC_FAIL(result.violations.front().detail);
}

}  // namespace
}  // namespace cuvtrack::properties
