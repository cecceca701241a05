#include "properties/phd/phd_generators.h"

#include "properties/generators.h"

#include <cmath>
#include <iomanip>
#include <numbers>

namespace cuvtrack::properties {
namespace {

using geometry::Vec2;

// Three robots at 120° around the grid centre, radius d, with ρ large enough that all three
// cells share a region; the rest of the team random.
void MakeThreeWay(network::PhdScenario& s, double radius, double rho) {
  const Vec2 centre(s.params.grid.width / 2.0, s.params.grid.height / 2.0);
  for (auto& epoch : s.team) {
    for (std::size_t k = 0; k < 3 && k < epoch.size(); ++k) {
      const double angle = 2.0 * std::numbers::pi * static_cast<double>(k) / 3.0 + 0.1 * static_cast<double>(&epoch - &s.team[0]);
      epoch[k].position = centre + radius * Vec2(std::cos(angle), std::sin(angle));
      epoch[k].rho = rho;
    }
    // Others keep their generated place unless it clashes with the three; then push them out.
    for (std::size_t k = 3; k < epoch.size(); ++k) {
      if ((epoch[k].position - centre).norm() < radius + rho + epoch[k].rho + 0.1) {
        epoch[k].position = Vec2(0.5 + 0.7 * static_cast<double>(k), 0.5);
        epoch[k].rho = 0.05;
      }
    }
  }
}

}  // namespace

std::string PhdCaseKindName(PhdCaseKind kind) {
  switch (kind) {
    case PhdCaseKind::kRandom: return "random";
    case PhdCaseKind::kGridAligned: return "grid_aligned";
    case PhdCaseKind::kThreeWay: return "three_way";
    case PhdCaseKind::kWideSensor: return "wide_sensor";
    case PhdCaseKind::kCrossing: return "crossing";
  }
  return "unknown";
}

void showValue(const PhdCase& value, std::ostream& os) {
  const network::PhdScenario& s = value.scenario;
  os << std::setprecision(17) << PhdCaseKindName(value.kind) << " case: grid " << s.params.grid.width << " x "
     << s.params.grid.height << " h " << s.params.grid.resolution << ", R " << s.params.sensor.range << ", "
     << (s.params.target.motion == phd::MotionKind::kStatic ? "static" : "random-walk") << " targets, seed " << s.seed
     << ", variant " << static_cast<int>(s.variant) << "\n";
  for (std::size_t e = 0; e < s.team.size(); ++e) {
    os << "  epoch " << e << ":";
    for (const geometry::RobotEstimate& r : s.team[e]) os << " {" << r.id << ", (" << r.position.x() << ", " << r.position.y() << "), " << r.rho << "}";
    if (e > 0) {
      os << " targets";
      for (const Vec2& t : s.targets[e - 1]) os << " (" << t.x() << ", " << t.y() << ")";
    }
    os << "\n";
  }
}

rc::Gen<PhdCase> GenPhdCase(int min_robots, int max_robots, int max_epochs) {
  return rc::gen::exec([=] {
    PhdCase c;
    c.kind = *rc::gen::element(PhdCaseKind::kRandom, PhdCaseKind::kGridAligned, PhdCaseKind::kThreeWay,
                               PhdCaseKind::kWideSensor, PhdCaseKind::kCrossing);
    network::PhdGeneratorOptions o;
    o.robots = *rc::gen::inRange(min_robots, max_robots + 1);
    if (c.kind == PhdCaseKind::kThreeWay) o.robots = std::max(o.robots, 3);
    o.epochs = *rc::gen::inRange(1, max_epochs + 1);
    o.targets = *rc::gen::inRange(1, 6);
    o.seed = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
    o.width = static_cast<double>(*rc::gen::inRange(10, 15));
    o.height = static_cast<double>(*rc::gen::inRange(10, 15));
    o.sensor_range = *rc::gen::element(1.5, 2.5, 3.0);
    o.dynamic_targets = *rc::gen::arbitrary<bool>();
    switch (c.kind) {
      case PhdCaseKind::kRandom:
        break;
      case PhdCaseKind::kGridAligned:
        o.rho_min = o.rho_max = 0.0;
        o.grid_aligned = true;
        break;
      case PhdCaseKind::kThreeWay:
        break;
      case PhdCaseKind::kWideSensor:
        o.sensor_range = *rc::gen::element(5.0, 7.0, 9.0);
        break;
      case PhdCaseKind::kCrossing:
        o.robot_step = *rc::gen::element(3.0, 5.0);
        o.rho_min = 0.05;
        o.rho_max = 0.2;
        break;
    }
    c.scenario = network::GeneratePhdScenario(o);
    c.scenario.params.sensor.clutter_rate = *rc::gen::element(0.04, 0.5, 2.0);
    if (c.kind == PhdCaseKind::kThreeWay) {
      const double radius = *rc::gen::element(1.0, 1.5, 2.0);
      MakeThreeWay(c.scenario, radius, radius * *rc::gen::element(0.3, 0.5, 0.7));
    }
    // Sparse ids in random order (the same for every epoch): listing order is not id order.
    const std::vector<int> ids = *GenSparseIds(c.scenario.team.front().size());
    for (auto& epoch : c.scenario.team)
      for (std::size_t k = 0; k < epoch.size(); ++k) epoch[k].id = ids[k];
    return c;
  });
}

}  // namespace cuvtrack::properties
