/// @file
/// Makes 300 cases per property the default of this binary while honouring RC_PARAMS.
///
/// RapidCheck reads RC_PARAMS once, lazily, when the first property runs, and a later key of
/// the string overrides an earlier one; so prepending "max_success=300" before main() keeps
/// every setting the caller passes, max_success included.
///
/// Reproducing a failure: each test prints "Using configuration: max_success=300 seed=S" on
/// stderr, and a failing property prints its shrunk counterexample (a `cuv cells` input, see
/// properties/generators.h). Replay exactly the same cases with
///   RC_PARAMS="seed=S" ./geometry_properties --gtest_filter='GeometryProperties.Name'
/// or with the RC_PARAMS="reproduce=..." string RapidCheck prints at exit after a failure,
/// which replays only the shrunk case. RC_PARAMS="max_success=3000" runs a longer search.

#include <cstdlib>
#include <string>

namespace {

[[maybe_unused]] const bool kDefaultsInstalled = [] {
  const char* caller = std::getenv("RC_PARAMS");
  const std::string params = std::string("max_success=300 ") + (caller != nullptr ? caller : "");
  return setenv("RC_PARAMS", params.c_str(), 1) == 0;
}();

}  // namespace
