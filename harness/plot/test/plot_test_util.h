#pragma once
/// @file
/// Helpers of the plot tests: scratch files and counting in rendered documents.

#include <cstddef>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

namespace cuvtrack::plot::testing {

/// A path in the test's scratch directory, unique to the running test and `name`.
inline std::string ScratchPath(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/" + test->test_suite_name() + "_" + test->name() + "_" + name;
}

/// The whole content of the file at `path`; empty when it cannot be read.
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

/// How often `needle` occurs in `text`, without overlaps.
inline std::size_t Count(std::string_view text, std::string_view needle) {
  std::size_t count = 0;
  for (std::size_t at = text.find(needle); at != std::string_view::npos; at = text.find(needle, at + needle.size())) {
    ++count;
  }
  return count;
}

/// Calls `write(path)` for a fresh scratch file named `name` and returns what it wrote; the
/// file is removed again.
template <typename Write>
std::string Rendered(const std::string& name, Write&& write) {
  const std::string path = ScratchPath(name);
  std::remove(path.c_str());
  write(path);
  std::string content = ReadFile(path);
  std::remove(path.c_str());
  return content;
}

/// The message of the std::invalid_argument that `call` throws; fails the test when it throws
/// nothing or something else.
template <typename Call>
std::string InvalidArgumentMessage(Call&& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    ADD_FAILURE() << "threw something other than std::invalid_argument";
    return {};
  }
  ADD_FAILURE() << "threw nothing";
  return {};
}

/// The PNG file signature.
inline constexpr std::string_view kPngSignature = "\x89PNG\r\n\x1a\n";

/// Expects `write(path)` to give equal bytes twice as SVG and twice as PNG, the SVG titled
/// `title`, the PNG a PNG; returns the SVG.
template <typename Write>
std::string ExpectDeterministicInBothFormats(Write&& write, const std::string& title) {
  const std::string svg = Rendered("a.svg", write);
  EXPECT_EQ(svg, Rendered("b.svg", write));
  EXPECT_NE(svg.find("<title>" + title + "</title>"), std::string::npos) << svg.substr(0, 600);
  const std::string png = Rendered("a.png", write);
  EXPECT_EQ(png, Rendered("b.png", write));
  EXPECT_EQ(png.substr(0, kPngSignature.size()), kPngSignature);
  return svg;
}

/// Expects `write(path)` to reject an unknown extension with std::invalid_argument, and to
/// report a file in a missing directory with the std::runtime_error of WriteFile.
template <typename Write>
void ExpectFileErrors(Write&& write) {
  EXPECT_THROW(write(ScratchPath("plot.jpg")), std::invalid_argument);
  try {
    write("/nonexistent-dir/plot.svg");
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /nonexistent-dir/plot.svg: No such file or directory");
  }
}

}  // namespace cuvtrack::plot::testing
