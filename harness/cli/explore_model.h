#pragma once
/// @file
/// What `cuv explore` and `cuv replay` run: a protocol scenario (harness/network/README.md) or
/// a closed-loop experiment scenario (scenarios/README.md, recognised by its "task" key), whose
/// robots run the whole pipeline, motion included, with the in-loop properties checked.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/network/run.h"

namespace cuvtrack::cli {

/// A model with what the reports print about it.
struct ExploreTarget {
  network::Model model;
  nlohmann::json source;                ///< The document as read (embedded in traces).
  std::vector<std::string> properties;  ///< Checked properties, sorted, deadlock_free included.
  std::string protocol;                 ///< The protocol's name; "robot" for closed loops.
  network::FaultSpec faults;            ///< The faults the model was built with and runs under.
};

/// Builds the target of a parsed document under `faults` (null: a closed loop's own "faults",
/// none for a protocol scenario); a closed loop's partition and crash are part of its world.
/// Throws network::ScenarioError naming the field.
[[nodiscard]] ExploreTarget BuildExploreTarget(const nlohmann::json& document, const network::FaultSpec* faults = nullptr);

/// Reads and builds a scenario file. Throws network::ScenarioError (also when unreadable).
[[nodiscard]] ExploreTarget ReadExploreTarget(const std::string& path, const network::FaultSpec* faults = nullptr);

}  // namespace cuvtrack::cli
