#pragma once
/// @file
/// Scenario files of `cuv run` and `cuv sweep`: one closed-loop trial of search and tracking
/// (Sec. 5 of the paper) and, optionally, the grid of trials of an experiment. Parsing is
/// strict (network::ScenarioError naming the field); every default is listed in
/// scenarios/README.md with its source (the paper's or ours).
///
/// @code{.json}
/// {"name": "quickstart", "notes": ["…"],
///  "environment": {"width": 60, "height": 60}, "duration": 60, "time_step": 1, "seed": 1,
///  "method": "cuv", "task": "tracking",
///  "robots": {"count": 6, "placement": "boundary", "sigma": [0.1, 0.2], "max_speed": 2},
///  "targets": {"count": 10, "motion": "static"},
///  "metrics": {"from": 10}}
/// @endcode

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/types.h"
#include "harness/network/scheduler.h"
#include "core/phd/extraction.h"
#include "core/phd/phd_filter.h"

namespace cuvtrack::sim {

using geometry::Polygon;
using geometry::Vec2;

/// How robots build their regions and move.
enum class Method : std::uint8_t {
  /// "cuv": CUV cells for the PHD and the centroid, CAR for safety, Alg. 8 (this paper).
  kCuv,
  /// "baseline": the paper's ref. [9]: Voronoi cells of the estimates as if ρ = 0, no CAR.
  kBaseline,
};

/// What the robots' centroids weigh.
enum class Task : std::uint8_t {
  /// "tracking": the distributed PHD filter's particles (Sec. 5.2).
  kTracking,
  /// "density": a known information density, a sum of moving Gaussians (Sec. 5.1.2).
  kDensity,
  /// "goals": every robot drives to a fixed goal (the antipodal test of Sec. 5.1.1, Fig. 7).
  kGoals,
};

/// Where robots start.
enum class Placement : std::uint8_t {
  /// "boundary": evenly spaced along the boundary of E, 1 m inside it (Sec. 5.1).
  kBoundary,
  /// "random": uniform in E with disjoint uncertainty balls.
  kRandom,
  /// "explicit": the listed positions.
  kExplicit,
};

[[nodiscard]] std::string_view MethodName(Method method);
[[nodiscard]] std::string_view TaskName(Task task);

/// The team.
struct RobotsConfig {
  int count = 10;
  Placement placement = Placement::kBoundary;
  /// Start positions (kExplicit) and fixed goals (Task::kGoals), one per robot.
  std::vector<Vec2> positions;
  std::vector<Vec2> goals;
  /// Each robot's σ_i is drawn uniformly from [sigma.first, sigma.second] (Σ_i = σ_i² I).
  std::pair<double, double> sigma{0.1, 0.1};
  /// ρ_i = c σ_i, eq. (5) corrected (docs/design.md §3); c = 3 covers 98.9 % in 2-D.
  double confidence_c = 3.0;
  /// v_max in m/s.
  double max_speed = 2.0;
  /// k of u = −k(q̂ − q*), 1/s; nullopt: 1/Δt, so a robot within v_max Δt of q* reaches it
  /// in one step (ours; the paper gives no gain).
  std::optional<double> gain;
  /// Body radius for physical contact, m (Sec. 5.1.1: 0.1 m).
  double body_radius = 0.1;
  /// A goal counts as reached when ‖q̂ − goal‖ ≤ this, m (Task::kGoals).
  double goal_tolerance = 0.1;
};

/// The localization error e = q̂ − q: AR(1) per step, e' = a e + sqrt(1 − a²) σ n, its change
/// clipped to δ = step_sigmas · sqrt(2 (1 − a)) · σ (the stationary std of the change times
/// step_sigmas), then truncated to ‖e‖ ≤ ρ (docs/design.md §6, b_i ≡ ρ_i).
struct LocalizationConfig {
  double correlation = 0.9;
  double step_sigmas = 3.0;
};

/// How the means of the information density move.
enum class DensityMotion {
  /// Sec. 5.1.2: a Gaussian step of std v_max Δt / 2 per step, clipped to v_max Δt. Its net
  /// drift is far below v_max: after T seconds a mean has moved about v_max √(T Δt / 2).
  kRandomWalk,
  /// Ours, for the Fig. 9 experiments: each mean moves at v_max along a heading that turns by
  /// N(0, turn_sigma² Δt) rad a step, so it travels v_max T in T seconds (not the paper's law).
  kHeading,
};

/// The moving information density of Sec. 5.1.2.
struct DensityConfig {
  int components = 20;
  /// σ_env, m.
  double sigma = 3.0;
  /// Max speed of each mean, m/s (a Gaussian random walk, steps clipped).
  double max_speed = 5.0;
  /// DIP and OSP use the dense region ⋃ B(μ_k, dense_sigmas · σ_env) (paper: 3).
  double dense_sigmas = 3.0;
  /// Each component is cut off beyond cutoff_sigmas · σ_env, in the world and in the robots'
  /// centroids (ours: 5; the paper integrates by sampling and gives no cut-off).
  double cutoff_sigmas = 5.0;
  /// The means' step law ("density.motion": "random_walk", default, or "heading").
  DensityMotion motion = DensityMotion::kRandomWalk;
  /// kHeading: the heading's turn rate, rad/√s ("density.turn_sigma").
  double turn_sigma = 0.5;
};

/// The true targets (Task::kTracking).
struct TargetsConfig {
  int count = 10;
  /// Static (Sec. 5.2.1) or a random walk with maximum speed (Sec. 5.2.2).
  bool dynamic = false;
  double max_speed = 1.0;
  /// Expected true births per second along the boundary (dynamic only).
  double birth_rate = 0.01;
};

/// Metric options.
struct MetricsConfig {
  /// Averages (ospa_mean, osp, dip) use the steps with t ≥ from, s.
  double from = 0.0;
  double ospa_cutoff = 10.0;
  double ospa_order = 1.0;
  /// The target extraction behind ospa_mean and ospa_final ("metrics.extraction"): local
  /// maxima over a 5 × 5 window with window mass ≥ 0.5 (default, the paper's lineage) or the
  /// rounded total mass. Both are reported in every tracking trial either way
  /// (ospa_mean_local_maxima, ospa_mean_rounded_mass).
  phd::ExtractionMethod extraction = phd::ExtractionMethod::kLocalMaxima;
  /// Local maxima: the window's half-width k in cells ("metrics.window_half_width", default 2,
  /// a 5 × 5 window) and the least window mass of a peak ("metrics.window_mass_threshold",
  /// default 0.5); phd::ExtractionParams.
  int window_half_width = 2;
  double window_mass_threshold = 0.5;
  /// Local maxima, options (absent by default, the paper lineage; phd::ExtractionParams): the
  /// peak cell's own weight as the test instead of the window mass
  /// ("metrics.cell_weight_threshold", not together with window_mass_threshold), and a lower
  /// threshold for a peak whose window holds one of the previous step's estimates
  /// ("metrics.hold_threshold": one step of memory, ours).
  std::optional<double> cell_weight_threshold;
  std::optional<double> hold_threshold;
  /// Local maxima: the estimate's position ("metrics.position": "window_mean", the default,
  /// or "log_quadratic", an option; phd::PeakPosition).
  phd::PeakPosition position = phd::PeakPosition::kWindowMean;
  /// Local maxima: how many targets a peak stands for ("metrics.targets_per_peak": "one", the
  /// default, or "rounded_mass", an option; phd::TargetsPerPeak).
  phd::TargetsPerPeak targets_per_peak = phd::TargetsPerPeak::kOne;
};

/// The extraction parameters of `method` under the scenario's metrics block.
[[nodiscard]] phd::ExtractionParams ExtractionOf(const MetricsConfig& metrics, phd::ExtractionMethod method);

/// Retransmission timer rounds per epoch under faults when a scenario does not say (SimScenario::
/// retransmit_rounds).
inline constexpr int kDefaultRetransmitRounds = 32;

/// A whole trial.
struct SimScenario {
  std::string name;
  std::vector<std::string> notes;
  double width = 60.0;
  double height = 60.0;
  double duration = 60.0;
  double time_step = 1.0;
  std::uint64_t seed = 1;
  Method method = Method::kCuv;
  Task task = Task::kTracking;
  RobotsConfig robots;
  LocalizationConfig localization;
  /// nullopt: what Prop. 2 needs under the error model, max_i δ_i (finding 11, docs/findings.md).
  std::optional<double> b_buffer;
  /// Alg. 8 move length; nullopt: control::MotionParams' default rule.
  std::optional<double> deadlock_step;
  /// r_comm: a broadcast reaches the robots within this distance of the sender's true
  /// position; nullopt: the environment's diameter (every robot hears every robot).
  std::optional<double> comm_range;
  /// "faults": the faults `cuv explore` and `cuv run` apply when --faults is not given (the
  /// --faults grammar, network::ParseFaultSpec); none by default.
  network::FaultSpec faults;
  /// "timeout": "degrade" (default) ends an epoch that has not completed by its deadline tick
  /// degraded; "wait" is the protocol as printed, which waits for every message forever.
  bool degrade_on_timeout = true;
  /// "retransmit": under faults, how many retransmission timer rounds an unfinished epoch gets
  /// before its deadline (robot::EncodeTimer; each fires when the network has fallen quiet);
  /// 0 is the protocol without retransmission.
  int retransmit_rounds = kDefaultRetransmitRounds;
  /// "timer_choices": for `cuv explore`, how many retransmission timers the exploration may
  /// fire at any point of a run, ahead of quiescence (0 to 8; LoopOptions::early_timers). The
  /// exhaustive search tries every robot and every point for each; `cuv run` ignores it.
  int timer_choices = 0;
  DensityConfig density;
  TargetsConfig targets;
  /// The filter (grid, target and sensor models). The grid is always E.
  phd::PhdParams filter;
  MetricsConfig metrics;
  /// The "sweep" object, kept as written (see sweep.h); null when absent.
  nlohmann::json sweep;
};

/// The robot ids of a team of `count`: 0 … count − 1.
[[nodiscard]] std::vector<int> TeamIds(int count);

/// Validates an already parsed document. Throws network::ScenarioError naming the field.
[[nodiscard]] SimScenario ParseSimScenarioJson(const nlohmann::json& document);

/// Reads and parses a file (strict JSON). Throws network::ScenarioError.
[[nodiscard]] SimScenario ReadSimScenario(const std::string& path);

/// Number of steps, round(duration / Δt).
[[nodiscard]] int StepCount(const SimScenario& scenario);

}  // namespace cuvtrack::sim
