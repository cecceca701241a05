#include "harness/cli/recorded_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "harness/cli/command.h"
#include "harness/io/input_file.h"
#include "harness/io/output_file.h"
#include "harness/network/deadlock.h"
#include "harness/network/scenario.h"
#include "harness/sim/recorded_run.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::ordered_json;
namespace net = cuvtrack::network;

std::string ReadFile(const std::string& path) { return io::ReadInputFile(path); }

// The deadlock in the words of `cuv explore`, or "no deadlock".
std::string Outcome(const sim::RecordedReplay& replay) {
  if (!replay.deadlock) return "no deadlock";
  net::RunOutcome outcome;
  outcome.deadlock = replay.deadlock;
  return net::DescribeFailure(outcome);
}

}  // namespace

bool IsRecordedRun(const std::string& path) {
  if (!io::IsRegularFile(path)) return false;  // a FIFO would block; ReadInputFile says why later
  std::ifstream file(path, std::ios::binary);
  std::string line;
  if (!file || !std::getline(file, line)) return false;
  const nlohmann::json header = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  return header.is_object() && header.contains("recorded_run");
}

net::TraceFile ReadRecordedRun(std::span<const std::string> paths) {
  std::vector<std::pair<std::string, net::TraceFile>> files;
  for (const std::string& path : paths) {
    const std::string text = ReadFile(path);  // its errors name the path already
    try {
      files.emplace_back(path, net::ParseTrace(text));
    } catch (const std::invalid_argument& e) {
      throw BadInput(path + ": " + e.what());
    }
  }
  try {
    return sim::MergeRecordings(sim::GroupRecordings(files));
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
}

// --merge-out may not name one of the recordings it merges: writing it would destroy an input.
void CheckMergeOutIsNoInput(const std::string& merge_out, std::span<const std::string> paths) {
  for (const std::string& path : paths) {
    std::error_code error;  // a --merge-out that does not exist yet is no input
    if (merge_out == path || std::filesystem::equivalent(merge_out, path, error)) {
      throw BadInput("--merge-out: " + merge_out + " is one of the recordings it merges");
    }
  }
}

// The team trace written through the one output writer: complete or not at all, and a write
// failure is an output error (exit 1).
void WriteMergedTrace(const std::string& merge_out, const net::TraceFile& team) {
  try {
    io::WriteFileAtomically(merge_out, sim::FormatRecordedTrace(team));
  } catch (const io::OutputError& e) {
    throw io::OutputError(std::string("--merge-out: ") + e.what());
  }
}

int ReplayRecordedRun(std::span<const std::string> paths, bool json, const std::string& merge_out, std::ostream& out) {
  if (!merge_out.empty()) CheckMergeOutIsNoInput(merge_out, paths);
  const net::TraceFile team = ReadRecordedRun(paths);
  if (!merge_out.empty()) WriteMergedTrace(merge_out, team);
  const sim::RecordedReplay replay = [&] {
    try {
      return sim::ReplayRecording(team);
    } catch (const net::ScenarioError& e) {
      throw BadInput(paths.front() + ": line 1: scenario." + e.what());
    } catch (const std::invalid_argument& e) {
      throw BadInput(paths.front() + ": " + e.what());
    }
  }();
  const std::string outcome = Outcome(replay);
  const bool has_finding = team.header.contains("finding") && team.header["finding"].is_string();
  const bool outcome_differs = !replay.divergence && has_finding && team.header["finding"].get<std::string>() != outcome;
  const int robots = team.header["recorded_run"].value("team", 0);
  const std::int64_t unmerged = team.header["recorded_run"].value("unmerged_events", std::int64_t{0});
  const std::optional<sim::RecordedDivergence>& d = replay.divergence;
  if (json) {
    ordered_json doc;
    doc["identical"] = !d && !outcome_differs;
    doc["steps"] = replay.steps;
    doc["robots"] = robots;
    doc["in_flight"] = replay.in_flight;
    doc["unmerged_events"] = unmerged;
    doc["outcome"] = d ? ordered_json(nullptr) : ordered_json(outcome);
    if (d) {
      doc["diverges_at"] = d->step;
      doc["robot"] = d->robot;
      doc["robot_event"] = d->robot_event;
      doc["what"] = d->what;
      doc["recorded"] = d->recorded;
      doc["replayed"] = d->replayed;
    } else if (outcome_differs) {
      doc["diverges_at"] = "outcome";
      doc["recorded"] = team.header["finding"];
      doc["replayed"] = outcome;
    }
    out << doc.dump() << '\n';
  } else if (d) {
    out << "replay: diverges at step " << d->step << " (robot " << d->robot << ", its event " << d->robot_event << "): " << d->what
        << "\n  recorded: " << d->recorded << "\n  replayed: " << d->replayed << '\n';
  } else if (outcome_differs) {
    out << "replay: diverges at the outcome\n  recorded: " << team.header["finding"].get<std::string>() << "\n  replayed: " << outcome << '\n';
  } else {
    out << "replay: identical (" << replay.steps << " steps, " << robots << " robots, " << replay.in_flight
        << " messages still in flight" << (unmerged > 0 ? ", " + std::to_string(unmerged) + " recorded events past the end of a peer's recording left out" : "")
        << "); " << outcome << '\n';
  }
  out << std::flush;
  return d || outcome_differs ? kExitFailure : kExitOk;
}

ExploreTarget RecordedExploreTarget(const net::TraceFile& team_trace, std::int64_t prefix) {
  try {
    net::Model model = sim::RecordedModel(team_trace, prefix);
    std::vector<std::string> properties = model.properties;
    return ExploreTarget{.model = std::move(model), .source = team_trace.header["scenario"], .properties = std::move(properties),
                         .protocol = "recorded", .faults = {}};
  } catch (const net::ScenarioError& e) {
    throw BadInput("--from-trace: line 1: scenario." + std::string(e.what()));
  } catch (const std::invalid_argument& e) {
    throw BadInput("--from-trace: " + std::string(e.what()));
  }
}

void WriteRecordedReport(const std::string& path, const net::TraceFile& team_trace, std::int64_t prefix, const net::Report& report) {
  nlohmann::json header;
  header["finding"] = report.detail;
  header["from_step"] = prefix;
  const net::TraceFile run = sim::RecordSchedule(team_trace, prefix, report.run.schedule, header);
  io::WriteFileAtomically(path, sim::FormatRecordedTrace(run));
}

}  // namespace cuvtrack::cli
