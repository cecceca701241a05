#pragma once
/// @file
/// `cuv replay` and `cuv explore --from-trace` of a run recorded on the robots
/// (turtlebot3/flight_recorder.h, harness/sim/recorded_run.h): the per-robot files (all parts,
/// any order) or one merged team trace.

#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "harness/cli/explore_model.h"
#include "harness/network/explorer.h"
#include "harness/network/trace.h"

namespace cuvtrack::cli {

/// True when the file's first line is the header of a recorded run (or a merged team trace).
/// False for anything else, unreadable files included (the caller reports those).
[[nodiscard]] bool IsRecordedRun(const std::string& path);

/// The merged team trace of recorded files. Throws BadInput naming the file and what is wrong.
[[nodiscard]] network::TraceFile ReadRecordedRun(std::span<const std::string> paths);

/// `cuv replay FILE...` of a recording: merges (writing the team trace to `merge_out` unless
/// empty: atomically, with io::WriteFileAtomically, and never onto one of `paths`), replays,
/// prints the summary or one JSON object. Returns kExitOk (identical) or kExitFailure
/// (diverged: step, robot, its own event index and what differed, or the outcome differs from
/// the header's "finding"). Throws BadInput, or io::OutputError when `merge_out` cannot be written.
[[nodiscard]] int ReplayRecordedRun(std::span<const std::string> paths, bool json, const std::string& merge_out, std::ostream& out);

/// The exploration target after the first `prefix` steps of the recorded run
/// (sim::RecordedModel); its protocol is "recorded". Throws BadInput.
[[nodiscard]] ExploreTarget RecordedExploreTarget(const network::TraceFile& team_trace, std::int64_t prefix);

/// Writes `report`'s run, prefix included, as a replayable team trace to `path` (header
/// "finding" = report.detail, "from_step" = prefix). Throws std::runtime_error when it cannot.
void WriteRecordedReport(const std::string& path, const network::TraceFile& team_trace, std::int64_t prefix, const network::Report& report);

}  // namespace cuvtrack::cli
