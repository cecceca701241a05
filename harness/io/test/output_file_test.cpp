#include "harness/io/output_file.h"

#include <csignal>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "harness/io/input_error.h"

namespace cuvtrack::io {
namespace {

// How many entries `dir` holds (a leftover temporary shows up here).
std::ptrdiff_t EntryCount(const std::filesystem::path& dir) {
  return std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator());
}

std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("cuvtrack_io_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(WriteFileAtomically, WritesTheBytesAndLeavesNoTemporary) {
  const auto dir = FreshDir("writes");
  WriteFileAtomically(dir / "a.txt", "hello\n");
  EXPECT_EQ(Slurp(dir / "a.txt"), "hello\n");
  WriteFileAtomically(dir / "a.txt", "");
  EXPECT_EQ(Slurp(dir / "a.txt"), "");
  EXPECT_EQ(EntryCount(dir), 1);
}

TEST(WriteFileAtomically, AFailedWriteKeepsTheOldFileAndNamesThePath) {
  const auto dir = FreshDir("fails");
  WriteFileAtomically(dir / "a.txt", "old");
  // A directory in the way of the final name: the rename fails after a complete write.
  std::filesystem::create_directories(dir / "b.txt" / "x");
  try {
    WriteFileAtomically(dir / "b.txt", "new");
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.txt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteFileAtomically(dir / "missing" / "c.txt", "x"), OutputError);
  EXPECT_EQ(Slurp(dir / "a.txt"), "old");
  EXPECT_EQ(EntryCount(dir), 2);
}

TEST(WriteFileAtomically, DevFullIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // A device is written in place (never replaced by a rename), and the full device's ENOSPC
  // is reported, never silent.
  EXPECT_THROW(WriteFileAtomically("/dev/full", std::string(1 << 16, 'x')), OutputError);
}

TEST(WriteFileAtomically, ConcurrentWritersNeverMixBytes) {
  const auto dir = FreshDir("concurrent");
  const std::string a(1 << 20, 'a');
  const std::string b(1 << 20, 'b');
  std::vector<std::thread> writers;
  for (int k = 0; k < 4; ++k) {
    writers.emplace_back([&, k] {
      for (int i = 0; i < 8; ++i) WriteFileAtomically(dir / "same.txt", k % 2 == 0 ? a : b);
    });
  }
  for (std::thread& w : writers) w.join();
  const std::string text = Slurp(dir / "same.txt");
  EXPECT_TRUE(text == a || text == b);
  EXPECT_EQ(EntryCount(dir), 1);
}

TEST(StreamingOutputFile, AppearsOnlyWhenCommitted) {
  const auto dir = FreshDir("streaming");
  WriteFileAtomically(dir / "t.csv", "old");
  {
    StreamingOutputFile file(dir / "t.csv");
    file.Write("a,");
    file.Write("b\n");
    EXPECT_EQ(Slurp(dir / "t.csv"), "old");  // half-written bytes are never under the name
    file.Commit();
    EXPECT_THROW(file.Commit(), std::logic_error);
  }
  EXPECT_EQ(Slurp(dir / "t.csv"), "a,b\n");
  EXPECT_EQ(EntryCount(dir), 1);
}

TEST(StreamingOutputFile, AnAbandonedFileLeavesTheOldOneAndNoTemporary) {
  const auto dir = FreshDir("abandoned");
  WriteFileAtomically(dir / "t.csv", "old");
  {
    StreamingOutputFile file(dir / "t.csv");
    file.Write("partial");
    EXPECT_EQ(EntryCount(dir), 2);
  }  // an error or interruption half-way
  EXPECT_EQ(Slurp(dir / "t.csv"), "old");
  EXPECT_EQ(EntryCount(dir), 1);
}

// Ctrl-C, a kill or a closed terminal ends the process with its files half-written: the
// handler removes the temporaries (two open at once here) and the signal still ends it.
TEST(StreamingOutputFile, ASignalRemovesTheOpenTemporaries) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the child runs this test afresh, up to the statement
  // A job started from a script inherits SIGINT ignored, and then no handler is installed (the
  // parent's choice is kept); start from the defaults, before the first file installs them.
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) std::signal(signal_number, SIG_DFL);
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    const auto dir = FreshDir("signal_" + std::to_string(signal_number));
    WriteFileAtomically(dir / "a.csv", "old");
    EXPECT_EXIT(
        {
          StreamingOutputFile a(dir / "a.csv");
          StreamingOutputFile b(dir / "b.csv");
          a.Write("partial");
          b.Write("partial");
          if (EntryCount(dir) != 3) std::_Exit(3);  // both temporaries are on disk
          std::raise(signal_number);
          std::_Exit(4);
        },
        ::testing::KilledBySignal(signal_number), "");
    EXPECT_EQ(EntryCount(dir), 1) << "signal " << signal_number;
    EXPECT_EQ(Slurp(dir / "a.csv"), "old");
  }
}

TEST(StreamingOutputFile, DevFullFailsByCommitAtTheLatest) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_THROW(
      {
        StreamingOutputFile file("/dev/full");
        for (int k = 0; k < 64; ++k) file.Write(std::string(1 << 16, 'x'));
        file.Commit();
      },
      OutputError);
}

TEST(InputError, NamesTheFieldWhenThereIsOne) {
  EXPECT_STREQ(InputError("robots[1].sigma", "must be >= 0").what(), "robots[1].sigma: must be >= 0");
  EXPECT_STREQ(InputError("empty trace").what(), "empty trace");
  EXPECT_EQ(InputError("a", "b").field(), "a");
  EXPECT_EQ(InputError("a", "b").problem(), "b");
}

}  // namespace
}  // namespace cuvtrack::io
