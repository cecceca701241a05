#pragma once
/// @file
/// RapidCheck generators of PHD scenarios, random and adversarial: grid-aligned robots with
/// ρ = 0 (particles exactly on cell boundaries), three-way overlaps, sensor discs leaving the
/// cell and the grid, and robots crossing each other's cells.

#include <ostream>
#include <string>

#include <rapidcheck.h>

#include "harness/network/phd_model.h"

namespace cuvtrack::properties {

/// The adversarial family a case was drawn from.
enum class PhdCaseKind { kRandom, kGridAligned, kThreeWay, kWideSensor, kCrossing };

/// A generated case: its family and the scenario.
struct PhdCase {
  PhdCaseKind kind = PhdCaseKind::kRandom;
  network::PhdScenario scenario;
};

/// Name of the family ("random", "grid_aligned", …), for RC_TAG.
[[nodiscard]] std::string PhdCaseKindName(PhdCaseKind kind);

/// Prints the team per epoch (17 digits), targets, seed and variant.
void showValue(const PhdCase& value, std::ostream& os);

/// Cases of min_robots … max_robots robots over 1 … max_epochs epochs on a 10–14 m grid, any
/// family, static or random-walk targets, fixed variant.
[[nodiscard]] rc::Gen<PhdCase> GenPhdCase(int min_robots, int max_robots, int max_epochs);

}  // namespace cuvtrack::properties
