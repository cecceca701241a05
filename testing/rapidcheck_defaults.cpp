/// @file
/// Sets how many cases each property of a test binary runs by default, while honouring
/// RC_PARAMS. Compiled into every RapidCheck binary with CUVTRACK_RC_CASES and
/// CUVTRACK_RC_CASES_SANITIZED (fewer cases under the sanitizers, which run 5–15 times slower)
/// set by cuvtrack_rapidcheck_defaults() in testing/CMakeLists.txt.
///
/// RapidCheck reads RC_PARAMS once, lazily, when the first property runs, and a later key of the
/// string overrides an earlier one; so prepending "max_success=N" before main() keeps every
/// setting the caller passes, max_success included.
///
/// Reproducing a failure: each test prints "Using configuration: max_success=N seed=S" on
/// stderr, and a failing property prints its shrunk counterexample. Replay the same cases with
///   RC_PARAMS="seed=S" ./geometry_properties --gtest_filter='GeometryProperties.Name'
/// or with the RC_PARAMS="reproduce=..." string RapidCheck prints at exit after a failure,
/// which replays only the shrunk case. RC_PARAMS="max_success=3000" runs a longer search
/// (ci/deep runs every suite that way).

#include <cstdlib>
#include <string>

#if !defined(CUVTRACK_RC_CASES) || !defined(CUVTRACK_RC_CASES_SANITIZED)
#error "set CUVTRACK_RC_CASES and CUVTRACK_RC_CASES_SANITIZED (cuvtrack_rapidcheck_defaults)"
#endif

namespace {

#if defined(CUVTRACK_SANITIZED)
constexpr int kCases = CUVTRACK_RC_CASES_SANITIZED;
#else
constexpr int kCases = CUVTRACK_RC_CASES;
#endif

[[maybe_unused]] const bool kDefaultsInstalled = [] {
  const char* caller = std::getenv("RC_PARAMS");
  const std::string params = "max_success=" + std::to_string(kCases) + " " + (caller != nullptr ? caller : "");
  return setenv("RC_PARAMS", params.c_str(), 1) == 0;
}();

}  // namespace
