#include "harness/sim/sim_scenario.h"

#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/control/coverage_control.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

using network::ScenarioError;
using nlohmann::json;
using namespace network::json_fields;  // NOLINT: the field readers are this file's vocabulary

constexpr std::array<std::string_view, 2> kMethodNames = {"cuv", "baseline"};
constexpr std::array<std::string_view, 3> kTaskNames = {"tracking", "density", "goals"};
constexpr std::array<std::string_view, 3> kPlacementNames = {"boundary", "random", "explicit"};
constexpr std::array<std::string_view, 2> kMotionNames = {"static", "random_walk"};
constexpr std::array<std::string_view, 21> kTopKeys = {
    "name",    "notes",  "environment", "duration",      "time_step", "seed",    "method",  "task",
    "robots",  "localization", "b_buffer", "deadlock_step", "density", "targets", "filter", "metrics",
    "comm_range", "faults", "timeout", "retransmit", "timer_choices"};
// More rounds than this never help: each costs a pull per waiting pair.
constexpr int kMaxRetransmitRounds = 256;
// Each timer choice multiplies the interleavings an exhaustive search explores.
constexpr int kMaxTimerChoices = 8;
constexpr std::array<std::string_view, 2> kTimeoutNames = {"degrade", "wait"};
constexpr std::array<std::string_view, 11> kRobotKeys = {"count",      "placement",   "positions", "goals",
                                                         "sigma",      "confidence_c", "max_speed", "gain",
                                                         "body_radius", "goal_tolerance", "comment"};
constexpr std::array<std::string_view, 2> kLocalizationKeys = {"correlation", "step_sigmas"};
constexpr std::array<std::string_view, 7> kDensityKeys = {"components", "sigma",  "max_speed", "dense_sigmas",
                                                          "cutoff_sigmas", "motion", "turn_sigma"};
constexpr std::array<std::string_view, 4> kTargetKeys = {"count", "motion", "max_speed", "birth_rate"};
constexpr std::array<std::string_view, 11> kFilterKeys = {"resolution",   "initial_weight",    "survival",
                                                          "birth_rate",   "sensor_range",      "range_sigma",
                                                          "bearing_sigma_deg", "clutter_rate", "grid_spread",
                                                          "detection_probability", "pose_spread"};
constexpr std::array<std::string_view, 10> kMetricKeys = {"from",       "ospa_cutoff",       "ospa_order",
                                                           "extraction", "window_half_width", "window_mass_threshold",
                                                           "cell_weight_threshold", "hold_threshold", "position",
                                                           "targets_per_peak"};
// In the order of phd::PeakPosition.
constexpr std::array<std::string_view, 2> kPeakPositionNames = {"window_mean", "log_quadratic"};
// In the order of phd::TargetsPerPeak.
constexpr std::array<std::string_view, 2> kTargetsPerPeakNames = {"one", "rounded_mass"};
// In the order of phd::ExtractionMethod.
constexpr std::array<std::string_view, 2> kExtractionNames = {"local_maxima", "rounded_mass"};
constexpr int kMaxRobots = 1000;
constexpr int kMaxSteps = 10'000'000;
constexpr double kMaxSide = 1e5;
constexpr double kMinSide = 1e-3;
constexpr double kDensityScaleFraction = 1e-6;
constexpr int kMaxParticles = 1'000'000;

const json* Find(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json& Object(const json& value, const std::string& field) {
  if (!value.is_object()) throw ScenarioError(field, "not an object");
  return value;
}

double Probability(const json& value, const std::string& field) {
  const double p = Number(value, field);
  if (p < 0.0 || p > 1.0) throw ScenarioError(field, "must be in [0, 1]");
  return p;
}

int CountAtLeast(const json& value, const std::string& field, int lo, int hi) {
  return Integer(value, field, lo, hi);
}

std::vector<Vec2> Points(const json& value, const std::string& field) {
  if (!value.is_array()) throw ScenarioError(field, "not an array of [x, y] points");
  std::vector<Vec2> points;
  for (std::size_t k = 0; k < value.size(); ++k) points.push_back(Point(value[k], field + "[" + std::to_string(k) + "]"));
  return points;
}

// A number σ or a [min, max] range.
std::pair<double, double> Sigma(const json& value, const std::string& field) {
  if (value.is_number()) {
    const double s = NonNegative(value, field);
    return {s, s};
  }
  return Range(value, field);
}

std::vector<std::string> Notes(const json& value) {
  if (!value.is_array()) throw ScenarioError("notes", "not an array of strings");
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < value.size(); ++k) {
    if (!value[k].is_string()) throw ScenarioError("notes[" + std::to_string(k) + "]", "not a string");
    notes.push_back(value[k].get<std::string>());
  }
  return notes;
}

void ParseRobots(const json& v, SimScenario* s) {
  Object(v, "robots");
  CheckKeys(v, kRobotKeys, "robots");
  RobotsConfig& r = s->robots;
  if (const json* x = Find(v, "placement")) r.placement = static_cast<Placement>(Choice(*x, kPlacementNames, "robots.placement"));
  if (const json* x = Find(v, "positions")) r.positions = Points(*x, "robots.positions");
  if (const json* x = Find(v, "goals")) r.goals = Points(*x, "robots.goals");
  if (r.placement == Placement::kExplicit) {
    if (r.positions.empty()) throw ScenarioError("robots.positions", "missing (placement \"explicit\")");
    r.count = static_cast<int>(r.positions.size());
    if (const json* x = Find(v, "count"); x != nullptr && CountAtLeast(*x, "robots.count", 1, kMaxRobots) != r.count) {
      throw ScenarioError("robots.count", "differs from the number of positions");
    }
  } else {
    if (!r.positions.empty()) throw ScenarioError("robots.positions", "given, but placement is not \"explicit\"");
    if (const json* x = Find(v, "count")) r.count = CountAtLeast(*x, "robots.count", 1, kMaxRobots);
  }
  if (r.count > kMaxRobots) throw ScenarioError("robots.count", "must be <= " + std::to_string(kMaxRobots));
  if (const json* x = Find(v, "sigma")) r.sigma = Sigma(*x, "robots.sigma");
  if (const json* x = Find(v, "confidence_c")) r.confidence_c = Positive(*x, "robots.confidence_c");
  if (const json* x = Find(v, "max_speed")) r.max_speed = Positive(*x, "robots.max_speed");
  if (const json* x = Find(v, "gain")) r.gain = Positive(*x, "robots.gain");
  if (const json* x = Find(v, "body_radius")) r.body_radius = NonNegative(*x, "robots.body_radius");
  if (const json* x = Find(v, "goal_tolerance")) r.goal_tolerance = Positive(*x, "robots.goal_tolerance");
  if (const json* x = Find(v, "comment"); x != nullptr && !x->is_string()) throw ScenarioError("robots.comment", "not a string");
}

void ParseFilter(const json* v, SimScenario* s) {
  phd::PhdParams& f = s->filter;
  f.grid = phd::GridParams{.origin = Vec2::Zero(), .width = s->width, .height = s->height, .resolution = 1.0};
  f.target = s->targets.dynamic ? phd::DynamicTargetParams() : phd::StaticTargetParams();
  f.target.time_step = s->time_step;
  if (s->targets.dynamic) f.target.max_speed = s->targets.max_speed;
  if (v == nullptr) return;
  Object(*v, "filter");
  CheckKeys(*v, kFilterKeys, "filter");
  if (const json* x = Find(*v, "resolution")) f.grid.resolution = Positive(*x, "filter.resolution");
  if (const json* x = Find(*v, "initial_weight")) f.initial_weight = NonNegative(*x, "filter.initial_weight");
  if (const json* x = Find(*v, "survival")) f.target.survival = Probability(*x, "filter.survival");
  if (const json* x = Find(*v, "birth_rate")) f.target.birth_rate = NonNegative(*x, "filter.birth_rate");
  if (const json* x = Find(*v, "sensor_range")) f.sensor.range = Positive(*x, "filter.sensor_range");
  if (const json* x = Find(*v, "range_sigma")) f.sensor.range_sigma = Positive(*x, "filter.range_sigma");
  if (const json* x = Find(*v, "bearing_sigma_deg")) {
    f.sensor.bearing_sigma = Positive(*x, "filter.bearing_sigma_deg") * std::numbers::pi / 180.0;
  }
  if (const json* x = Find(*v, "clutter_rate")) f.sensor.clutter_rate = NonNegative(*x, "filter.clutter_rate");
  if (const json* x = Find(*v, "detection_probability")) {
    // A constant p_d over the field of view: a two-entry table, flat from 0 to R.
    const double pd = Probability(*x, "filter.detection_probability");
    f.sensor.detection_table_range = {0.0, 1.0};
    f.sensor.detection_table_probability = {pd, pd};
  }
  if (const json* x = Find(*v, "pose_spread")) {
    // The robots' localization error in the likelihood's spread: s² = (the largest σ_i)².
    if (!x->is_boolean()) throw ScenarioError("filter.pose_spread", "not true or false");
    if (x->get<bool>()) f.sensor.pose_variance = s->robots.sigma.second * s->robots.sigma.second;
  }
  if (const json* x = Find(*v, "grid_spread")) {
    if (!x->is_boolean()) throw ScenarioError("filter.grid_spread", "not true or false");
    f.sensor.grid_spread_in_likelihood = x->get<bool>();
  }
  if (!s->targets.dynamic && f.target.birth_rate > 0.0 && Find(*v, "birth_rate") != nullptr) {
    f.target.birth = phd::BirthKind::kBoundary;
  }
}

void CheckPositions(const SimScenario& s) {
  const auto check = [&](const std::vector<Vec2>& points, const std::string& field) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec2& p = points[k];
      if (p.x() < 0.0 || p.x() > s.width || p.y() < 0.0 || p.y() > s.height) {
        throw ScenarioError(field + "[" + std::to_string(k) + "]", "outside the environment [0, " + std::to_string(s.width) +
                                                                        "] x [0, " + std::to_string(s.height) + "]");
      }
    }
  };
  check(s.robots.positions, "robots.positions");
  check(s.robots.goals, "robots.goals");
  const std::vector<Vec2>& p = s.robots.positions;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (p[i] == p[j]) {
        throw ScenarioError("robots.positions[" + std::to_string(i) + "]", "coincides with robots.positions[" + std::to_string(j) + "]");
      }
    }
  }
}

// The models' own checks (e.g. a grid resolution that must divide the environment), reported
// as bad input rather than found in the middle of a run.
// A σ_env far below the environment's scale cannot be represented: the components' cut-off
// boxes fall below the geometry's resolution, so the centroid quadrature and the dense region
// come out as zero, and OSP and DIP with them, without any error.
void CheckDensityScale(const SimScenario& s) {
  const double smallest = kDensityScaleFraction * std::hypot(s.width, s.height);
  if (s.density.sigma < smallest) {
    std::ostringstream message;
    message << std::setprecision(3) << "below " << smallest << " m (1e-6 x the environment's diameter): too small to integrate";
    throw ScenarioError("density.sigma", message.str());
  }
}

void CheckModels(const SimScenario& s) {
  try {
    if (s.task == Task::kTracking) static_cast<void>(phd::PhdFilter(s.filter));
    control::MotionParams motion;
    motion.gain = s.robots.gain.value_or(1.0 / s.time_step);
    motion.max_speed = s.robots.max_speed;
    motion.time_step = s.time_step;
    motion.b_buffer = s.b_buffer.value_or(0.0);
    motion.deadlock_step = s.deadlock_step.value_or(0.0);
    control::ValidateMotionParams(motion);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(s.task == Task::kTracking ? "filter" : "robots", e.what());
  }
}

}  // namespace

phd::ExtractionParams ExtractionOf(const MetricsConfig& metrics, phd::ExtractionMethod method) {
  return {.method = method,
          .window_half_width = metrics.window_half_width,
          .window_mass_threshold = metrics.window_mass_threshold,
          .cell_weight_threshold = metrics.cell_weight_threshold,
          .hold_threshold = metrics.hold_threshold,
          .position = metrics.position,
          .targets_per_peak = metrics.targets_per_peak};
}

std::string_view MethodName(Method method) { return kMethodNames.at(static_cast<std::size_t>(method)); }
std::string_view TaskName(Task task) { return kTaskNames.at(static_cast<std::size_t>(task)); }

std::vector<int> TeamIds(int count) {
  std::vector<int> ids(static_cast<std::size_t>(std::max(count, 0)));
  for (int k = 0; k < count; ++k) ids[static_cast<std::size_t>(k)] = k;
  return ids;
}

namespace {

// The sections of a scenario file, each parsed by one function below, in the order
// ParseSimScenarioJson reads them (so that of two bad fields the same one is reported first).

void ParseEnvironment(const json& body, SimScenario* s) {
  const json& env = Object(Require(body, "environment", ""), "environment");
  CheckKeys(env, std::array<std::string_view, 2>{"width", "height"}, "environment");
  s->width = Positive(Require(env, "width", "environment"), "environment.width");
  s->height = Positive(Require(env, "height", "environment"), "environment.height");
  if (s->width > kMaxSide || s->height > kMaxSide || s->width < kMinSide || s->height < kMinSide) {
    throw ScenarioError("environment", "sides must be in [1e-3, 1e5] m");
  }
}

// duration and time_step, then seed, method and task.
void ParseRunShape(const json& body, SimScenario* s) {
  s->duration = Positive(Require(body, "duration", ""), "duration");
  if (const json* x = Find(body, "time_step")) s->time_step = Positive(*x, "time_step");
  if (s->duration / s->time_step > kMaxSteps) throw ScenarioError("duration", "more than 1e7 steps of time_step");
  if (StepCount(*s) < 1) throw ScenarioError("duration", "shorter than one time_step");
  if (const json* x = Find(body, "seed")) {
    if (!x->is_number_unsigned()) throw ScenarioError("seed", "not a non-negative integer");
    s->seed = x->get<std::uint64_t>();
  }
  if (const json* x = Find(body, "method")) s->method = static_cast<Method>(Choice(*x, kMethodNames, "method"));
  s->task = static_cast<Task>(Choice(Require(body, "task", ""), kTaskNames, "task"));
}

void ParseLocalization(const json& body, SimScenario* s) {
  const json* x = Find(body, "localization");
  if (x == nullptr) return;
  Object(*x, "localization");
  CheckKeys(*x, kLocalizationKeys, "localization");
  if (const json* y = Find(*x, "correlation")) {
    s->localization.correlation = Number(*y, "localization.correlation");
    if (s->localization.correlation < 0.0 || s->localization.correlation >= 1.0) {
      throw ScenarioError("localization.correlation", "must be in [0, 1)");
    }
  }
  if (const json* y = Find(*x, "step_sigmas")) s->localization.step_sigmas = Positive(*y, "localization.step_sigmas");
}

// b_buffer and deadlock_step (the motion), then the network: comm_range, faults, timeout,
// retransmit and timer_choices.
void ParseMotionAndNetwork(const json& body, SimScenario* s) {
  if (const json* x = Find(body, "b_buffer")) {
    if (!(x->is_string() && x->get<std::string>() == "auto")) s->b_buffer = NonNegative(*x, "b_buffer");
  }
  if (const json* x = Find(body, "deadlock_step")) s->deadlock_step = Positive(*x, "deadlock_step");
  if (const json* x = Find(body, "comm_range")) s->comm_range = Positive(*x, "comm_range");
  if (const json* x = Find(body, "faults")) {
    if (!x->is_string()) throw ScenarioError("faults", "not a string (the --faults grammar)");
    s->faults = network::ParseFaultSpec(x->get<std::string>(), TeamIds(s->robots.count), "faults");
  }
  if (const json* x = Find(body, "timeout")) s->degrade_on_timeout = Choice(*x, kTimeoutNames, "timeout") == 0;
  if (const json* x = Find(body, "retransmit")) s->retransmit_rounds = CountAtLeast(*x, "retransmit", 0, kMaxRetransmitRounds);
  if (const json* x = Find(body, "timer_choices")) s->timer_choices = CountAtLeast(*x, "timer_choices", 0, kMaxTimerChoices);
}

DensityMotion ParseDensityMotion(const json& value) {
  if (value == "random_walk") return DensityMotion::kRandomWalk;
  if (value == "heading") return DensityMotion::kHeading;
  throw ScenarioError("density.motion", "must be \"random_walk\" or \"heading\"");
}

void ParseDensity(const json& body, SimScenario* s) {
  const json* x = Find(body, "density");
  if (x == nullptr) return;
  if (s->task != Task::kDensity) throw ScenarioError("density", "given, but task is not \"density\"");
  Object(*x, "density");
  CheckKeys(*x, kDensityKeys, "density");
  if (const json* y = Find(*x, "components")) s->density.components = CountAtLeast(*y, "density.components", 1, 1000);
  if (const json* y = Find(*x, "sigma")) s->density.sigma = Positive(*y, "density.sigma");
  if (const json* y = Find(*x, "max_speed")) s->density.max_speed = NonNegative(*y, "density.max_speed");
  if (const json* y = Find(*x, "dense_sigmas")) s->density.dense_sigmas = Positive(*y, "density.dense_sigmas");
  if (const json* y = Find(*x, "cutoff_sigmas")) s->density.cutoff_sigmas = Positive(*y, "density.cutoff_sigmas");
  if (const json* y = Find(*x, "motion")) s->density.motion = ParseDensityMotion(*y);
  if (const json* y = Find(*x, "turn_sigma")) s->density.turn_sigma = NonNegative(*y, "density.turn_sigma");
  CheckDensityScale(*s);
}

void ParseTargets(const json& body, SimScenario* s) {
  const json* x = Find(body, "targets");
  if (x == nullptr) return;
  if (s->task != Task::kTracking) throw ScenarioError("targets", "given, but task is not \"tracking\"");
  Object(*x, "targets");
  CheckKeys(*x, kTargetKeys, "targets");
  if (const json* y = Find(*x, "count")) s->targets.count = CountAtLeast(*y, "targets.count", 0, 100000);
  if (const json* y = Find(*x, "motion")) s->targets.dynamic = Choice(*y, kMotionNames, "targets.motion") == 1;
  if (const json* y = Find(*x, "max_speed")) s->targets.max_speed = NonNegative(*y, "targets.max_speed");
  if (const json* y = Find(*x, "birth_rate")) s->targets.birth_rate = NonNegative(*y, "targets.birth_rate");
}

// "filter" (tracking only), and the particle count it gives on the environment.
void ParseFilterSection(const json& body, SimScenario* s) {
  if (Find(body, "filter") != nullptr && s->task != Task::kTracking) {
    throw ScenarioError("filter", "given, but task is not \"tracking\"");
  }
  ParseFilter(Find(body, "filter"), s);
  if (s->task == Task::kTracking) {
    const double cells = std::ceil(s->width / s->filter.grid.resolution) * std::ceil(s->height / s->filter.grid.resolution);
    if (cells > kMaxParticles) throw ScenarioError("filter.resolution", "more than 1e6 particles on the environment");
  }
}

// The local-maxima options of the metrics block (MetricsConfig::cell_weight_threshold,
// hold_threshold, position, targets_per_peak).
void ParseExtractionOptions(const json& block, MetricsConfig* metrics) {
  if (const json* y = Find(block, "cell_weight_threshold")) {
    if (Find(block, "window_mass_threshold") != nullptr) {
      throw ScenarioError("metrics.cell_weight_threshold", "given with metrics.window_mass_threshold: give one peak test");
    }
    metrics->cell_weight_threshold = Positive(*y, "metrics.cell_weight_threshold");
  }
  if (const json* y = Find(block, "hold_threshold")) metrics->hold_threshold = Positive(*y, "metrics.hold_threshold");
  if (const json* y = Find(block, "position")) {
    metrics->position = static_cast<phd::PeakPosition>(Choice(*y, kPeakPositionNames, "metrics.position"));
  }
  if (const json* y = Find(block, "targets_per_peak")) {
    metrics->targets_per_peak = static_cast<phd::TargetsPerPeak>(Choice(*y, kTargetsPerPeakNames, "metrics.targets_per_peak"));
  }
}

void ParseMetrics(const json& body, SimScenario* s) {
  if (const json* x = Find(body, "metrics")) {
    Object(*x, "metrics");
    CheckKeys(*x, kMetricKeys, "metrics");
    if (const json* y = Find(*x, "from")) s->metrics.from = NonNegative(*y, "metrics.from");
    if (const json* y = Find(*x, "ospa_cutoff")) s->metrics.ospa_cutoff = Positive(*y, "metrics.ospa_cutoff");
    if (const json* y = Find(*x, "ospa_order")) {
      s->metrics.ospa_order = Number(*y, "metrics.ospa_order");
      if (s->metrics.ospa_order < 1.0) throw ScenarioError("metrics.ospa_order", "must be >= 1");
    }
    if (const json* y = Find(*x, "extraction")) {
      s->metrics.extraction = static_cast<phd::ExtractionMethod>(Choice(*y, kExtractionNames, "metrics.extraction"));
    }
    if (const json* y = Find(*x, "window_half_width")) s->metrics.window_half_width = Integer(*y, "metrics.window_half_width", 0, 50);
    if (const json* y = Find(*x, "window_mass_threshold")) {
      s->metrics.window_mass_threshold = Positive(*y, "metrics.window_mass_threshold");
    }
    ParseExtractionOptions(*x, &s->metrics);
  }
  if (s->metrics.from >= s->duration) throw ScenarioError("metrics.from", "not before the end of the trial");
}

void CheckGoals(const SimScenario& s) {
  if (s.task == Task::kGoals) {
    if (s.robots.goals.size() != static_cast<std::size_t>(s.robots.count)) {
      throw ScenarioError("robots.goals", "task \"goals\" needs one goal per robot");
    }
  } else if (!s.robots.goals.empty()) {
    throw ScenarioError("robots.goals", "given, but task is not \"goals\"");
  }
}

}  // namespace

SimScenario ParseSimScenarioJson(const json& document) {
  if (!document.is_object()) throw ScenarioError("", "the scenario is not a JSON object");
  json body = document;
  SimScenario s;
  if (const auto it = body.find("sweep"); it != body.end()) {
    s.sweep = *it;
    body.erase(it);
  }
  body.erase("paper");  // the paper's claims about a sweep (sim::ParsePaperBlock), no part of a trial
  CheckKeys(body, kTopKeys, "");
  if (const json* x = Find(body, "name")) {
    if (!x->is_string()) throw ScenarioError("name", "not a string");
    s.name = x->get<std::string>();
  }
  if (const json* x = Find(body, "notes")) s.notes = Notes(*x);
  ParseEnvironment(body, &s);
  ParseRunShape(body, &s);
  ParseRobots(Require(body, "robots", ""), &s);
  ParseLocalization(body, &s);
  ParseMotionAndNetwork(body, &s);
  ParseDensity(body, &s);
  ParseTargets(body, &s);
  ParseFilterSection(body, &s);
  ParseMetrics(body, &s);
  CheckGoals(s);
  CheckPositions(s);
  CheckModels(s);
  return s;
}

SimScenario ReadSimScenario(const std::string& path) {
  return ParseSimScenarioJson(network::ParseStrictJson(network::ReadTextFile(path)));
}

int StepCount(const SimScenario& scenario) { return static_cast<int>(std::llround(scenario.duration / scenario.time_step)); }

}  // namespace cuvtrack::sim
