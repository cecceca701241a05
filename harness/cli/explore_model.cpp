#include "harness/cli/explore_model.h"

#include "harness/network/protocol_model.h"
#include "harness/network/scenario.h"
#include "harness/network/strict_json.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::cli {

ExploreTarget BuildExploreTarget(const nlohmann::json& document) {
  if (document.is_object() && document.contains("task")) {
    const sim::SimScenario scenario = sim::ParseSimScenarioJson(document);
    network::Model model = sim::BuildClosedLoopModel(scenario);
    std::vector<std::string> properties = model.properties;
    return ExploreTarget{.model = std::move(model), .source = document, .properties = std::move(properties), .protocol = "robot"};
  }
  network::Scenario scenario = network::ParseScenarioJson(document);
  network::Model model = network::BuildModel(scenario);
  return ExploreTarget{.model = std::move(model),
                       .source = scenario.source,
                       .properties = scenario.properties,
                       .protocol = std::string(network::ProtocolName(scenario.protocol))};
}

ExploreTarget ReadExploreTarget(const std::string& path) {
  return BuildExploreTarget(network::ParseStrictJson(network::ReadTextFile(path)));
}

}  // namespace cuvtrack::cli
