#include "harness/plot/image.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "harness/plot/test/plot_test_util.h"

namespace cuvtrack::plot {
namespace {

using testing::ReadFile;
using testing::ScratchPath;

TEST(ImageTest, FormatComesFromTheExtensionInAnyCase) {
  EXPECT_EQ(FormatFromPath("out.svg"), ImageFormat::kSvg);
  EXPECT_EQ(FormatFromPath("dir/Fig7.SVG"), ImageFormat::kSvg);
  EXPECT_EQ(FormatFromPath("/tmp/a.b/fig.png"), ImageFormat::kPng);
  EXPECT_EQ(FormatFromPath("fig.PnG"), ImageFormat::kPng);
}

TEST(ImageTest, OtherExtensionsAreRejected) {
  for (const char* path : {"fig.jpg", "fig", "fig.svg.txt", "plots.svg/fig", ".svgz", "fig."}) {
    EXPECT_THROW((void)FormatFromPath(path), std::invalid_argument) << path;
  }
  try {
    (void)FormatFromPath("fig.pdf");
    FAIL() << "accepted .pdf";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fig.pdf"), std::string::npos) << e.what();
  }
}

TEST(ImageTest, WritesBytesVerbatim) {
  const std::string bytes("a\0b\r\n\x89", 6);
  const std::string path = ScratchPath("bytes.bin");
  WriteFile(path, bytes);
  EXPECT_EQ(ReadFile(path), bytes);
  WriteFile(path, "x");  // replaces, does not append
  EXPECT_EQ(ReadFile(path), "x");
  std::remove(path.c_str());
}

TEST(ImageTest, WriteFailureNamesThePath) {
  try {
    WriteFile("/nonexistent-dir/out.png", "bytes");
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /nonexistent-dir/out.png: No such file or directory");
  }
}

}  // namespace
}  // namespace cuvtrack::plot
