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

#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/environment.h"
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

/// Certifies every robot's float cell (teams are small).
void CheckCertified(const Scenario& s) {
  const Environment environment(s.environment);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const geometry::CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
    const oracle::CellCertificate certificate = oracle::CertifyCuvCell(environment, s.robots, i, cell);
    if (!certificate.certified()) RC_FAIL(Describe(s, i, cell, certificate, environment.diameter()));
  }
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

/// The teams of findings 23 and 24 (core/geometry/test/cuv_cell_test.cpp), certified.
TEST(ExactCuvProperties, FindingTeamsAreCertified) {
  const Scenario packed{"finding-23",
                        {{-5.4234154128035961, 19.232105944063338}, {-4.0260223582249672, 17.790528983359227},
                         {0.5477929645879327, 15.256131779423159}, {5.466483757898347, 14.599123180763025},
                         {6.3075164925241074, 15.178210034631302}, {5.402644988973444, 17.592805766176067},
                         {4.1672422129178814, 18.669737773450343}, {2.7726876239610343, 19.587021899810811},
                         {-1.8108859513681805, 21.438164568241707}, {-5.5278723241660321, 21.255076075471862}},
                        {{7, {-3.3180871618045855, 19.453638924431367}, 0.14031177617404433},
                         {4, {-1.8108863911267445, 21.438164503665565}, 5.0683001540322548e-07},
                         {1, {-1.8108849979583068, 21.438163894690678}, 1.9265476081214885e-07}}};
  const Scenario corner{"finding-24",
                        {{-27.983394066183369, -0.59951575418162051}, {-36.115407643780856, -9.2356222178723897},
                         {-15.33189242682003, -35.946484928315243}, {4.7655955059623469, -33.636538351306356},
                         {18.537776447584122, -27.515583687311722}, {32.268878862886964, -3.5437231301401155},
                         {15.781284728354809, 9.1041294241545501}},
                        {{4, {15.78127345260102, 9.10409148650003}, 0},
                         {1, {15.781292124681924, 9.1040572263866348}, 3.9017969900043403e-14},
                         {7, {15.781250786074052, 9.1041093571961014}, 2.5372642131436133e-14},
                         {10, {15.781226879286129, 9.1041008579926146}, 2.5372642131436133e-14}}};
  for (const Scenario& s : {packed, corner}) {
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
