#pragma once
/// @file
/// Centralized oracle for the distributed PHD filter: every robot's agent::PhdStepPlan computed
/// in one place from the whole team (the exact CUV cells, brute-force exchange sets
/// oracle::BruteForceExchangeSet), standing in for Alg. 1 and Alg. 3. These exist for the
/// property suites, `--check-oracle` and the benchmarks, and to drive agent tests with known
/// plans; no production path may call them (a robot learns its own plan locally).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "core/agent/phd_agent.h"
#include "core/geometry/environment.h"
#include "core/geometry/types.h"
#include "core/oracle/team_geometry.h"
#include "core/phd/sensor_model.h"

namespace cuvtrack::oracle {

/// One robot's estimate and scan at one epoch, the input of ComputePhdPlans.
struct PhdRobotStep {
  geometry::RobotEstimate estimate;             ///< id, q̂, ρ.
  std::vector<phd::Measurement> measurements;   ///< Z_r (ignored at epoch 0).
};

/// C_m of the overlap neighbours m of robot k (index into team) with lower ids,
/// {C_m : m ∈ overlap_neighbors[k], m < ids[k]} in team order: what
/// agent::PhdStepPlan::lower_overlap_cells and agent::PhdAgentConfig::initial_lower_overlap_cells hold.
[[nodiscard]] std::vector<geometry::Polygon> LowerOverlapCells(const TeamGeometry& team, std::size_t k);

/// One epoch of ComputePhdPlans: every robot's agent::PhdStepPlan (in team order) from the team
/// geometry of the previous epoch (`before`, for the suppliers of the prior, E_r(C̃_r) over
/// C^{t−1}) and of this one (`now`, for the cells and the scan holders E_r(F_r) over C^t), and
/// this epoch's estimates and scans (`step`, team order). Streamed to running agents with
/// agent::PhdAgent::AppendStep in closed loops.
/// @throws std::invalid_argument when the three list different robots.
[[nodiscard]] std::vector<agent::PhdStepPlan> ComputePhdStepPlans(const agent::PhdContext& context,
                                                                  const TeamGeometry& before, const TeamGeometry& now,
                                                                  std::span<const PhdRobotStep> step,
                                                                  agent::PhdVariant variant);

/// The centralized stand-in for Alg. 1 and Alg. 3: every robot's agent::PhdAgentConfig from the
/// team at epochs 0 … T (`team[e]`, the same ids in the same order at every epoch; epoch 0 scans
/// are ignored). Cells are the exact CUV cells (geometry::ComputeCuvCell), exchange sets the
/// brute-force E_r(S) (BruteForceExchangeSet, which FindExgSet is verified to match).
/// @throws std::invalid_argument for fewer than two epochs or mismatched teams.
[[nodiscard]] std::vector<agent::PhdAgentConfig> ComputePhdPlans(std::shared_ptr<const agent::PhdContext> context,
                                                                 const geometry::Environment& environment,
                                                                 const std::vector<std::vector<PhdRobotStep>>& team,
                                                                 agent::PhdVariant variant);

}  // namespace cuvtrack::oracle
