#include "harness/sim/paper_claims.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

using network::ScenarioError;
using nlohmann::json;
using namespace network::json_fields;  // NOLINT: the field readers are this file's vocabulary

constexpr std::array<std::string_view, 2> kBlockKeys = {"source", "claims"};
constexpr std::array<std::string_view, 6> kKindNames = {"value", "table", "at_most", "at_least", "ratio_at_least", "trend"};
constexpr std::array<std::string_view, 3> kDirectionNames = {"increasing", "decreasing", "flat"};
constexpr std::array<std::string_view, 2> kReasonKeys = {"text", "link"};
constexpr std::array<std::string_view, 2> kAxisValuesKeys = {"axis", "values"};
// Keys every claim may have, then each kind's own.
constexpr std::array<std::string_view, 6> kCommonKeys = {"claim", "metric", "where", "source", "statement", "reason"};
constexpr std::array<std::string_view, 3> kValueKeys = {"paper", "tolerance", "relative_tolerance"};
constexpr std::array<std::string_view, 5> kTableKeys = {"rows", "columns", "paper", "tolerance", "relative_tolerance"};
constexpr std::array<std::string_view, 1> kBoundKeys = {"threshold"};
constexpr std::array<std::string_view, 2> kRatioKeys = {"other", "factor"};
constexpr std::array<std::string_view, 4> kTrendKeys = {"axis", "direction", "min_change", "max_change"};

std::size_t AxisOf(const SweepSpec& spec, const json& key, const std::string& field) {
  const std::string name = NonEmptyString(key, field);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.axes[a].key == name) return a;
  }
  throw ScenarioError(field, "\"" + name + "\" is not an axis of the sweep");
}

std::vector<json> AxisValues(const SweepSpec& spec, std::size_t axis, const json& values, const std::string& field) {
  if (!values.is_array() || values.empty()) throw ScenarioError(field, "not a non-empty array of axis values");
  const std::vector<json>& on_axis = spec.axes[axis].values;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::find(on_axis.begin(), on_axis.end(), values[k]) == on_axis.end()) {
      throw ScenarioError(field + "[" + std::to_string(k) + "]", values[k].dump() + " is not a value of the axis");
    }
  }
  return {values.begin(), values.end()};
}

ClaimWhere ParseWhere(const json& where, const SweepSpec& spec, const std::string& field) {
  if (!where.is_object()) throw ScenarioError(field, "not an object (axis key: list of values)");
  ClaimWhere out;
  for (const auto& [key, values] : where.items()) {
    const std::size_t axis = AxisOf(spec, key, field);
    out.emplace_back(axis, AxisValues(spec, axis, values, Join(field, key)));
  }
  return out;
}

// {"axis": key, "values": [...]} of a table's rows or columns.
std::pair<std::size_t, std::vector<json>> ParseAxisValues(const json& v, const SweepSpec& spec, const std::string& field) {
  if (!v.is_object()) throw ScenarioError(field, "not an object");
  CheckKeys(v, kAxisValuesKeys, field);
  const std::size_t axis = AxisOf(spec, Require(v, "axis", field), Join(field, "axis"));
  return {axis, AxisValues(spec, axis, Require(v, "values", field), Join(field, "values"))};
}

void ParseTolerance(const json& c, PaperClaim& claim, const std::string& where) {
  const auto t = c.find("tolerance");
  const auto r = c.find("relative_tolerance");
  if (t == c.end() && r == c.end()) throw ScenarioError(where, "needs \"tolerance\" or \"relative_tolerance\" (when a value matches)");
  if (t != c.end()) claim.tolerance = NonNegative(*t, Join(where, "tolerance"));
  if (r != c.end()) claim.relative_tolerance = NonNegative(*r, Join(where, "relative_tolerance"));
}

std::vector<std::vector<double>> ParseTable(const json& v, std::size_t rows, std::size_t columns, const std::string& field) {
  if (!v.is_array() || v.size() != rows) throw ScenarioError(field, "not an array of " + std::to_string(rows) + " rows");
  std::vector<std::vector<double>> table;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::string row_field = field + "[" + std::to_string(r) + "]";
    if (!v[r].is_array() || v[r].size() != columns) throw ScenarioError(row_field, "not an array of " + std::to_string(columns) + " numbers");
    std::vector<double> row;
    for (std::size_t c = 0; c < columns; ++c) row.push_back(Number(v[r][c], row_field + "[" + std::to_string(c) + "]"));
    table.push_back(std::move(row));
  }
  return table;
}

// The keys a claim of `kind` may have: the common ones and its own.
std::vector<std::string_view> AllowedClaimKeys(ClaimKind kind) {
  std::vector<std::string_view> allowed(kCommonKeys.begin(), kCommonKeys.end());
  const auto allow = [&](auto keys) { allowed.insert(allowed.end(), keys.begin(), keys.end()); };
  switch (kind) {
    case ClaimKind::kValue: allow(kValueKeys); break;
    case ClaimKind::kTable: allow(kTableKeys); break;
    case ClaimKind::kAtMost:
    case ClaimKind::kAtLeast: allow(kBoundKeys); break;
    case ClaimKind::kRatioAtLeast: allow(kRatioKeys); break;
    case ClaimKind::kTrend: allow(kTrendKeys); break;
  }
  return allowed;
}

// "reason": {"text", "link"}, why the reproduction differs from the paper.
ClaimReason ParseReason(const json& r, const std::string& field) {
  if (!r.is_object()) throw ScenarioError(field, "not an object {\"text\", \"link\"}");
  CheckKeys(r, kReasonKeys, field);
  ClaimReason reason{NonEmptyString(Require(r, "text", field), Join(field, "text")), NonEmptyString(Require(r, "link", field), Join(field, "link"))};
  if (reason.link.find_first_of(" ()\n") != std::string::npos) throw ScenarioError(Join(field, "link"), "not a link (no spaces or parentheses)");
  return reason;
}

void ParseTableClaim(const json& c, const SweepSpec& spec, const std::string& where, PaperClaim& claim) {
  std::tie(claim.row_axis, claim.row_values) = ParseAxisValues(Require(c, "rows", where), spec, Join(where, "rows"));
  std::tie(claim.column_axis, claim.column_values) = ParseAxisValues(Require(c, "columns", where), spec, Join(where, "columns"));
  if (claim.row_axis == claim.column_axis) throw ScenarioError(Join(where, "columns.axis"), "the same axis as the rows");
  for (const auto& [axis, values] : claim.where) {
    if (axis == claim.row_axis || axis == claim.column_axis) throw ScenarioError(Join(where, "where"), "restricts a row or column axis");
  }
  claim.table = ParseTable(Require(c, "paper", where), claim.row_values.size(), claim.column_values.size(), Join(where, "paper"));
  ParseTolerance(c, claim, where);
}

void ParseTrendClaim(const json& c, const SweepSpec& spec, const std::string& where, PaperClaim& claim) {
  claim.trend_axis = AxisOf(spec, Require(c, "axis", where), Join(where, "axis"));
  if (spec.axes[claim.trend_axis].values.size() < 2) throw ScenarioError(Join(where, "axis"), "has one value: no trend");
  claim.direction = static_cast<TrendDirection>(Choice(Require(c, "direction", where), kDirectionNames, Join(where, "direction")));
  if (const auto m = c.find("max_change"); m != c.end()) claim.max_change = NonNegative(*m, Join(where, "max_change"));
  if (claim.direction == TrendDirection::kFlat) {
    if (!claim.max_change) throw ScenarioError(Join(where, "max_change"), "missing (a flat trend needs it)");
    if (c.contains("min_change")) throw ScenarioError(Join(where, "min_change"), "does not apply to a flat trend");
  } else {
    claim.min_change = NonNegative(Require(c, "min_change", where), Join(where, "min_change"));
  }
}

// The fields that only a claim of claim.kind has.
void ParseKindFields(const json& c, const SweepSpec& spec, const std::string& where, PaperClaim& claim) {
  switch (claim.kind) {
    case ClaimKind::kValue:
      claim.paper = Number(Require(c, "paper", where), Join(where, "paper"));
      ParseTolerance(c, claim, where);
      break;
    case ClaimKind::kTable: ParseTableClaim(c, spec, where, claim); break;
    case ClaimKind::kAtMost:
    case ClaimKind::kAtLeast: claim.threshold = Number(Require(c, "threshold", where), Join(where, "threshold")); break;
    case ClaimKind::kRatioAtLeast:
      claim.other = NonEmptyString(Require(c, "other", where), Join(where, "other"));
      claim.factor = Positive(Require(c, "factor", where), Join(where, "factor"));
      break;
    case ClaimKind::kTrend: ParseTrendClaim(c, spec, where, claim); break;
  }
}

PaperClaim ParseClaim(const json& c, const SweepSpec& spec, const std::string& where) {
  if (!c.is_object()) throw ScenarioError(where, "not an object");
  PaperClaim claim;
  claim.kind = static_cast<ClaimKind>(Choice(Require(c, "claim", where), kKindNames, Join(where, "claim")));
  CheckKeys(c, AllowedClaimKeys(claim.kind), where);
  claim.metric = NonEmptyString(Require(c, "metric", where), Join(where, "metric"));
  claim.source = NonEmptyString(Require(c, "source", where), Join(where, "source"));
  if (const auto w = c.find("where"); w != c.end()) claim.where = ParseWhere(*w, spec, Join(where, "where"));
  const bool numeric = claim.kind == ClaimKind::kValue || claim.kind == ClaimKind::kTable;
  if (const auto s = c.find("statement"); s != c.end()) {
    claim.statement = NonEmptyString(*s, Join(where, "statement"));
  } else if (!numeric) {
    throw ScenarioError(Join(where, "statement"), "missing (what the paper says, in our words)");
  }
  if (const auto r = c.find("reason"); r != c.end()) claim.reason = ParseReason(*r, Join(where, "reason"));
  ParseKindFields(c, spec, where, claim);
  return claim;
}

// ------------------------------------------------------------------ evaluation

// The mean of each metric per configuration, over its trials that report it.
class ConfigurationMeans {
 public:
  explicit ConfigurationMeans(const SweepOutcome& outcome) : outcome_(outcome) {
    for (std::size_t k = 0; k < outcome.trials.size(); ++k) rows_[outcome.trials[k].configuration].push_back(k);
  }
  // Configurations (in grid order) whose axis values pass `where` and `extra`.
  [[nodiscard]] std::vector<int> Select(const ClaimWhere& where, const ClaimWhere& extra = {}) const {
    std::vector<int> out;
    for (const auto& [configuration, rows] : rows_) {
      const std::vector<json>& values = outcome_.trials[rows.front()].values;
      const auto passes = [&](const ClaimWhere& w) {
        return std::all_of(w.begin(), w.end(), [&](const auto& rule) {
          return std::find(rule.second.begin(), rule.second.end(), values[rule.first]) != rule.second.end();
        });
      };
      if (passes(where) && passes(extra)) out.push_back(configuration);
    }
    return out;
  }
  [[nodiscard]] const std::vector<json>& Values(int configuration) const { return outcome_.trials[rows_.at(configuration).front()].values; }
  // Mean over the trials of `configurations` together; nullopt when none reports it.
  [[nodiscard]] std::optional<double> Mean(const std::vector<int>& configurations, const std::string& metric) const {
    double sum = 0.0;
    std::size_t n = 0;
    for (const int c : configurations) {
      for (const std::size_t k : rows_.at(c)) {
        if (const std::optional<double> x = MetricValue(outcome_.metrics[k], metric)) {
          sum += *x;
          ++n;
        }
      }
    }
    if (n == 0) return std::nullopt;
    return sum / static_cast<double>(n);
  }
  [[nodiscard]] const SweepSpec& Spec() const { return outcome_.spec; }

 private:
  const SweepOutcome& outcome_;
  std::map<int, std::vector<std::size_t>> rows_;
};

struct Row {
  std::string claim, source, paper, ours;
  bool matches = false;
  std::string tolerance;  ///< " (tolerance …)" for value rows.
  std::string reason;     ///< Shown when the row differs.
};

std::string Where(const SweepSpec& spec, const ClaimWhere& where) {
  std::string text;
  for (const auto& [axis, values] : where) {
    std::string list;
    for (const json& v : values) list += (list.empty() ? "" : ", ") + ValueText(v);
    text += (text.empty() ? "" : "; ") + spec.axes[axis].key + (values.size() == 1 ? " = " + list : " ∈ {" + list + "}");
  }
  return text;
}

std::string ConfigurationText(const SweepSpec& spec, const std::vector<json>& values, std::optional<std::size_t> skip = {}) {
  std::string text;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (skip && a == *skip) continue;
    text += (text.empty() ? "" : ", ") + spec.axes[a].key + " = " + ValueText(values[a]);
  }
  return text;
}

double Required(const ConfigurationMeans& means, const std::vector<int>& configurations, const std::string& metric,
                const std::string& field) {
  const std::optional<double> x = means.Mean(configurations, metric);
  if (!x) throw ScenarioError(field, "\"" + metric + "\" is reported by no trial of the claim's configurations (see summary.csv)");
  return *x;
}

bool WithinTolerance(const PaperClaim& claim, double ours, double paper) {
  return std::abs(ours - paper) <= std::max(claim.tolerance, claim.relative_tolerance * std::abs(paper));
}

std::string ToleranceText(const PaperClaim& claim) {
  std::string text;
  if (claim.tolerance > 0.0) text = "± " + ShortNumber(claim.tolerance);
  if (claim.relative_tolerance > 0.0) text += (text.empty() ? "± " : " or ") + ShortNumber(claim.relative_tolerance * 100.0) + " %";
  return text.empty() ? "exactly" : text;
}

std::string Subject(const PaperClaim& claim, const SweepSpec& spec, const ClaimWhere& where) {
  const std::string w = Where(spec, where);
  return "`" + claim.metric + "`" + (w.empty() ? std::string() : ", " + w);
}

void ValueRows(const PaperClaim& claim, const ConfigurationMeans& means, const std::string& field, std::vector<Row>& rows) {
  const SweepSpec& spec = means.Spec();
  const auto add = [&](const ClaimWhere& where, double paper) {
    const double ours = Required(means, means.Select(claim.where, where), claim.metric, field);
    ClaimWhere shown = claim.where;
    shown.insert(shown.end(), where.begin(), where.end());
    rows.push_back(Row{Subject(claim, spec, shown), claim.source,
                       ShortNumber(paper) + (claim.statement.empty() ? "" : " (" + claim.statement + ")"), ShortNumber(ours),
                       WithinTolerance(claim, ours, paper), {}, {}});
  };
  if (claim.kind == ClaimKind::kValue) {
    add({}, claim.paper);
    return;
  }
  for (std::size_t r = 0; r < claim.row_values.size(); ++r) {
    for (std::size_t c = 0; c < claim.column_values.size(); ++c) {
      add({{claim.row_axis, {claim.row_values[r]}}, {claim.column_axis, {claim.column_values[c]}}}, claim.table[r][c]);
    }
  }
}

// at_most, at_least, ratio_at_least: one test per configuration; ours shows the worst one.
Row PerConfigurationRow(const PaperClaim& claim, const ConfigurationMeans& means, const std::string& field) {
  const SweepSpec& spec = means.Spec();
  const std::vector<int> selected = means.Select(claim.where);
  const bool ratio = claim.kind == ClaimKind::kRatioAtLeast;
  const bool upper = claim.kind == ClaimKind::kAtMost;
  std::size_t passed = 0;
  double worst = upper ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  int worst_configuration = selected.front();
  for (const int c : selected) {
    double x = Required(means, {c}, claim.metric, field);
    if (ratio) {
      const double other = Required(means, {c}, claim.other, field);
      x = other > 0.0 ? x / other : std::numeric_limits<double>::infinity();
    }
    const bool ok = upper ? x <= claim.threshold : x >= (ratio ? claim.factor : claim.threshold);
    passed += ok ? 1 : 0;
    if (upper ? x > worst : x < worst) {
      worst = x;
      worst_configuration = c;
    }
  }
  const std::string bound = ratio ? ShortNumber(claim.factor) + " × `" + claim.other + "`"
                                  : (upper ? "≤ " : "≥ ") + ShortNumber(claim.threshold);
  const std::string worst_text = ratio ? "smallest ratio " + ShortNumber(worst) + "×" : (upper ? "largest " : "smallest ") + ShortNumber(worst);
  Row row{Subject(claim, spec, claim.where), claim.source, claim.statement + " (" + (ratio ? "≥ " : "") + bound + " in every configuration)",
          std::to_string(passed) + " of " + std::to_string(selected.size()) + " configurations; " + worst_text + " (" +
              ConfigurationText(spec, means.Values(worst_configuration)) + ")",
          passed == selected.size(), {}, {}};
  return row;
}

Row TrendRow(const PaperClaim& claim, const ConfigurationMeans& means, const std::string& field) {
  const SweepSpec& spec = means.Spec();
  const std::vector<json>& order = spec.axes[claim.trend_axis].values;
  // Groups: the selected configurations with equal values on every other axis.
  std::map<std::string, std::pair<std::vector<json>, std::map<std::size_t, int>>> groups;
  for (const int c : means.Select(claim.where)) {
    const std::vector<json>& values = means.Values(c);
    const std::size_t position = static_cast<std::size_t>(std::find(order.begin(), order.end(), values[claim.trend_axis]) - order.begin());
    auto& group = groups[ConfigurationText(spec, values, claim.trend_axis)];
    group.first = values;
    group.second[position] = c;
  }
  std::size_t passed = 0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  std::size_t counted = 0;
  for (const auto& [label, group] : groups) {
    const auto& by_position = group.second;
    if (by_position.size() < 2) continue;
    const double first = Required(means, {by_position.begin()->second}, claim.metric, field);
    const double last = Required(means, {by_position.rbegin()->second}, claim.metric, field);
    const double change = last - first;
    bool ok = false;
    switch (claim.direction) {
      case TrendDirection::kIncreasing: ok = change >= claim.min_change; break;
      case TrendDirection::kDecreasing: ok = -change >= claim.min_change; break;
      case TrendDirection::kFlat: ok = true; break;
    }
    if (claim.max_change && std::abs(change) > *claim.max_change) ok = false;
    passed += ok ? 1 : 0;
    ++counted;
    lo = std::min(lo, change);
    hi = std::max(hi, change);
  }
  const std::string& axis = spec.axes[claim.trend_axis].key;
  std::string rule;
  switch (claim.direction) {
    case TrendDirection::kIncreasing: rule = "rises by ≥ " + ShortNumber(claim.min_change); break;
    case TrendDirection::kDecreasing: rule = "falls by ≥ " + ShortNumber(claim.min_change); break;
    case TrendDirection::kFlat: rule = "changes by ≤ " + ShortNumber(*claim.max_change); break;
  }
  if (claim.max_change && claim.direction != TrendDirection::kFlat) rule += " and ≤ " + ShortNumber(*claim.max_change);
  const std::string paper = claim.statement + " (from the first to the last " + axis + ", " + rule + " in every group)";
  if (counted == 0) return Row{Subject(claim, spec, claim.where), claim.source, paper, "no group with two values of " + axis, false, {}, {}};
  return Row{Subject(claim, spec, claim.where) + " along " + axis, claim.source, paper,
             std::to_string(passed) + " of " + std::to_string(counted) + " groups; change " + ShortNumber(lo) + " to " + ShortNumber(hi),
             passed == counted, {}, {}};
}

std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::optional<PaperBlock> ParsePaperBlock(const json& document, const SweepSpec& spec) {
  const auto it = document.find("paper");
  if (it == document.end()) return std::nullopt;
  const json& v = *it;
  if (!v.is_object()) throw ScenarioError("paper", "not an object");
  CheckKeys(v, kBlockKeys, "paper");
  PaperBlock block;
  block.source = NonEmptyString(Require(v, "source", "paper"), "paper.source");
  const json& claims = Require(v, "claims", "paper");
  if (!claims.is_array() || claims.empty()) throw ScenarioError("paper.claims", "not a non-empty array");
  for (std::size_t k = 0; k < claims.size(); ++k) block.claims.push_back(ParseClaim(claims[k], spec, "paper.claims[" + std::to_string(k) + "]"));
  return block;
}

std::string ComparisonPage(const PaperBlock& block, const SweepOutcome& outcome, const std::string& name) {
  const ConfigurationMeans means(outcome);
  std::vector<Row> rows;
  for (std::size_t k = 0; k < block.claims.size(); ++k) {
    const PaperClaim& claim = block.claims[k];
    const std::string field = "paper.claims[" + std::to_string(k) + "].metric";
    const std::size_t before = rows.size();
    switch (claim.kind) {
      case ClaimKind::kValue:
      case ClaimKind::kTable: ValueRows(claim, means, field, rows); break;
      case ClaimKind::kAtMost:
      case ClaimKind::kAtLeast:
      case ClaimKind::kRatioAtLeast: rows.push_back(PerConfigurationRow(claim, means, field)); break;
      case ClaimKind::kTrend: rows.push_back(TrendRow(claim, means, field)); break;
    }
    const std::string reason = claim.reason ? "[" + claim.reason->text + "](" + claim.reason->link + ")" : "reason not recorded yet";
    const std::string tolerance = claim.kind == ClaimKind::kValue || claim.kind == ClaimKind::kTable ? " (tolerance " + ToleranceText(claim) + ")" : "";
    for (std::size_t r = before; r < rows.size(); ++r) {
      rows[r].tolerance = tolerance;
      rows[r].reason = reason;
    }
  }
  std::size_t trials = 0;
  std::map<int, int> per_configuration;
  for (const SweepTrial& t : outcome.trials) ++per_configuration[t.configuration];
  for (const auto& [c, n] : per_configuration) trials = std::max<std::size_t>(trials, static_cast<std::size_t>(n));
  const std::size_t matching = static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.matches; }));
  std::ostringstream md;
  md << "**" << name << "** against the paper (" << block.source << "): " << matching << " of " << rows.size()
     << " rows match. Ours: mean over " << trials << " trial" << (trials == 1 ? "" : "s") << " per configuration, "
     << outcome.trials.size() << " trials in all. Generated by `cuv sweep` (comparison.md); edit the scenario's \"paper\" block, not this table.\n\n";
  md << "| claim | source | paper | ours | verdict |\n|---|---|---|---|---|\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string verdict = (rows[r].matches ? "matches" : "differs") + rows[r].tolerance + (rows[r].matches ? "" : ": " + rows[r].reason);
    md << "| " << Cell(rows[r].claim) << " | " << Cell(rows[r].source) << " | " << Cell(rows[r].paper) << " | " << Cell(rows[r].ours)
       << " | " << Cell(verdict) << " |\n";
  }
  return md.str();
}

}  // namespace cuvtrack::sim
