#include "harness/sim/paper_claims.h"

#include <string>

#include <gtest/gtest.h>

#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

using nlohmann::json;

// A 2 × 3 grid (method × robots.count) with one trial each and chosen metrics, so every
// verdict is known in advance: osp falls with the team for cuv only, dip is flat.
SweepOutcome Outcome() {
  SweepOutcome o;
  o.spec.axes = {SweepAxis{"method", {"cuv", "baseline"}}, SweepAxis{"robots.count", {20, 30, 40}}};
  const double osp[2][3] = {{0.9, 0.8, 0.6}, {0.9, 0.9, 0.9}};
  int c = 0;
  for (int m = 0; m < 2; ++m) {
    for (int r = 0; r < 3; ++r, ++c) {
      for (int k = 0; k < 2; ++k) {  // two trials; the second's osp 0.1 higher
        SweepTrial t;
        t.configuration = c;
        t.trial = k;
        t.values = {o.spec.axes[0].values[m], o.spec.axes[1].values[r]};
        o.trials.push_back(t);
        o.metrics.push_back(json{{"osp", osp[m][r] + 0.1 * k}, {"dip", 0.3}, {"collisions", m == 0 ? 0 : 10 * (r + 1)}});
      }
    }
  }
  return o;
}

json Document(const json& claims) { return json{{"paper", {{"source", "test grid"}, {"claims", claims}}}}; }

std::string Page(const json& claims) {
  const SweepOutcome o = Outcome();
  const std::optional<PaperBlock> block = ParsePaperBlock(Document(claims), o.spec);
  EXPECT_TRUE(block.has_value());
  return ComparisonPage(*block, o, "grid");
}

// The verdict cell (the last) of table row `row`.
std::string Verdict(const std::string& page, std::size_t row) {
  std::size_t at = page.find("|---|---|---|---|---|\n");
  for (std::size_t k = 0; k <= row; ++k) at = page.find('\n', at) + 1;
  const std::string line = page.substr(at, page.find('\n', at) - at);
  const std::size_t last = line.rfind(" |");
  const std::size_t before = line.rfind("| ", last - 1);
  return line.substr(before + 2, last - before - 2);
}

TEST(PaperClaims, TableCellsAreComparedWithinTheirTolerance) {
  const json claims = json::parse(R"([{"claim": "table", "metric": "collisions", "source": "Table X",
      "rows": {"axis": "method", "values": ["baseline"]}, "columns": {"axis": "robots.count", "values": [20, 30, 40]},
      "paper": [[10, 40, 60]], "relative_tolerance": 0.4,
      "reason": {"text": "counted differently", "link": "RESULTS.md#x"}}])");
  const std::string page = Page(claims);
  EXPECT_NE(page.find("1 of 3 rows match"), std::string::npos) << page;  // 20 vs 40 (±16) and 30 vs 60 (±24) differ
  EXPECT_EQ(Verdict(page, 0), "matches (tolerance ± 40 %)") << page;
  EXPECT_EQ(Verdict(page, 1), "differs (tolerance ± 40 %): [counted differently](RESULTS.md#x)") << page;
  EXPECT_NE(page.find("`collisions`, method = baseline; robots.count = 30 | Table X | 40 | 20 |"), std::string::npos) << page;
  EXPECT_NE(page.find("mean over 2 trials per configuration, 12 trials in all"), std::string::npos) << page;
}

TEST(PaperClaims, BoundsRatiosAndTrendsHaveTheirVerdicts) {
  const json claims = json::parse(R"([
    {"claim": "at_most", "metric": "collisions", "threshold": 0, "where": {"method": ["cuv"]}, "source": "S", "statement": "none"},
    {"claim": "at_most", "metric": "collisions", "threshold": 0, "source": "S", "statement": "none anywhere"},
    {"claim": "ratio_at_least", "metric": "osp", "other": "dip", "factor": 2, "source": "S", "statement": "2x"},
    {"claim": "ratio_at_least", "metric": "osp", "other": "dip", "factor": 3, "source": "S", "statement": "3x"},
    {"claim": "trend", "metric": "osp", "axis": "robots.count", "direction": "decreasing", "min_change": 0.2,
     "where": {"method": ["cuv"]}, "source": "S", "statement": "falls"},
    {"claim": "trend", "metric": "osp", "axis": "robots.count", "direction": "decreasing", "min_change": 0.2,
     "source": "S", "statement": "falls for both"},
    {"claim": "trend", "metric": "dip", "axis": "robots.count", "direction": "flat", "max_change": 0.01, "source": "S", "statement": "flat"},
    {"claim": "trend", "metric": "osp", "axis": "robots.count", "direction": "decreasing", "min_change": 0.1, "max_change": 0.2,
     "where": {"method": ["cuv"]}, "source": "S", "statement": "falls a little"},
    {"claim": "value", "metric": "osp", "paper": 0.85, "tolerance": 0.01, "where": {"method": ["baseline"], "robots.count": [20, 30]},
     "source": "S"}])");
  const std::string page = Page(claims);
  EXPECT_EQ(Verdict(page, 0), "matches");
  EXPECT_EQ(Verdict(page, 1).rfind("differs: reason not recorded yet", 0), 0u) << page;
  EXPECT_EQ(Verdict(page, 2), "matches");  // smallest ratio 0.65 / 0.3
  EXPECT_EQ(Verdict(page, 3).rfind("differs", 0), 0u);
  EXPECT_EQ(Verdict(page, 4), "matches");  // cuv: 0.95 → 0.65
  EXPECT_EQ(Verdict(page, 5).rfind("differs", 0), 0u);  // the baseline is flat
  EXPECT_NE(page.find("1 of 2 groups; change -0.3 to 0"), std::string::npos) << page;
  EXPECT_EQ(Verdict(page, 6), "matches");
  EXPECT_EQ(Verdict(page, 7).rfind("differs", 0), 0u);  // a fall of 0.3 exceeds max_change
  EXPECT_EQ(Verdict(page, 8), "differs (tolerance ± 0.01): reason not recorded yet");  // mean 0.95
  EXPECT_NE(page.find("3 of 6 configurations; largest 30 (method = baseline, robots.count = 40)"), std::string::npos) << page;
}

TEST(PaperClaims, BadBlocksAreNamedAndAbsentMetricsRefused) {
  const SweepOutcome o = Outcome();
  EXPECT_FALSE(ParsePaperBlock(json::object(), o.spec).has_value());
  const auto expect_error = [&](const std::string& claim, const std::string& needle) {
    try {
      static_cast<void>(ParsePaperBlock(Document(json::array({json::parse(claim)})), o.spec));
      ADD_FAILURE() << "accepted " << claim;
    } catch (const network::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"claim": "guess", "metric": "osp", "source": "S"})", "paper.claims[0].claim");
  expect_error(R"({"claim": "value", "metric": "osp", "source": "S", "paper": 1})", "needs \"tolerance\"");
  expect_error(R"({"claim": "value", "metric": "osp", "source": "S", "paper": 1, "tolerance": 1, "factor": 2})", "factor");
  expect_error(R"({"claim": "at_most", "metric": "osp", "source": "S", "threshold": 1})", "statement: missing");
  expect_error(R"({"claim": "at_most", "metric": "osp", "source": "S", "statement": "x", "threshold": 1,
                   "where": {"robots.count": [25]}})", "paper.claims[0].where.robots.count[0]: 25 is not a value of the axis");
  expect_error(R"({"claim": "at_most", "metric": "osp", "source": "S", "statement": "x", "threshold": 1,
                   "where": {"targets.count": [10]}})", "\"targets.count\" is not an axis of the sweep");
  expect_error(R"({"claim": "table", "metric": "osp", "source": "S", "tolerance": 1,
                   "rows": {"axis": "method", "values": ["cuv"]}, "columns": {"axis": "robots.count", "values": [20, 30]},
                   "paper": [[1]]})", "paper.claims[0].paper[0]: not an array of 2 numbers");
  expect_error(R"({"claim": "trend", "metric": "osp", "source": "S", "statement": "x", "axis": "method", "direction": "flat"})",
               "max_change: missing");
  expect_error(R"({"claim": "at_most", "metric": "osp", "source": "S", "statement": "x", "threshold": 1,
                   "reason": {"text": "t", "link": "a b"}})", "reason.link: not a link");
  const std::optional<PaperBlock> block = ParsePaperBlock(
      Document(json::parse(R"([{"claim": "at_most", "metric": "ospa_mean", "source": "S", "statement": "x", "threshold": 1}])")), o.spec);
  ASSERT_TRUE(block.has_value());
  EXPECT_THROW(static_cast<void>(ComparisonPage(*block, o, "grid")), network::ScenarioError);
}

// The shipped experiment scenarios' claims parse (strictly) against their own grids, and a
// "paper" block never changes a trial key: editing a claim reruns no trial.
TEST(PaperClaims, ShippedBlocksParseAndLeaveTrialKeysAlone) {
  int blocks = 0;
  for (const char* name : {"table2_baseline.json", "table2_cuv.json", "fig9_coverage.json", "fig11_ospa_static.json",
                           "fig11_ospa_dynamic.json", "fig11_ospa_dynamic_baseline.json"}) {
    const json document = network::ParseStrictJson(network::ReadTextFile(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/" + name));
    const std::optional<PaperBlock> block = ParsePaperBlock(document, ParseSweepSpec(document));
    ASSERT_TRUE(block.has_value()) << name;
    EXPECT_FALSE(block->claims.empty()) << name;
    ++blocks;
    json without = document;
    without.erase("paper");
    without["sweep"]["trials"] = 1;
    json with = without;
    with["paper"] = document["paper"];
    EXPECT_EQ(ExpandSweep(with).front().key, ExpandSweep(without).front().key) << name;
  }
  EXPECT_EQ(blocks, 6);
}

}  // namespace
}  // namespace cuvtrack::sim
