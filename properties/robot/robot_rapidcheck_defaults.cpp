/// @file
/// 200 generated closed loops per property by default (60 under AddressSanitizer): each case
/// runs a whole team for a few steps several times over. RC_PARAMS is honoured (a later key
/// overrides an earlier one); replay a failure with RC_PARAMS="seed=S" or the printed
/// RC_PARAMS="reproduce=..." string.

#include <cstdlib>
#include <string>

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kDefaults = "max_success=60 ";
#else
constexpr const char* kDefaults = "max_success=200 ";
#endif

[[maybe_unused]] const bool kDefaultsInstalled = [] {
  const char* caller = std::getenv("RC_PARAMS");
  const std::string params = std::string(kDefaults) + (caller != nullptr ? caller : "");
  return setenv("RC_PARAMS", params.c_str(), 1) == 0;
}();

}  // namespace
