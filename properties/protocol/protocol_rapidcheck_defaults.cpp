/// @file
/// Makes 100 cases per property the default of this binary while honouring RC_PARAMS (a later
/// key overrides an earlier one, so a caller's max_success wins). Each test prints
/// "Using configuration: ... seed=S"; replay with
///   RC_PARAMS="seed=S" ./protocol_properties --gtest_filter='Suite.Name'
/// or with the RC_PARAMS="reproduce=..." string printed after a failure.

#include <cstdlib>
#include <string>

namespace {

[[maybe_unused]] const bool kDefaultsInstalled = [] {
  const char* caller = std::getenv("RC_PARAMS");
  const std::string params = std::string("max_success=100 ") + (caller != nullptr ? caller : "");
  return setenv("RC_PARAMS", params.c_str(), 1) == 0;
}();

}  // namespace
