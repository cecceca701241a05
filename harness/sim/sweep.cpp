#include "harness/sim/sweep.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "harness/io/decimal.h"
#include "harness/io/input_file.h"
#include "harness/io/output_file.h"
#include "harness/io/run_failure.h"
#include "harness/network/draws.h"
#include "harness/network/strict_json.h"
#include "harness/sim/trial.h"

namespace cuvtrack::sim {
namespace {

using network::ScenarioError;
using nlohmann::json;
using namespace network::json_fields;  // NOLINT: the field readers are this file's vocabulary

constexpr std::array<std::string_view, 3> kSweepKeys = {"trials", "axes", "plots"};
constexpr std::array<std::string_view, 2> kAxisKeys = {"key", "values"};
constexpr std::array<std::string_view, 5> kPlotKeys = {"name", "metrics", "x", "series", "panels"};

std::vector<std::string> Texts(const json& value, const std::string& field) {
  if (!value.is_array()) throw ScenarioError(field, "not an array of strings");
  std::vector<std::string> texts;
  for (std::size_t k = 0; k < value.size(); ++k) texts.push_back(NonEmptyString(value[k], field + "[" + std::to_string(k) + "]"));
  return texts;
}

// A CSV field, quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string FormatNumber(double x) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.10g", x);
  return buffer.data();
}

// Characters that are safe in a file name on every system we care about.
std::string Safe(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-' || c == '_' || c == '=';
    out += ok ? c : '_';
  }
  return out;
}

std::uint64_t BaseSeed(const json& document) {
  const auto it = document.find("seed");
  return it != document.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 1;
}

// metrics.json of an earlier run of the same trial (same key), if complete.
std::optional<json> Reusable(const std::filesystem::path& path, const SweepTrial& trial) {
  std::optional<json> metrics = ReadTrialMetrics(path);
  if (metrics && TrialField(*metrics, "sweep_trial") == trial.name && TrialField(*metrics, "trial_key") == trial.key) {
    return metrics;
  }
  return std::nullopt;
}

// A plain decimal integer of at most 9 digits (io::ParseDecimal).
std::optional<int> PlainDecimal(std::string_view text) {
  const std::optional<std::uint64_t> value = io::ParseDecimal(text, 999'999'999);
  if (!value) return std::nullopt;
  return static_cast<int>(*value);
}

}  // namespace

std::string TrialKey(const json& configured, std::uint64_t seed) {
  const std::string text = std::string("cuv ") + CUVTRACK_VERSION + "\n" + configured.dump() + "\nseed " + std::to_string(seed);
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;  // FNV prime
  }
  std::array<char, 17> hex{};
  std::snprintf(hex.data(), hex.size(), "%016llx", static_cast<unsigned long long>(hash));
  return hex.data();
}

std::string NonEmptyString(const json& value, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty()) throw ScenarioError(field, "not a non-empty string");
  return value.get<std::string>();
}

std::string ShortNumber(double x) { return FormatNumber(std::round(x * 1000.0) / 1000.0); }

std::string ValueText(const json& value) {
  if (value.is_number()) return FormatNumber(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_array()) {
    std::string text;
    for (const json& v : value) text += (text.empty() ? "" : "-") + ValueText(v);
    return text;
  }
  return value.dump();
}

SweepSpec ParseSweepSpec(const json& document) {
  const auto it = document.find("sweep");
  if (it == document.end()) throw ScenarioError("sweep", "missing (this scenario has no trial grid)");
  const json& v = *it;
  if (!v.is_object()) throw ScenarioError("sweep", "not an object");
  CheckKeys(v, kSweepKeys, "sweep");
  SweepSpec spec;
  if (const auto t = v.find("trials"); t != v.end()) {
    spec.trials = Integer(*t, "sweep.trials", 1, kMaxSweepTrials);
  }
  const json& axes = Require(v, "axes", "sweep");
  if (!axes.is_array() || axes.empty()) throw ScenarioError("sweep.axes", "not a non-empty array");
  std::set<std::string> keys;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string where = "sweep.axes[" + std::to_string(a) + "]";
    if (!axes[a].is_object()) throw ScenarioError(where, "not an object");
    CheckKeys(axes[a], kAxisKeys, where);
    SweepAxis axis{NonEmptyString(Require(axes[a], "key", where), where + ".key"), {}};
    if (axis.key == "seed" || axis.key == "sweep") throw ScenarioError(where + ".key", "cannot be swept");
    if (!keys.insert(axis.key).second) throw ScenarioError(where + ".key", "repeated axis \"" + axis.key + "\"");
    const json& values = Require(axes[a], "values", where);
    if (!values.is_array() || values.empty()) throw ScenarioError(where + ".values", "not a non-empty array");
    axis.values.assign(values.begin(), values.end());
    spec.axes.push_back(std::move(axis));
  }
  if (const auto p = v.find("plots"); p != v.end()) {
    if (!p->is_array()) throw ScenarioError("sweep.plots", "not an array");
    for (std::size_t k = 0; k < p->size(); ++k) {
      const std::string where = "sweep.plots[" + std::to_string(k) + "]";
      const json& q = (*p)[k];
      if (!q.is_object()) throw ScenarioError(where, "not an object");
      CheckKeys(q, kPlotKeys, where);
      const std::string plot_name = NonEmptyString(Require(q, "name", where), where + ".name");
      // It names files in the output directory: no separators, no "..", nothing hidden.
      if (plot_name != Safe(plot_name) || plot_name.front() == '.') {
        throw ScenarioError(where + ".name", "must be letters, digits, '-', '_', '=' or '.' and not start with '.' (it names a file)");
      }
      SweepPlot plot{plot_name, Texts(Require(q, "metrics", where), where + ".metrics"),
                     NonEmptyString(Require(q, "x", where), where + ".x"), std::nullopt, {}};
      if (plot.metrics.empty()) throw ScenarioError(where + ".metrics", "empty");
      if (const auto s = q.find("series"); s != q.end()) plot.series = NonEmptyString(*s, where + ".series");
      if (const auto s = q.find("panels"); s != q.end()) plot.panels = Texts(*s, where + ".panels");
      if (plot.series && plot.metrics.size() > 1) throw ScenarioError(where, "either several metrics or a series axis");
      std::vector<std::string> used = plot.panels;
      used.push_back(plot.x);
      if (plot.series) used.push_back(*plot.series);
      for (const std::string& key : used) {
        if (!keys.contains(key)) throw ScenarioError(where, "\"" + key + "\" is not an axis of the sweep");
      }
      spec.plots.push_back(std::move(plot));
    }
  }
  return spec;
}

json WithValue(json document, const std::string& key, const json& value) {
  json* node = &document;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw ScenarioError(key, "not a dotted scenario key");
    if (!node->is_object()) throw ScenarioError(key, "\"" + part + "\" is not inside an object");
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return document;
    }
    node = &(*node)[part];
    if (node->is_null()) *node = json::object();
    start = dot + 1;
  }
}

std::vector<SweepTrial> ExpandSweep(const json& document, std::optional<int> trials_override) {
  const SweepSpec spec = ParseSweepSpec(document);
  const int trials = trials_override.value_or(spec.trials);
  if (trials < 1 || trials > kMaxSweepTrials) throw ScenarioError("--trials", "must be in [1, " + std::to_string(kMaxSweepTrials) + "]");
  json base = document;
  base.erase("sweep");
  base.erase("paper");  // the paper's claims judge the trials; they never change one
  const std::uint64_t seed = BaseSeed(document);
  std::size_t configurations = 1;
  for (const SweepAxis& axis : spec.axes) {
    configurations *= axis.values.size();
    // Checked per axis, so the product cannot overflow before it is caught.
    if (configurations * static_cast<std::size_t>(trials) > kMaxSweepTrials) {
      throw ScenarioError("sweep", "more than " + std::to_string(kMaxSweepTrials) + " trials (configurations × trials)");
    }
  }
  std::vector<SweepTrial> out;
  std::map<std::string, std::size_t> configuration_of_name;
  for (std::size_t c = 0; c < configurations; ++c) {
    // Mixed radix, first axis slowest.
    std::vector<json> values(spec.axes.size());
    std::size_t rest = c;
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      values[a] = spec.axes[a].values[rest % spec.axes[a].values.size()];
      rest /= spec.axes[a].values.size();
    }
    json configured = base;
    std::string name;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      configured = WithValue(std::move(configured), spec.axes[a].key, values[a]);
      name += Safe(spec.axes[a].key + "=" + ValueText(values[a])) + "__";
    }
    // Trials of two configurations must never share a directory (values that print alike,
    // e.g. 0.1 and 0.10000000001, or "a/b" and "a_b").
    if (const auto [it, fresh] = configuration_of_name.emplace(name, c); !fresh) {
      throw ScenarioError("sweep.axes", "configurations " + std::to_string(it->second) + " and " + std::to_string(c) +
                                            " have the same trial name \"" + name + "\" (axis values that print alike)");
    }
    SimScenario scenario;
    try {
      scenario = ParseSimScenarioJson(configured);
    } catch (const ScenarioError& e) {
      std::string where;
      for (std::size_t a = 0; a < spec.axes.size(); ++a) where += (a ? ", " : "") + spec.axes[a].key + " = " + ValueText(values[a]);
      throw ScenarioError("sweep (" + where + ")", e.what());
    }
    for (int k = 0; k < trials; ++k) {
      SweepTrial t{static_cast<int>(c), k, values, name + "trial" + std::to_string(k), scenario, {}};
      t.scenario.seed = network::Mix64(seed + static_cast<std::uint64_t>(k));
      t.key = TrialKey(configured, t.scenario.seed);
      out.push_back(std::move(t));
    }
  }
  return out;
}

std::filesystem::path TrialFile(const std::filesystem::path& out_dir, const SweepTrial& trial) {
  return out_dir / "trials" / trial.name / "metrics.json";
}

std::optional<json> ReadTrialMetrics(const std::filesystem::path& path) {
  if (!io::IsRegularFile(path.string())) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  try {
    json metrics = json::parse(text.str());
    if (metrics.is_object()) return metrics;
  } catch (const json::exception&) {
  }
  return std::nullopt;
}

std::optional<std::string> TrialField(const json& metrics, const char* key) {
  const auto it = metrics.find(key);
  if (it == metrics.end() || !it->is_string()) return std::nullopt;
  return it->get<std::string>();
}

SweepShard ParseSweepShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto bad = [&](const std::string& why) { return ScenarioError("--shard", why + ", got \"" + text + "\""); };
  if (slash == std::string::npos) throw bad("expected I/N (shard I of N, 0 <= I < N)");
  const std::optional<int> index = PlainDecimal(std::string_view(text).substr(0, slash));
  const std::optional<int> count = PlainDecimal(std::string_view(text).substr(slash + 1));
  if (!index || !count) throw bad("expected I/N with I and N plain decimal integers");
  if (*count < 1 || *count > kMaxSweepShards) throw bad("N must be in [1, " + std::to_string(kMaxSweepShards) + "]");
  if (*index >= *count) throw bad("I must be in [0, N)");
  return SweepShard{*index, *count};
}

namespace {

// A sweep whose trials may see faults (a scenario "faults" or an axis over it or "retransmit")
// also reports what they cost: the degraded robot-epochs and the messages sent again.
bool ReportsFaults(const json& document, const SweepSpec& spec) {
  if (document.contains("faults")) return true;
  return std::any_of(spec.axes.begin(), spec.axes.end(), [](const SweepAxis& a) { return a.key == "faults" || a.key == "retransmit"; });
}

// The trials of the sweep that the shard holds, in sweep order.
std::vector<SweepTrial> ShardTrials(const json& document, const SweepOptions& options) {
  std::vector<SweepTrial> all = ExpandSweep(document, options.trials);
  std::vector<SweepTrial> held;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (options.shard.Holds(k)) held.push_back(std::move(all[k]));
  }
  return held;
}

// Runs one trial and writes its metrics to `file` (atomically: a trial file is whole or absent).
json RunAndWriteTrial(const SweepTrial& trial, bool reports_faults, const std::filesystem::path& file) {
  TrialOptions trial_options;
  trial_options.record_frames = false;
  const TrialResult result = RunTrial(trial.scenario, trial_options);
  json metrics = MetricsJson(trial.scenario, result.metrics);
  if (reports_faults) {
    metrics["degraded_epochs"] = result.degraded_epochs;
    metrics["resent_messages"] = result.resent_messages;
  }
  metrics["sweep_trial"] = trial.name;
  metrics["trial_key"] = trial.key;
  const std::filesystem::path dir = file.parent_path();
  std::error_code dir_error;
  std::filesystem::create_directories(dir, dir_error);
  if (dir_error) throw io::OutputError(dir.string() + ": cannot be created (" + dir_error.message() + ")");
  io::WriteFileAtomically(file, metrics.dump(2) + "\n");
  return metrics;
}

// The exception being handled, with the trial named and its kind kept: bad input stays bad
// input (exit 2), an unwritable file an output error, whichever thread found it.
std::exception_ptr NamedFailure(const SweepTrial& trial) {
  try {
    throw;
  } catch (const ScenarioError& e) {
    return std::make_exception_ptr(ScenarioError("trial " + trial.name, e.what()));
  } catch (const io::OutputError& e) {
    return std::make_exception_ptr(io::OutputError("trial " + trial.name + ": " + e.what()));
  } catch (const io::RunFailure& e) {
    return std::make_exception_ptr(io::RunFailure("trial " + trial.name + ": " + e.what()));
  } catch (const std::exception& e) {
    return std::make_exception_ptr(std::runtime_error("trial " + trial.name + ": " + e.what()));
  }
}

// The trials of one sweep shared among worker threads: each takes the next trial, reuses its
// file when it is current or runs it, and the first failure stops every worker.
class SweepWorkers {
 public:
  SweepWorkers(SweepOutcome* outcome, const SweepOptions& options, bool reports_faults)
      : outcome_(outcome), options_(options), reports_faults_(reports_faults) {
    outcome_->metrics.assign(outcome_->trials.size(), json());
  }

  // Runs every trial on `jobs` threads; rethrows the first failure.
  void Run(int jobs) {
    std::vector<std::thread> workers;
    for (int j = 1; j < jobs; ++j) workers.emplace_back([this] { Work(); });
    Work();
    for (std::thread& w : workers) w.join();
    if (failure_) std::rethrow_exception(failure_);
    outcome_->reused = reused_;
  }

 private:
  void Work() {
    const std::size_t total = outcome_->trials.size();
    while (true) {
      const std::size_t k = next_.fetch_add(1);
      if (k >= total) return;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (failure_) return;
      }
      const SweepTrial& trial = outcome_->trials[k];
      try {
        Finish(k, trial);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!failure_) failure_ = NamedFailure(trial);
      }
    }
  }

  void Finish(std::size_t k, const SweepTrial& trial) {
    const std::filesystem::path file = TrialFile(options_.out_dir, trial);
    std::optional<json> metrics = Reusable(file, trial);
    const bool was_reused = metrics.has_value();
    if (!metrics) metrics = RunAndWriteTrial(trial, reports_faults_, file);
    outcome_->metrics[k] = std::move(*metrics);
    const std::lock_guard<std::mutex> lock(mutex_);
    if (was_reused) ++reused_;
    ++done_;
    if (options_.progress) options_.progress(done_, static_cast<int>(outcome_->trials.size()), trial, was_reused);
  }

  SweepOutcome* outcome_;
  const SweepOptions& options_;
  const bool reports_faults_;
  std::atomic<std::size_t> next_{0};
  std::mutex mutex_;
  int done_ = 0;    // guarded by mutex_
  int reused_ = 0;  // guarded by mutex_
  std::exception_ptr failure_;
};

}  // namespace

SweepOutcome RunSweep(const json& document, const SweepOptions& options) {
  if (options.shard.count < 1 || options.shard.index < 0 || options.shard.index >= options.shard.count) {
    throw std::invalid_argument("RunSweep: shard " + options.shard.Text() + " is not I/N with 0 <= I < N");
  }
  SweepOutcome outcome{ParseSweepSpec(document), ShardTrials(document, options), {}, 0};
  const std::filesystem::path root = std::filesystem::path(options.out_dir) / "trials";
  std::error_code error;
  std::filesystem::create_directories(root, error);
  if (error) throw io::OutputError(root.string() + ": cannot be created (" + error.message() + ")");
  SweepWorkers workers(&outcome, options, ReportsFaults(document, outcome.spec));
  workers.Run(std::max(1, options.jobs));
  return outcome;
}

std::optional<double> MetricValue(const json& metrics, const std::string& key) {
  const auto it = metrics.find(key);
  if (it == metrics.end() || it->is_null()) return std::nullopt;
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  if (it->is_number()) return it->get<double>();
  return std::nullopt;
}

std::string SummaryCsv(const SweepOutcome& outcome) {
  std::set<std::string> metric_keys;
  for (const json& m : outcome.metrics) {
    for (const auto& [key, value] : m.items()) {
      if (value.is_number() || value.is_boolean() || value.is_null()) metric_keys.insert(key);
    }
  }
  for (const char* key : {"seed", "robots", "steps"}) metric_keys.erase(key);
  std::ostringstream csv;
  csv << "name,configuration,trial,seed";
  for (const SweepAxis& axis : outcome.spec.axes) csv << "," << CsvField(axis.key);
  for (const std::string& key : metric_keys) csv << "," << CsvField(key);
  csv << "\n";
  for (std::size_t k = 0; k < outcome.trials.size(); ++k) {
    const SweepTrial& t = outcome.trials[k];
    csv << CsvField(t.name) << "," << t.configuration << "," << t.trial << "," << t.scenario.seed;
    for (const json& v : t.values) csv << "," << CsvField(ValueText(v));
    for (const std::string& key : metric_keys) {
      csv << ",";
      if (const std::optional<double> x = MetricValue(outcome.metrics[k], key)) csv << FormatNumber(*x);
    }
    csv << "\n";
  }
  return csv.str();
}

std::string SummaryTable(const SweepOutcome& outcome, const std::vector<std::string>& metrics) {
  std::ostringstream md;
  md << "|";
  for (const SweepAxis& axis : outcome.spec.axes) md << " " << axis.key << " |";
  md << " trials |";
  for (const std::string& m : metrics) md << " " << m << " mean (min–max) |";
  md << "\n|";
  for (std::size_t k = 0; k < outcome.spec.axes.size() + 1 + metrics.size(); ++k) md << "---|";
  md << "\n";
  std::map<int, std::vector<std::size_t>> by_configuration;
  for (std::size_t k = 0; k < outcome.trials.size(); ++k) by_configuration[outcome.trials[k].configuration].push_back(k);
  for (const auto& [configuration, rows] : by_configuration) {
    md << "|";
    for (const json& v : outcome.trials[rows.front()].values) md << " " << ValueText(v) << " |";
    md << " " << rows.size() << " |";
    for (const std::string& m : metrics) {
      std::vector<double> xs;
      for (const std::size_t r : rows) {
        if (const std::optional<double> x = MetricValue(outcome.metrics[r], m)) xs.push_back(*x);
      }
      if (xs.empty()) {
        md << " – |";
        continue;
      }
      double sum = 0.0;
      for (const double x : xs) sum += x;
      const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
      md << " " << ShortNumber(sum / xs.size()) << " (" << ShortNumber(*lo) << "–" << ShortNumber(*hi) << ") |";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace cuvtrack::sim
