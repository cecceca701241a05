#include "harness/sim/sweep_merge.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "harness/io/output_file.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

namespace fs = std::filesystem;

// Four configurations × two trials of a 3-step tracking run: milliseconds each.
nlohmann::json Grid() {
  return nlohmann::json::parse(R"({
    "name": "merge_grid", "environment": {"width": 12, "height": 12}, "duration": 3, "seed": 9, "task": "tracking",
    "robots": {"count": 3, "placement": "random", "sigma": 0.1}, "targets": {"count": 2},
    "filter": {"sensor_range": 3},
    "sweep": {"trials": 2,
              "axes": [{"key": "robots.count", "values": [2, 3]},
                       {"key": "method", "values": ["cuv", "baseline"]}]}})");
}

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cuvtrack_sweep_merge_" + name);
  fs::remove_all(dir);
  return dir;
}

// What `cuv sweep --shard I/N --out DIR` does: the manifest, then the shard's trials.
SweepOutcome RunShard(const nlohmann::json& document, const fs::path& dir, SweepShard shard) {
  fs::create_directories(dir);
  io::WriteFileAtomically(dir / "sweep.json", ManifestText(MakeManifest("merge_grid", document, ParseSweepSpec(document).trials)));
  SweepOptions options;
  options.out_dir = dir.string();
  options.shard = shard;
  return RunSweep(document, options);
}

void ExpectInputError(const std::vector<fs::path>& dirs, const std::string& needle) {
  try {
    static_cast<void>(MergeSweeps(dirs));
    ADD_FAILURE() << "merged; expected an error with \"" << needle << "\"";
  } catch (const network::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SweepShard, ParsesIOfNStrictly) {
  const SweepShard s = ParseSweepShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.Text(), "2/5");
  EXPECT_TRUE(s.Holds(7));
  EXPECT_FALSE(s.Holds(8));
  EXPECT_EQ(ParseSweepShard("0/1").count, 1);
  for (const char* bad : {"", "3", "5/5", "6/5", "1/0", "-1/2", "+1/2", "01/2", "1/02", " 1/2", "1/2 ", "1//2", "a/b", "0x1/2",
                          "1.0/2", "1/2/3", "1/1000000000"}) {
    try {
      static_cast<void>(ParseSweepShard(bad));
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const network::ScenarioError& e) {
      EXPECT_EQ(e.field(), "--shard") << bad;
      EXPECT_NE(std::string(e.what()).find(std::string("\"") + bad + "\""), std::string::npos) << e.what();
    }
  }
}

TEST(SweepMerge, ShardsPartitionTheGridAndMergeToOneRun) {
  const fs::path whole = Fresh("whole");
  const fs::path a = Fresh("a");
  const fs::path b = Fresh("b");
  const fs::path c = Fresh("c");
  SweepOptions options;
  options.out_dir = whole.string();
  const SweepOutcome one = RunSweep(Grid(), options);
  std::set<std::string> seen;
  std::size_t ran = 0;
  for (int i = 0; i < 3; ++i) {
    const SweepOutcome shard = RunShard(Grid(), std::vector<fs::path>{a, b, c}[i], SweepShard{i, 3});
    for (const SweepTrial& t : shard.trials) EXPECT_TRUE(seen.insert(t.name).second) << t.name << " in two shards";
    ran += shard.trials.size();
  }
  EXPECT_EQ(ran, one.trials.size());
  EXPECT_EQ(seen.size(), one.trials.size());
  // Order of the directories and overlap do not matter.
  const MergedSweep merged = MergeSweeps({c, a, b, a});
  EXPECT_EQ(merged.manifest.name, "merge_grid");
  EXPECT_EQ(SummaryCsv(merged.outcome), SummaryCsv(one));
  EXPECT_EQ(SummaryTable(merged.outcome, {"ospa_mean"}), SummaryTable(one, {"ospa_mean"}));

  // A shard missing: its trials are named.
  ExpectInputError({a, b}, "2 of 8 trials are in none of the directories");
  ExpectInputError({a, b}, ": robots.count=2__method=baseline__trial0, robots.count=3__method=cuv__trial1");
  // Two copies of a trial that disagree.
  const fs::path file = b / "trials" / "robots.count=2__method=cuv__trial1" / "metrics.json";
  nlohmann::json tampered = nlohmann::json::parse(network::ReadTextFile(file.string()));
  const fs::path copy = Fresh("copy");
  fs::create_directories(copy / "trials" / "robots.count=2__method=cuv__trial1");
  fs::copy_file(a / "sweep.json", copy / "sweep.json");
  tampered["ospa_mean"] = 123.0;
  std::ofstream(copy / "trials" / "robots.count=2__method=cuv__trial1" / "metrics.json") << tampered.dump(2);
  ExpectInputError({a, b, c, copy}, "differs between");
  // A torn copy.
  std::ofstream(copy / "trials" / "robots.count=2__method=cuv__trial1" / "metrics.json") << "{\"ospa";
  ExpectInputError({a, b, c, copy}, "not a complete metrics.json");
  for (const fs::path& d : {whole, a, b, c, copy}) fs::remove_all(d);
}

TEST(SweepMerge, RefusesShardsOfAnotherGrid) {
  const fs::path a = Fresh("other_a");
  const fs::path b = Fresh("other_b");
  const fs::path none = Fresh("other_none");
  static_cast<void>(RunShard(Grid(), a, SweepShard{0, 2}));
  nlohmann::json edited = Grid();
  edited["duration"] = 4;
  static_cast<void>(RunShard(edited, b, SweepShard{1, 2}));
  ExpectInputError({a, b}, "the scenario documents differ");
  // Trials of another scenario under a manifest that claims this one.
  fs::copy_file(a / "sweep.json", b / "sweep.json", fs::copy_options::overwrite_existing);
  ExpectInputError({a, b}, "computed from another scenario or tool version");
  // Another tool version.
  nlohmann::json manifest = nlohmann::json::parse(network::ReadTextFile((a / "sweep.json").string()));
  manifest["tool"] = "cuv 0.0.0-other";
  std::ofstream(b / "sweep.json") << manifest.dump();
  ExpectInputError({a, b}, "written by cuv 0.0.0-other");
  ExpectInputError({b, a}, "written by cuv 0.0.0-other, this is cuv");
  // Not a sweep directory at all, and a malformed manifest.
  ExpectInputError({a, none}, "not a sweep output directory");
  manifest.erase("trials");
  std::ofstream(b / "sweep.json") << manifest.dump();
  ExpectInputError({a, b}, "trials: missing");
  for (const fs::path& d : {a, b, none}) fs::remove_all(d);
}

}  // namespace
}  // namespace cuvtrack::sim
