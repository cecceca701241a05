/// @file
/// The float CUV cells against the exact oracle (core/oracle/exact_cuv.h): for small generated
/// teams, every cell is certified, i.e. C_i ⊇ conv(U_i) exactly (each exact corner of U_i is
/// inside the float polygon by exact orientation tests), d_H(C_i, conv(U_i)) ≤ 4 ·
/// tolerance_fraction · diam(E), and the CUV neighbours agree with the exact ones except for
/// robots whose exact arc on ∂U_i is below 20 × the resolution. Small teams keep it cheap; a
/// deeper search is `RC_PARAMS="max_success=3000" build/release/properties/exact/exact_cuv_properties`
/// (ci/deep). testing/rapidcheck_defaults.cpp explains RC_PARAMS and replays.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/environment.h"
#include "core/geometry/test/cuv_regression_teams.h"
#include "core/oracle/exact_cuv.h"
#include "properties/generators.h"

namespace cuvtrack::properties {
namespace {

using geometry::Environment;

std::string Describe(const Scenario& s, std::size_t i, const geometry::CuvCell& cell,
                     const oracle::CellCertificate& c, double diameter) {
  std::ostringstream os;
  os << std::setprecision(17) << "robot id " << s.robots[i].id << " (" << s.family << "): contains=" << c.contains
     << " outside=" << c.outside / diameter << " diam, d_H=" << c.hausdorff / diameter
     << " diam (bound " << c.hausdorff_bound / diameter << ")";
  os << ", missing {";
  for (int id : c.missing) os << ' ' << id;
  os << " }, overlap disagreements {";
  for (int id : c.spurious) os << ' ' << id;
  os << " }\nexact neighbours:";
  for (const oracle::ExactNeighbor& n : c.exact.neighbors) os << ' ' << n.id << " (arc ≥ " << n.arc_lower_bound / diameter << " diam)";
  os << "\nfloat neighbours:";
  for (int id : cell.cuv_neighbors) os << ' ' << id;
  os << "\nexact hull:";
  for (const Vec2& v : c.exact.hull) os << " [" << v.x() << ", " << v.y() << ']';
  os << "\nfloat cell:";
  for (const Vec2& v : cell.polygon) os << " [" << v.x() << ", " << v.y() << ']';
  return os.str();
}

/// Certifies every robot's float cell (teams are small). The exact kernel must not leave its
/// "Core_Diagnostics" file in the working directory (exact_cuv.cpp, SafeSqrt).
void CheckCertified(const Scenario& s) {
  const bool diagnostics_before = std::filesystem::exists("Core_Diagnostics");
  const Environment environment(s.environment);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const geometry::CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
    const oracle::CellCertificate certificate = oracle::CertifyCuvCell(environment, s.robots, i, cell);
    if (!certificate.certified()) RC_FAIL(Describe(s, i, cell, certificate, environment.diameter()));
  }
  if (!diagnostics_before && std::filesystem::exists("Core_Diagnostics"))
    RC_FAIL("the exact kernel wrote Core_Diagnostics (" + s.family + ")");
}

constexpr int kMaxRobots = 7;

rc::Gen<Placement> GenAnyPlacement() {
  return rc::gen::element(Placement::kUniform, Placement::kCollinear, Placement::kGrid, Placement::kNearWalls,
                          Placement::kClustered, Placement::kCocircular, Placement::kNearCorner);
}

RC_GTEST_PROP(ExactCuvProperties, EveryFamilyIsCertified, ()) {
  CheckCertified(*GenScenario(*GenAnyPlacement(), RhoMode::kAny, kMaxRobots));
}

RC_GTEST_PROP(ExactCuvProperties, CollinearTeamsAreCertified, ()) {
  CheckCertified(*GenScenario(Placement::kCollinear, RhoMode::kAny, kMaxRobots));
}

RC_GTEST_PROP(ExactCuvProperties, CocircularTeamsAreCertified, ()) {
  CheckCertified(*GenScenario(Placement::kCocircular, RhoMode::kAny, kMaxRobots));
}

RC_GTEST_PROP(ExactCuvProperties, NearTouchingBallsAreCertified, ()) {
  CheckCertified(*GenScenario(*GenAnyPlacement(), RhoMode::kNearTouching, kMaxRobots));
}

RC_GTEST_PROP(ExactCuvProperties, NearCornerTeamsAreCertified, ()) {
  CheckCertified(*GenScenario(Placement::kNearCorner, RhoMode::kAny, kMaxRobots));
}

RC_GTEST_PROP(ExactCuvProperties, GridAlignedTeamsAreCertified, ()) {
  CheckCertified(*GenScenario(Placement::kGrid, RhoMode::kAny, kMaxRobots));
}

/// The teams of findings 23, 24, 25 and 34 and the ρ = 0 team at 2.37 × the tolerance
/// (core/geometry/test/cuv_regression_teams.h), certified.
TEST(ExactCuvProperties, FindingTeamsAreCertified) {
  namespace t = geometry::test;
  const std::pair<const char*, t::RegressionTeam> teams[] = {
      {"finding-23", t::PackedPairFarAway()},   {"finding-24", t::CrossingJustInsideACorner()},
      {"finding-25", t::ShallowCorner()},       {"finding-34", t::NeedleIntoACorner()},
      {"parallel-bisectors", t::NearlyParallelBisectors()}};
  for (const auto& [name, team] : teams) {
    const Scenario s{name, team.environment, team.robots};
    const Environment environment(s.environment);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const geometry::CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
      const oracle::CellCertificate certificate = oracle::CertifyCuvCell(environment, s.robots, i, cell);
      EXPECT_TRUE(certificate.certified()) << Describe(s, i, cell, certificate, environment.diameter());
    }
  }
}

}  // namespace
}  // namespace cuvtrack::properties
