#include "onboard/team_file.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include "core/robot/robot_agent.h"
#include "onboard/internal/json_fields.h"
#include "onboard/phd_params_json.h"

namespace cuvtrack::onboard {
namespace {

using internal::Fields;
using internal::FailAt;
using nlohmann::json;

constexpr int kMaxTeam = 100000;

json PointJson(const geometry::Vec2& p) { return json::array({p.x(), p.y()}); }

std::vector<geometry::Vec2> ParseEnvironment(const json& value) {
  if (!value.is_array() || value.size() < 3) FailAt("environment", "not an array of at least 3 points");
  std::vector<geometry::Vec2> vertices;
  for (std::size_t k = 0; k < value.size(); ++k) vertices.push_back(internal::PointOf(value[k], "environment[" + std::to_string(k) + "]"));
  return vertices;
}

void ParseMotion(const json& value, TeamFile* team) {
  const Fields f(value, "motion", {"gain", "max_speed", "deadlock_step"});
  team->gain = f.Positive("gain");
  team->max_speed = f.NonNegative("max_speed");
  team->deadlock_step = f.NonNegative("deadlock_step");
}

std::vector<RobotEntry> ParseRobots(const json& value) {
  if (!value.is_array() || value.empty() || value.size() > kMaxTeam) FailAt("robots", "not an array of 1 to 100000 robots");
  std::vector<RobotEntry> robots;
  for (std::size_t k = 0; k < value.size(); ++k) {
    const Fields f(value[k], "robots[" + std::to_string(k) + "]", {"arrival_tolerance", "goal"});
    RobotEntry r;
    r.arrival_tolerance = f.NonNegative("arrival_tolerance");
    if (!f.IsNull("goal")) r.goal = f.Point("goal");
    robots.push_back(r);
  }
  return robots;
}

void ParseDensity(const json& value, TeamFile* team) {
  if (value.is_null()) return;
  const Fields f(value, "density", {"sigma", "cutoff_sigmas"});
  team->density_sigma = f.Positive("sigma");
  team->density_cutoff_sigmas = f.Positive("cutoff_sigmas");
}

void ParseSilence(const json& value, TeamFile* team) {
  const Fields f(value, "silence", {"stale_beacon_epochs", "degrade_on_deadline", "retransmit"});
  team->stale_beacon_epochs = f.Integer("stale_beacon_epochs", 0, 1000);
  team->degrade_on_deadline = f.Boolean("degrade_on_deadline");
  team->retransmit = f.Boolean("retransmit");
}

control::CellMethod ParseMethod(const Fields& f) {
  const std::string method = f.String("method");
  if (method == "cuv") return control::CellMethod::kCuv;
  if (method == "baseline") return control::CellMethod::kBaseline;
  FailAt("method", "not \"cuv\" or \"baseline\"");
}

}  // namespace

TeamModels MakeTeamModels(const TeamFile& team) {
  TeamModels models;
  try {
    models.environment = std::make_shared<const geometry::Environment>(team.environment);
  } catch (const std::invalid_argument& e) {
    FailAt("environment", e.what());
  }
  if (team.tracking) {
    try {
      models.phd = std::make_shared<const agent::PhdContext>(*team.tracking);
    } catch (const std::invalid_argument& e) {
      FailAt("tracking", e.what());
    }
  }
  return models;
}

robot::RobotConfig MakeRobotConfig(const TeamFile& team, const TeamModels& models, int id) {
  if (id < 0 || id >= team.team_size()) {
    throw std::invalid_argument("robot id " + std::to_string(id) + " outside the team of " + std::to_string(team.team_size()));
  }
  const RobotEntry& r = team.robots[static_cast<std::size_t>(id)];
  robot::RobotConfig c;
  c.id = id;
  c.environment = models.environment;
  c.method = team.method;
  c.b_buffer = team.b_buffer;
  c.comm_range = team.comm_range;
  c.max_rho = team.max_rho;
  c.motion = control::MotionParams{.gain = team.gain,
                                   .max_speed = team.max_speed,
                                   .time_step = team.time_step,
                                   .b_buffer = team.b_buffer,
                                   .deadlock_step = team.deadlock_step,
                                   .arrival_tolerance = r.arrival_tolerance};
  c.goal = r.goal;
  c.phd = models.phd;
  c.density_sigma = team.density_sigma;
  c.density_cutoff_sigmas = team.density_cutoff_sigmas;
  c.degrade_on_deadline = team.degrade_on_deadline;
  c.stale_beacon_epochs = team.stale_beacon_epochs;
  c.retransmit = team.retransmit;
  return c;
}

std::vector<robot::RobotAgent> MakeTeamRobots(const TeamFile& team) {
  const TeamModels models = MakeTeamModels(team);
  std::vector<robot::RobotAgent> robots;
  for (int k = 0; k < team.team_size(); ++k) robots.emplace_back(MakeRobotConfig(team, models, k));
  return robots;
}

TeamFile ParseTeamFile(std::string_view text) {
  const json document = internal::ParseJsonWithoutRepeats(text);
  const Fields f(document, "",
                 {"cuv_team", "time_step", "method", "environment", "b_buffer", "comm_range", "max_rho", "confidence_c", "motion", "robots",
                  "tracking", "density", "silence"});
  if (f.Integer("cuv_team", 0, std::numeric_limits<int>::max()) != kTeamFileVersion) FailAt("cuv_team", "unsupported version");
  TeamFile team;
  team.time_step = f.Positive("time_step");
  team.method = ParseMethod(f);
  team.environment = ParseEnvironment(f.at("environment"));
  team.b_buffer = f.NonNegative("b_buffer");
  team.comm_range = f.Positive("comm_range");
  team.max_rho = f.NonNegative("max_rho");
  team.confidence_c = f.Positive("confidence_c");
  ParseMotion(f.at("motion"), &team);
  team.robots = ParseRobots(f.at("robots"));
  if (!f.IsNull("tracking")) team.tracking = ParsePhdParams(f.at("tracking"), "tracking");
  ParseDensity(f.at("density"), &team);
  ParseSilence(f.at("silence"), &team);
  // What the robot refuses is bad input too: build one robot to find it now.
  const TeamModels models = MakeTeamModels(team);
  try {
    static_cast<void>(robot::RobotAgent(MakeRobotConfig(team, models, 0)));
  } catch (const std::invalid_argument& e) {
    FailAt("team file", e.what());
  }
  return team;
}

json TeamFileJson(const TeamFile& team) {
  json environment = json::array();
  for (const geometry::Vec2& p : team.environment) environment.push_back(PointJson(p));
  json robots = json::array();
  for (const RobotEntry& r : team.robots) robots.push_back({{"arrival_tolerance", r.arrival_tolerance}, {"goal", r.goal ? PointJson(*r.goal) : json()}});
  return json{{"cuv_team", kTeamFileVersion},
              {"time_step", team.time_step},
              {"method", team.method == control::CellMethod::kCuv ? "cuv" : "baseline"},
              {"environment", std::move(environment)},
              {"b_buffer", team.b_buffer},
              {"comm_range", team.comm_range},
              {"max_rho", team.max_rho},
              {"confidence_c", team.confidence_c},
              {"motion", {{"gain", team.gain}, {"max_speed", team.max_speed}, {"deadlock_step", team.deadlock_step}}},
              {"robots", std::move(robots)},
              {"tracking", team.tracking ? PhdParamsJson(*team.tracking) : json()},
              {"density", team.density_sigma > 0.0 ? json{{"sigma", team.density_sigma}, {"cutoff_sigmas", team.density_cutoff_sigmas}} : json()},
              {"silence",
               {{"stale_beacon_epochs", team.stale_beacon_epochs}, {"degrade_on_deadline", team.degrade_on_deadline}, {"retransmit", team.retransmit}}}};
}

TeamFile ReadTeamFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw TeamFileError(path + ": cannot be read: no such file");
  if (!std::filesystem::is_regular_file(status)) throw TeamFileError(path + ": cannot be read: not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > static_cast<std::uintmax_t>(kMaxTeamFileBytes)) throw TeamFileError(path + ": cannot be read: larger than 64 MiB");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(size))) throw TeamFileError(path + ": cannot be read");
  try {
    return ParseTeamFile(text);
  } catch (const TeamFileError& e) {
    throw TeamFileError(path + ": " + e.what());
  }
}

std::string FormatTeamFile(const TeamFile& team) { return TeamFileJson(team).dump() + "\n"; }

}  // namespace cuvtrack::onboard
