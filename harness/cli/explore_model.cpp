#include "harness/cli/explore_model.h"

#include <algorithm>

#include "harness/network/faults.h"
#include "harness/network/protocol_model.h"
#include "harness/network/scenario.h"
#include "harness/network/strict_json.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::cli {

ExploreTarget BuildExploreTarget(const nlohmann::json& document, const network::FaultSpec* faults) {
  if (document.is_object() && document.contains("task")) {
    const sim::SimScenario scenario = sim::ParseSimScenarioJson(document);
    const network::FaultSpec spec = faults != nullptr ? *faults : scenario.faults;
    network::CheckFaultsNameTeam(spec, sim::TeamIds(scenario.robots.count));
    network::Model model = sim::BuildClosedLoopModel(scenario, std::nullopt, spec);
    network::ConfigureWorld(spec, &model.initial);
    std::vector<std::string> properties = model.properties;
    return ExploreTarget{
        .model = std::move(model), .source = document, .properties = std::move(properties), .protocol = "robot", .faults = spec};
  }
  network::Scenario scenario = network::ParseScenarioJson(document);
  network::Model model = network::BuildModel(scenario);
  network::FaultSpec spec = faults != nullptr ? *faults : network::FaultSpec{};
  std::vector<int> ids;
  for (const network::ScenarioRobot& r : scenario.robots) ids.push_back(r.id);
  std::sort(ids.begin(), ids.end());
  network::CheckFaultsNameTeam(spec, ids);
  network::ConfigureWorld(spec, &model.initial);
  return ExploreTarget{.model = std::move(model),
                       .source = scenario.source,
                       .properties = scenario.properties,
                       .protocol = std::string(network::ProtocolName(scenario.protocol)),
                       .faults = std::move(spec)};
}

ExploreTarget ReadExploreTarget(const std::string& path, const network::FaultSpec* faults) {
  return BuildExploreTarget(network::ParseStrictJson(network::ReadTextFile(path)), faults);
}

}  // namespace cuvtrack::cli
