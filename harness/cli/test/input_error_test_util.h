#pragma once
/// @file
/// Shared by the tests of the strict input parsers: the message of the InputError a parse
/// throws, and a named table row for parameterised error tests.

#include <exception>
#include <string>

#include <gtest/gtest.h>

#include "harness/cli/json_input.h"

namespace cuvtrack::cli::test {

/// The message of the InputError that `parse(text)` throws; fails the current test when it
/// succeeds or throws anything else (a crash in disguise).
template <typename Parse>
[[nodiscard]] std::string InputErrorOf(Parse&& parse, const std::string& text) {
  try {
    (void)parse(text);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

/// One row of an error table: a test name, the input text, and the whole expected message.
struct InputErrorCase {
  const char* name;
  std::string text;
  std::string message;
};

/// Names parameterised tests by InputErrorCase::name.
inline std::string InputErrorCaseName(const ::testing::TestParamInfo<InputErrorCase>& info) { return info.param.name; }

}  // namespace cuvtrack::cli::test
