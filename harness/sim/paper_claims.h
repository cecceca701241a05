#pragma once
/// @file
/// The paper's results next to ours: a scenario's optional "paper" block states what the
/// paper prints (table cells) or says in its text (a bound, a ratio, a trend), each with its
/// source, and `cuv sweep` writes comparison.md from the sweep's trials: per claim the
/// paper's value, ours, and a verdict (matches / differs, with the recorded reason linked).
///
/// @code{.json}
/// "paper": {"source": "Table 2 (collisions per trial, the baseline, one trial per cell)",
///   "claims": [
///     {"claim": "table", "metric": "collisions", "source": "Table 2",
///      "rows": {"axis": "robots.sigma", "values": [0.1, 0.2]},
///      "columns": {"axis": "robots.count", "values": [10, 20]},
///      "paper": [[3, 115], [7, 87]], "relative_tolerance": 0.5,
///      "reason": {"text": "overlap entries of jittering pairs", "link": "../docs/findings.md#deviations-from-the-paper-and-what-the-property-suites-found"}},
///     {"claim": "at_most", "metric": "ospa_mean", "threshold": 0.5,
///      "where": {"robots.count": [20], "targets.count": [10, 15]},
///      "source": "Sec. 5.2.1", "statement": "OSPA close to 0 when robots outnumber targets"},
///     {"claim": "ratio_at_least", "metric": "osp", "other": "dip", "factor": 2, …},
///     {"claim": "trend", "metric": "osp", "axis": "robots.sigma", "direction": "decreasing",
///      "min_change": 0.05, "where": {"method": ["cuv"]}, …}]}
/// @endcode
///
/// Claims, with m̄(c) the mean of the metric over the trials of configuration c and C the
/// configurations selected by "where" (axis key → list of allowed values; all when absent):
/// - `value`:  x̄ = mean over the trials of C; matches iff |x̄ − paper| ≤ max(tol, rel·|paper|).
/// - `table`:  one `value` claim per cell (row axis value × column axis value), within C.
/// - `at_most` / `at_least`: m̄(c) ≤ threshold (≥) for every c in C.
/// - `ratio_at_least`: m̄(c) ≥ factor · ō(c) for every c in C (ō: the "other" metric).
/// - `trend`: C grouped by every axis but `axis`; per group Δ = m̄(last value) − m̄(first
///   value) along the axis's order. `increasing`: Δ ≥ min_change in every group;
///   `decreasing`: −Δ ≥ min_change; `flat`: |Δ| ≤ max_change. `max_change` also bounds
///   |Δ| for the other two when given.
/// Parsing is strict (unknown keys, an axis the sweep lacks, a value not on its axis, a table
/// of the wrong shape are errors naming the field). The block never enters a trial key:
/// editing claims reruns no trial.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/sim/sweep.h"

namespace cuvtrack::sim {

/// Why ours differs, where it is explained: a markdown link, relative to scenarios/ (where
/// RESULTS.md, which stitches the comparison pages together, lives).
struct ClaimReason {
  std::string text;
  std::string link;
};

/// Allowed values per axis (indices into SweepSpec::axes); an axis not listed is free.
using ClaimWhere = std::vector<std::pair<std::size_t, std::vector<nlohmann::json>>>;

/// What kind of statement a claim is (see the file comment).
enum class ClaimKind { kValue, kTable, kAtMost, kAtLeast, kRatioAtLeast, kTrend };

/// Direction of a `trend` claim.
enum class TrendDirection { kIncreasing, kDecreasing, kFlat };

/// One claim of the paper, parsed.
struct PaperClaim {
  ClaimKind kind = ClaimKind::kValue;
  std::string metric;
  ClaimWhere where;
  std::string source;     ///< Where in the paper, e.g. "Table 2", "Sec. 5.1.2, Fig. 9".
  std::string statement;  ///< The paper's statement in our words (bounds, ratios, trends).
  std::optional<ClaimReason> reason;
  // value / table
  double paper = 0.0;
  double tolerance = 0.0;
  double relative_tolerance = 0.0;
  std::size_t row_axis = 0, column_axis = 0;
  std::vector<nlohmann::json> row_values, column_values;
  std::vector<std::vector<double>> table;
  // at_most / at_least
  double threshold = 0.0;
  // ratio_at_least
  std::string other;
  double factor = 1.0;
  // trend
  std::size_t trend_axis = 0;
  TrendDirection direction = TrendDirection::kFlat;
  double min_change = 0.0;
  std::optional<double> max_change;
};

/// The "paper" block.
struct PaperBlock {
  std::string source;
  std::vector<PaperClaim> claims;
};

/// Parses the "paper" block of a scenario with the sweep `spec`; nullopt when there is none.
/// Throws network::ScenarioError naming the field, e.g. "paper.claims[2].where.robots.count[0]:
/// 25 is not a value of the axis".
[[nodiscard]] std::optional<PaperBlock> ParsePaperBlock(const nlohmann::json& document, const SweepSpec& spec);

/// comparison.md of a finished grid: a header (scenario, source, trials per configuration)
/// and one row per claim (per cell for tables): claim, source, paper, ours, verdict. Throws
/// network::ScenarioError when a claim's metric is reported by no selected trial.
[[nodiscard]] std::string ComparisonPage(const PaperBlock& block, const SweepOutcome& outcome, const std::string& name);

}  // namespace cuvtrack::sim
