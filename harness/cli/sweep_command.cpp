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
#include "harness/sim/sweep.h"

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

int Run(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.format != "svg" && o.format != "png") throw BadInput("--format: expected svg or png, got \"" + o.format + "\"");
  nlohmann::json document;
  std::string name;
  try {
    document = network::ParseStrictJson(network::ReadTextFile(o.scenario_path));
    static_cast<void>(sim::ExpandSweep(document, o.trials));
  } catch (const network::ScenarioError& e) {
    throw BadInput(o.scenario_path + ": " + e.what());
  }
  name = document.contains("name") && document["name"].is_string() ? document["name"].get<std::string>()
                                                                  : std::filesystem::path(o.scenario_path).stem().string();
  const std::filesystem::path dir = o.out_dir.empty() ? DefaultOutDir(name) : o.out_dir;
  ProgressBar bar(err, "sweep " + name, !o.quiet);
  const sim::SweepOutcome outcome = sim::RunSweep(
      document, sim::SweepOptions{.jobs = o.jobs,
                                  .out_dir = dir.string(),
                                  .trials = o.trials,
                                  .progress = [&bar](int done, int total, const sim::SweepTrial&, bool) { bar.Update(done, total); }});
  WriteFile(dir / "summary.csv", sim::SummaryCsv(outcome));
  std::vector<std::string> table_metrics = {"collisions", "min_ball_gap"};
  for (const sim::SweepPlot& p : outcome.spec.plots) {
    for (const std::string& m : p.metrics) {
      if (std::find(table_metrics.begin(), table_metrics.end(), m) == table_metrics.end()) table_metrics.push_back(m);
    }
  }
  // OSPA with both target extractions side by side, whichever the scenario chose.
  if (std::find(table_metrics.begin(), table_metrics.end(), "ospa_mean") != table_metrics.end()) {
    for (const char* m : {"ospa_mean_local_maxima", "ospa_mean_rounded_mass"}) {
      if (std::find(table_metrics.begin(), table_metrics.end(), m) == table_metrics.end()) table_metrics.push_back(m);
    }
  }
  WriteFile(dir / "table.md", sim::SummaryTable(outcome, table_metrics));
  for (std::size_t k = 0; k < outcome.spec.plots.size(); ++k) {
    // A metric no trial reports would be an empty plot with exit 0.
    for (const std::string& metric : outcome.spec.plots[k].metrics) {
      const bool reported = std::any_of(outcome.metrics.begin(), outcome.metrics.end(),
                                        [&](const nlohmann::json& m) { return sim::MetricValue(m, metric).has_value(); });
      if (!reported) {
        throw BadInput(o.scenario_path + ": sweep.plots[" + std::to_string(k) + "].metrics: \"" + metric +
                       "\" is reported by no trial (see the columns of summary.csv)");
      }
    }
  }
  for (const sim::SweepPlot& p : outcome.spec.plots) WritePlots(outcome, p, dir, o.format, name);
  out << "{\"trials\": " << outcome.trials.size() << ", \"reused\": " << outcome.reused << ", \"summary\": "
      << nlohmann::json((dir / "summary.csv").string()).dump() << "}\n";
  return kExitOk;
}

}  // namespace

int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out, err); }, err);
}

void AddSweepCommand(CLI::App& app, CommandResult& result) {
  CLI::App* sweep = app.add_subcommand("sweep", kDescription);
  auto options = std::make_shared<SweepCommandOptions>();
  sweep->add_option("SCENARIO", options->scenario_path, "Scenario JSON file with a \"sweep\" object")->required();
  sweep->add_option("-j,--jobs", options->jobs, "Trials run in parallel (default 1)")->type_name("N")->check(DecimalInteger(1, 256));
  sweep->add_option("--out", options->out_dir, "Output directory (default out/<scenario name>)")->type_name("DIR");
  sweep->add_option("--trials", options->trials, "Trials per configuration, replacing the scenario's")
      ->type_name("K")
      ->check(DecimalInteger(1, sim::kMaxSweepTrials));
  sweep->add_option("--format", options->format, "Plot format: svg (default) or png")->type_name("FMT");
  sweep->add_flag("--quiet", options->quiet, "No progress bar");
  sweep->footer(
      "Limits: at most 100000 trials (configurations x trials per configuration).\n"
      "Resuming: each trial writes DIR/trials/<name>/metrics.json when done (complete or not at all) with a trial key "
      "hashing the configured scenario, its seed and the tool version; a rerun reuses only trials with the same key, so an "
      "interrupted sweep (Ctrl-C) resumes and an edited scenario reruns what changed. Two sweeps of the same scenario into "
      "one --out compute the same bytes and never leave a torn file.\n"
      "Exit codes: 0 success; 1 a trial failed or an output could not be written; 2 bad input or usage, also when found "
      "inside a trial (one error line naming the trial).");
  sweep->callback([options, &result] { result.exit_code = RunSweepCommand(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
