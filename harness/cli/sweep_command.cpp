#include "harness/cli/sweep_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "harness/cli/run_command.h"
#include "harness/network/strict_json.h"
#include "harness/plot/image.h"
#include "harness/plot/plots.h"
#include "harness/io/output_file.h"
#include "harness/sim/paper_claims.h"
#include "harness/sim/sweep.h"
#include "harness/sim/sweep_merge.h"

namespace cuvtrack::cli {
namespace {

constexpr const char* kDescription = "Run the trial grid of an experiment (resumable) and write summary.csv, table.md and box plots";

void WriteFile(const std::filesystem::path& path, const std::string& text) { plot::WriteFile(path.string(), text); }

std::size_t AxisIndex(const sim::SweepSpec& spec, const std::string& key) {
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.axes[a].key == key) return a;
  }
  throw std::logic_error("not an axis: " + key);
}

// One figure per combination of the panel axes' values.
void WritePlots(const sim::SweepOutcome& outcome, const sim::SweepPlot& spec_plot, const std::filesystem::path& dir,
                const std::string& format, const std::string& scenario_name) {
  const sim::SweepSpec& spec = outcome.spec;
  std::vector<std::size_t> panel_axes;
  for (const std::string& key : spec_plot.panels) panel_axes.push_back(AxisIndex(spec, key));
  const std::size_t x_axis = AxisIndex(spec, spec_plot.x);
  // One series per value of the series axis, or a single unnamed one (the metrics).
  const bool by_series = spec_plot.series.has_value();
  const std::size_t series_axis = by_series ? AxisIndex(spec, *spec_plot.series) : 0;
  std::map<std::vector<std::string>, std::vector<std::size_t>> panels;
  for (std::size_t k = 0; k < outcome.trials.size(); ++k) {
    std::vector<std::string> key;
    for (const std::size_t a : panel_axes) key.push_back(sim::ValueText(outcome.trials[k].values[a]));
    panels[key].push_back(k);
  }
  for (const auto& [panel, rows] : panels) {
    plot::BoxPlot figure;
    std::string suffix;
    std::string title = scenario_name + ": " + spec_plot.name;
    for (std::size_t p = 0; p < panel.size(); ++p) {
      suffix += "_" + panel[p];
      title += (p == 0 ? " (" : ", ") + spec_plot.panels[p] + " = " + panel[p] + (p + 1 == panel.size() ? ")" : "");
    }
    figure.title = title;
    figure.x_label = spec_plot.x;
    figure.y_label = spec_plot.metrics.size() == 1 ? spec_plot.metrics[0] : "value";
    for (const nlohmann::json& x_value : spec.axes[x_axis].values) {
      plot::BoxGroup group{sim::ValueText(x_value), {}};
      const std::vector<nlohmann::json> series_values =
          by_series ? spec.axes[series_axis].values : std::vector<nlohmann::json>{nlohmann::json()};
      for (const std::string& metric : spec_plot.metrics) {
        for (const nlohmann::json& series_value : series_values) {
          plot::BoxSeries series{by_series ? *spec_plot.series + " = " + sim::ValueText(series_value) : metric, {}};
          for (const std::size_t k : rows) {
            const sim::SweepTrial& t = outcome.trials[k];
            if (t.values[x_axis] != x_value) continue;
            if (by_series && t.values[series_axis] != series_value) continue;
            if (const std::optional<double> v = sim::MetricValue(outcome.metrics[k], metric)) series.values.push_back(*v);
          }
          group.series.push_back(std::move(series));
        }
      }
      figure.groups.push_back(std::move(group));
    }
    plot::WriteBoxPlot((dir / (spec_plot.name + suffix + "." + format)).string(), figure);
  }
}

// table.md's columns: safety first, then every plotted metric once.
std::vector<std::string> TableMetrics(const sim::SweepSpec& spec) {
  std::vector<std::string> metrics = {"collisions", "min_ball_gap"};
  for (const sim::SweepPlot& p : spec.plots) {
    for (const std::string& m : p.metrics) {
      if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
    }
  }
  // OSPA with both target extractions side by side, whichever the scenario chose.
  if (std::find(metrics.begin(), metrics.end(), "ospa_mean") != metrics.end()) {
    for (const char* m : {"ospa_mean_local_maxima", "ospa_mean_rounded_mass"}) {
      if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
    }
  }
  return metrics;
}

// Everything a whole grid gives, from its outcome alone (a run and a merge write the same
// bytes): summary.csv, table.md, the plots. `source` names the input in error messages.
void WriteGridOutputs(const sim::SweepOutcome& outcome, const nlohmann::json& document, const std::filesystem::path& dir,
                      const std::string& format, const std::string& name, const std::string& source) {
  WriteFile(dir / "summary.csv", sim::SummaryCsv(outcome));
  WriteFile(dir / "table.md", sim::SummaryTable(outcome, TableMetrics(outcome.spec)));
  try {
    if (const std::optional<sim::PaperBlock> paper = sim::ParsePaperBlock(document, outcome.spec)) {
      WriteFile(dir / "comparison.md", sim::ComparisonPage(*paper, outcome, name));
    }
  } catch (const network::ScenarioError& e) {
    throw BadInput(source + ": " + e.what());
  }
  for (std::size_t k = 0; k < outcome.spec.plots.size(); ++k) {
    // A metric no trial reports would be an empty plot with exit 0.
    for (const std::string& metric : outcome.spec.plots[k].metrics) {
      const bool reported = std::any_of(outcome.metrics.begin(), outcome.metrics.end(),
                                        [&](const nlohmann::json& m) { return sim::MetricValue(m, metric).has_value(); });
      if (!reported) {
        throw BadInput(source + ": sweep.plots[" + std::to_string(k) + "].metrics: \"" + metric +
                       "\" is reported by no trial (see the columns of summary.csv)");
      }
    }
  }
  for (const sim::SweepPlot& p : outcome.spec.plots) WritePlots(outcome, p, dir, format, name);
}

void WriteManifest(const std::filesystem::path& dir, const sim::SweepManifest& manifest) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw io::OutputError(dir.string() + ": cannot be created (" + error.message() + ")");
  io::WriteFileAtomically(dir / "sweep.json", sim::ManifestText(manifest));
}

void PrintOutcome(std::ostream& out, const sim::SweepOutcome& outcome, const std::string& last_key, const std::string& last_value) {
  out << "{\"trials\": " << outcome.trials.size() << ", \"reused\": " << outcome.reused << ", \"" << last_key
      << "\": " << nlohmann::json(last_value).dump() << "}\n";
}

int RunGrid(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  nlohmann::json document;
  int trials = 1;
  sim::SweepShard shard;
  try {
    if (o.shard) shard = sim::ParseSweepShard(*o.shard);
    document = network::ParseStrictJson(network::ReadTextFile(o.scenario_path));
    static_cast<void>(sim::ExpandSweep(document, o.trials));  // the whole grid is checked before any trial runs
    const sim::SweepSpec spec = sim::ParseSweepSpec(document);
    trials = o.trials.value_or(spec.trials);
    static_cast<void>(sim::ParsePaperBlock(document, spec));  // a bad claim is found before the trials run
  } catch (const network::ScenarioError& e) {
    // The reader's own errors name the file already (their field is its path): once is enough.
    const bool named = e.field() == "--shard" || e.field() == o.scenario_path;
    throw BadInput((named ? std::string() : o.scenario_path + ": ") + e.what());
  }
  const std::string name = document.contains("name") && document["name"].is_string()
                               ? document["name"].get<std::string>()
                               : std::filesystem::path(o.scenario_path).stem().string();
  const std::filesystem::path dir = o.out_dir.empty() ? DefaultOutDir(name) : o.out_dir;
  WriteManifest(dir, sim::MakeManifest(name, document, trials));
  ProgressBar bar(err, "sweep " + name + (o.shard ? " shard " + shard.Text() : std::string()), !o.quiet);
  const sim::SweepOutcome outcome = sim::RunSweep(
      document, sim::SweepOptions{.jobs = o.jobs,
                                  .out_dir = dir.string(),
                                  .trials = o.trials,
                                  .shard = shard,
                                  .progress = [&bar](int done, int total, const sim::SweepTrial&, bool) { bar.Update(done, total); }});
  if (o.shard) {
    // A shard has part of the grid: its summary would mislead. `--merge` writes it.
    PrintOutcome(out, outcome, "shard", shard.Text());
    return kExitOk;
  }
  WriteGridOutputs(outcome, document, dir, o.format, name, o.scenario_path);
  PrintOutcome(out, outcome, "summary", (dir / "summary.csv").string());
  return kExitOk;
}

int RunMerge(const SweepCommandOptions& o, std::ostream& out) {
  if (!o.scenario_path.empty()) throw BadInput("--merge: takes no SCENARIO (the shards' sweep.json holds it), got \"" + o.scenario_path + "\"");
  if (o.shard || o.trials) throw BadInput("--merge: --shard and --trials do not apply (the shards' sweep.json fixes the grid)");
  std::vector<std::filesystem::path> dirs(o.merge_dirs.begin(), o.merge_dirs.end());
  const sim::MergedSweep merged = sim::MergeSweeps(dirs);
  const std::filesystem::path dir = o.out_dir.empty() ? DefaultOutDir(merged.manifest.name) : o.out_dir;
  // The merged directory is what one run would have left: manifest, trials, outputs.
  WriteManifest(dir, merged.manifest);
  for (std::size_t k = 0; k < merged.outcome.trials.size(); ++k) {
    const std::filesystem::path file = sim::TrialFile(dir, merged.outcome.trials[k]);
    std::error_code error;
    std::filesystem::create_directories(file.parent_path(), error);
    if (error) throw io::OutputError(file.parent_path().string() + ": cannot be created (" + error.message() + ")");
    io::WriteFileAtomically(file, merged.outcome.metrics[k].dump(2) + "\n");
  }
  WriteGridOutputs(merged.outcome, merged.manifest.document, dir, o.format, merged.manifest.name, (dirs.front() / "sweep.json").string());
  PrintOutcome(out, merged.outcome, "summary", (dir / "summary.csv").string());
  return kExitOk;
}

int Run(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.format != "svg" && o.format != "png") throw BadInput("--format: expected svg or png, got \"" + o.format + "\"");
  if (!o.merge_dirs.empty()) return RunMerge(o, out);
  if (o.scenario_path.empty()) throw BadInput("SCENARIO: required (or --merge DIR...)");
  return RunGrid(o, out, err);
}

}  // namespace

int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out, err); }, err);
}

void AddSweepCommand(CLI::App& app, CommandResult& result) {
  CLI::App* sweep = app.add_subcommand("sweep", kDescription);
  auto options = std::make_shared<SweepCommandOptions>();
  sweep->add_option("SCENARIO", options->scenario_path, "Scenario JSON file with a \"sweep\" object (not with --merge)");
  sweep->add_option("-j,--jobs", options->jobs, "Trials run in parallel (default 1)")->type_name("N")->check(DecimalInteger(1, 256));
  sweep->add_option("--out", options->out_dir, "Output directory (default out/<scenario name>)")->type_name("DIR");
  sweep->add_option("--trials", options->trials, "Trials per configuration, replacing the scenario's")
      ->type_name("K")
      ->check(DecimalInteger(1, sim::kMaxSweepTrials));
  sweep->add_option("--format", options->format, "Plot format: svg (default) or png")->type_name("FMT");
  sweep->add_option("--shard", options->shard, "Run only shard I of N: the trials whose number k (grid order) has k mod N = I")
      ->type_name("I/N");
  sweep->add_option("--merge", options->merge_dirs, "Combine the --out directories of shards into the whole grid's outputs")
      ->type_name("DIR...")
      ->expected(1, -1);
  sweep->add_flag("--quiet", options->quiet, "No progress bar");
  sweep->footer(
      "Limits: at most 100000 trials (configurations x trials per configuration).\n"
      "Resuming: each trial writes DIR/trials/<name>/metrics.json when done (complete or not at all) with a trial key "
      "hashing the configured scenario, its seed and the tool version; a rerun reuses only trials with the same key, so an "
      "interrupted sweep (Ctrl-C) resumes and an edited scenario reruns what changed. Two sweeps of the same scenario into "
      "one --out compute the same bytes and never leave a torn file.\n"
      "Shards: `--shard I/N` runs every N-th trial (k mod N = I) into its --out, writing trials/ and sweep.json only; "
      "`--merge DIR... --out OUT` checks that the directories are parts of one grid (same sweep.json: scenario, trials, "
      "tool version; every trial present, with its trial key; copies of a trial equal) and writes into OUT what one run "
      "would have: sweep.json, trials/, summary.csv, table.md, comparison.md and the plots, byte for byte.\n"
      "Exit codes: 0 success; 1 a trial failed or an output could not be written; 2 bad input or usage, also when found "
      "inside a trial (one error line naming the trial).");
  sweep->callback([options, &result] { result.exit_code = RunSweepCommand(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
