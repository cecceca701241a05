#include "harness/cli/replay_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "harness/io/input_file.h"
#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"
#include "harness/cli/explore_model.h"
#include "harness/cli/recorded_command.h"
#include "harness/network/scenario.h"
#include "harness/network/trace.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::ordered_json;
namespace net = cuvtrack::network;

constexpr const char* kDescription =
    "Re-run a trace written by 'cuv explore --trace-out' step by step and check that every step and "
    "the outcome are reproduced exactly; otherwise report the first step where the run diverges.";

constexpr const char* kFooter = R"(The trace's header embeds the scenario, so the trace file is all that is needed.
Exit codes: 0 reproduced exactly; 1 diverged (the step and both versions are printed);
2 bad input (unreadable or malformed trace, one error line).
A run recorded on the robots (cuvtrack_node's flight recorder) is given as all its files
(robot_<i>.part<k>.jsonl, any order) or as one merged team trace (--merge-out writes it);
it is replayed in the virtual network and checked bit for bit: every message handed over,
every message sent, every motion command and particle weight; a divergence names the step,
the robot and the robot's own event index.)";

struct Divergence {
  std::int64_t index = -1;  // -1: the outcome differs
  std::string recorded;
  std::string replayed;
};

net::TraceFile ReadTrace(const std::string& path) {
  const std::string text = io::ReadInputFile(path);
  net::TraceFile trace;
  try {
    trace = net::ParseTrace(text);
  } catch (const std::invalid_argument& e) {
    throw BadInput(path + ": " + e.what());
  }
  if (!trace.header.contains("scenario")) throw BadInput(path + ": line 1: scenario: missing");
  if (!trace.header.contains("finding") || !trace.header["finding"].is_string()) {
    throw BadInput(path + ": line 1: finding: missing or not a string");
  }
  return trace;
}

// Replays step by step; the first difference, if any.
std::optional<Divergence> Compare(const net::Model& model, const net::TraceFile& trace, std::int64_t* steps) {
  net::World world = model.initial;
  net::RunOutcome outcome;
  for (const net::TraceEntry& recorded : trace.entries) {
    const net::Step step{{recorded.from, recorded.to}, recorded.action};
    if (!world.IsEnabled(step.channel)) {
      return Divergence{recorded.index, net::FormatTraceEntry(recorded), "nothing in flight from " + std::to_string(recorded.from) +
                                                                             " to " + std::to_string(recorded.to)};
    }
    const net::TraceEntry replayed = world.Apply(step);
    ++*steps;
    if (replayed != recorded) return Divergence{recorded.index, net::FormatTraceEntry(recorded), net::FormatTraceEntry(replayed)};
  }
  if (!world.Quiescent()) {
    const net::ChannelKey next = world.Enabled().front();
    return Divergence{static_cast<std::int64_t>(trace.entries.size()), "end of trace",
                      "still in flight, e.g. " + std::string(messages::KindName(world.Head(next).kind)) + " from " +
                          std::to_string(next.from) + " to " + std::to_string(next.to)};
  }
  net::CheckEnd(model, world, &outcome);
  const std::string finding = net::DescribeFailure(outcome);
  const std::string recorded = trace.header["finding"].get<std::string>();
  if (finding != recorded) return Divergence{-1, recorded, finding};
  return std::nullopt;
}

int Run(const ReplayCommandOptions& options, std::ostream& out) {
  if (!options.more_paths.empty() || IsRecordedRun(options.trace_path)) {
    std::vector<std::string> paths{options.trace_path};
    paths.insert(paths.end(), options.more_paths.begin(), options.more_paths.end());
    return ReplayRecordedRun(paths, options.json, options.merge_out, out);
  }
  if (!options.merge_out.empty()) throw BadInput("--merge-out: only for a run recorded on the robots");
  const net::TraceFile trace = ReadTrace(options.trace_path);
  if (trace.header.contains("faults") && !trace.header["faults"].is_string()) {
    throw BadInput(options.trace_path + ": line 1: faults: not a string");
  }
  const ExploreTarget target = [&] {
    const bool has_faults = trace.header.contains("faults");
    try {
      if (!has_faults) return BuildExploreTarget(trace.header["scenario"]);
      const net::FaultSpec faults = net::ParseFaultSpec(trace.header["faults"].get<std::string>(), "faults");
      return BuildExploreTarget(trace.header["scenario"], &faults);
    } catch (const net::ScenarioError& e) {  // the one input-error type: the scenario's or the header's faults
      const bool header_faults = has_faults && e.field() == "faults";
      throw BadInput(options.trace_path + ": line 1: " + (header_faults ? "" : "scenario.") + e.what());
    } catch (const std::invalid_argument& e) {
      throw BadInput(options.trace_path + ": line 1: " + e.what());
    }
  }();
  const net::Model& model = target.model;
  std::int64_t steps = 0;
  const std::optional<Divergence> divergence = Compare(model, trace, &steps);
  if (options.json) {
    ordered_json doc;
    doc["identical"] = !divergence.has_value();
    doc["steps"] = steps;
    doc["finding"] = trace.header["finding"];
    if (divergence) {
      doc["diverges_at"] = divergence->index < 0 ? ordered_json("outcome") : ordered_json(divergence->index);
      doc["recorded"] = divergence->recorded;
      doc["replayed"] = divergence->replayed;
    }
    out << doc.dump() << '\n';
  } else if (!divergence) {
    out << "replay: identical (" << steps << " steps); " << trace.header["finding"].get<std::string>() << '\n';
  } else {
    out << "replay: diverges at " << (divergence->index < 0 ? std::string("the outcome") : "step " + std::to_string(divergence->index))
        << "\n  recorded: " << divergence->recorded << "\n  replayed: " << divergence->replayed << '\n';
  }
  out << std::flush;
  return divergence ? kExitFailure : kExitOk;
}

}  // namespace

int RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out); }, err);
}

void AddReplayCommand(CLI::App& app, CommandResult& result) {
  CLI::App* replay = app.add_subcommand("replay", kDescription);
  auto options = std::make_shared<ReplayCommandOptions>();
  replay->add_option("TRACE", options->trace_path, "Trace file (.jsonl) written by 'cuv explore --trace-out', or a recorded run's file")->required();
  replay->add_option("MORE", options->more_paths, "The other files of a recorded run (every robot's parts)");
  replay->add_option("--merge-out", options->merge_out, "Write a recorded run's merged team trace to FILE")->type_name("FILE");
  replay->add_flag("--json", options->json, "Print one JSON object instead of the summary");
  replay->footer(kFooter);
  replay->callback([options, &result] { result.exit_code = RunReplay(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
