/// @file
/// Makes 300 cases per property the default of this binary (100 under AddressSanitizer, which
/// is about 15 times slower) while honouring RC_PARAMS (a later key overrides an earlier one,
/// so a caller's max_success wins). Replay a failure with
///   RC_PARAMS="seed=S" ./phd_properties --gtest_filter='PhdProperties.Name'
/// or with the RC_PARAMS="reproduce=..." string printed after it.

#include <cstdlib>
#include <string>

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kDefaults = "max_success=100 ";
#else
constexpr const char* kDefaults = "max_success=300 ";
#endif

[[maybe_unused]] const bool kDefaultsInstalled = [] {
  const char* caller = std::getenv("RC_PARAMS");
  const std::string params = std::string(kDefaults) + (caller != nullptr ? caller : "");
  return setenv("RC_PARAMS", params.c_str(), 1) == 0;
}();

}  // namespace
