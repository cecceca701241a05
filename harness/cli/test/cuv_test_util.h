#pragma once
/// @file
/// What the end-to-end tests of the shipped scenarios share: running `cuv`, reading outputs,
/// fresh scratch directories, and the one-error-line contract. Needs CUV_BINARY and
/// CUV_SCENARIOS_DIR defined by the test target.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/cli/test/run_process.h"

namespace cuvtrack::cli::test {

/// A file of the shipped scenarios/ folder.
inline std::string Scenario(const std::string& name) { return std::string(CUV_SCENARIOS_DIR) + "/" + name; }

/// Runs the `cuv` under test.
inline ProcessResult Cuv(const std::vector<std::string>& arguments) { return RunProcess(CUV_BINARY, arguments); }

/// The whole file, or "" when it cannot be read.
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// A directory under the system's temp folder that does not exist yet (unique per process).
inline std::filesystem::path FreshDirectory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cuv_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

/// Exit 2, nothing on stdout, one "error: …" line on stderr containing `fragment`.
inline void ExpectOneErrorLine(const ProcessResult& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::vector<std::string> lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(fragment), std::string::npos) << lines[0];
}

}  // namespace cuvtrack::cli::test
