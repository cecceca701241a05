#include "properties/generators.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <numbers>

#include "properties/oracles.h"

namespace cuvtrack::properties {
namespace {

constexpr double kPi = std::numbers::pi;

/// A fresh pick in [lo, hi).
double Pick(double lo, double hi) { return *GenUniform(lo, hi); }

/// 10^u for u uniform in [lo_exponent, hi_exponent): log-uniform magnitudes.
double PickLog10(double lo_exponent, double hi_exponent) { return std::pow(10.0, Pick(lo_exponent, hi_exponent)); }

bool Chance(double p) { return Pick(0.0, 1.0) < p; }

int PickInt(int lo, int hi_inclusive) { return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(lo, hi_inclusive + 1)); }

Polygon Rectangle(double x0, double y0, double width, double height) {
  return {{x0, y0}, {x0 + width, y0}, {x0 + width, y0 + height}, {x0, y0 + height}};
}

Polygon PickRectangle() { return Rectangle(Pick(-50, 50), Pick(-50, 50), Pick(2, 80), Pick(2, 80)); }

/// 3–12 vertices on a rotated ellipse at angular gaps of ratio ≤ 5: strictly convex, CCW.
Polygon PickEllipsePolygon() {
  const int k = PickInt(3, 12);
  const double major = Pick(3, 40);
  const double minor = major * Pick(0.15, 1.0);
  const double rotation = Pick(0, kPi);
  const Vec2 centre(Pick(-20, 20), Pick(-20, 20));
  std::vector<double> gaps(static_cast<std::size_t>(k));
  for (double& g : gaps) g = Pick(0.2, 1.0);
  double total = 0.0;
  for (double g : gaps) total += g;
  double angle = Pick(0, 2 * kPi);
  Polygon polygon;
  for (double g : gaps) {
    const Vec2 local(major * std::cos(angle), minor * std::sin(angle));
    polygon.push_back(centre + Vec2(std::cos(rotation) * local.x() - std::sin(rotation) * local.y(),
                                    std::sin(rotation) * local.x() + std::cos(rotation) * local.y()));
    angle += 2 * kPi * g / total;
  }
  return polygon;
}

/// A point strictly inside E by rejection from the bounding box (vertex mean as a last resort).
Vec2 PickPointIn(const Polygon& environment) {
  const Box box = BoundingBox(environment);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Vec2 p(Pick(box.min.x(), box.max.x()), Pick(box.min.y(), box.max.y()));
    if (SignedBoundaryDistance(environment, p) < 0.0) return p;
  }
  Vec2 mean = Vec2::Zero();
  for (const Vec2& v : environment) mean += v;
  return mean / static_cast<double>(environment.size());
}

/// Parameters [t0, t1] of the chord of E through c along u.
std::pair<double, double> Chord(const Polygon& environment, const Vec2& c, const Vec2& u) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < environment.size(); ++k) {
    const Vec2& a = environment[k];
    const Vec2& b = environment[(k + 1) % environment.size()];
    const Vec2 outward(b.y() - a.y(), a.x() - b.x());
    const double approach = outward.dot(u);
    const double room = outward.dot(a - c);
    if (approach > 0) t1 = std::min(t1, room / approach);
    if (approach < 0) t0 = std::max(t0, room / approach);
  }
  return {t0, t1};
}

std::vector<Vec2> PlaceUniform(const Polygon& environment, int n) {
  std::vector<Vec2> points;
  for (int k = 0; k < n; ++k) points.push_back(PickPointIn(environment));
  return points;
}

/// Horizontal and vertical lines keep one coordinate bit-identical (exactly collinear foci);
/// oblique lines are collinear up to rounding.
std::vector<Vec2> PlaceCollinear(const Polygon& environment, int n) {
  const Vec2 c = PickPointIn(environment);
  const int kind = PickInt(0, 2);
  const double phi = Pick(0, kPi);
  const Vec2 u = kind == 0 ? Vec2(1, 0) : kind == 1 ? Vec2(0, 1) : Vec2(std::cos(phi), std::sin(phi));
  const auto [t0, t1] = Chord(environment, c, u);
  const double shrink = 1e-9 * (t1 - t0);
  std::vector<Vec2> points;
  for (int k = 0; k < n; ++k) {
    const double t = Pick(t0 + shrink, t1 - shrink);
    points.push_back(kind == 0 ? Vec2(c.x() + t, c.y()) : kind == 1 ? Vec2(c.x(), c.y() + t) : Vec2(c + t * u));
  }
  const int off_line = Chance(0.3) ? PickInt(1, 2) : 0;
  for (int k = 0; k < off_line; ++k) points.push_back(PickPointIn(environment));
  return points;
}

/// Distinct lattice points s·(a, b) strictly inside an integer rectangle; s ∈ {0.5, 1, 2, 2.5}
/// keeps every coordinate exact, so cocircular quadruples are exact too.
std::vector<Vec2> PlaceGrid(Polygon& environment, int n) {
  const int width = PickInt(4, 40);
  const int height = PickInt(4, 40);
  const double x0 = PickInt(-20, 20);
  const double y0 = PickInt(-20, 20);
  environment = Rectangle(x0, y0, width, height);
  std::vector<double> spacings;
  for (double s : {0.5, 1.0, 2.0, 2.5})
    if (3 * s <= std::min(width, height)) spacings.push_back(s);
  const double s = spacings[*GenIndex(spacings.size())];
  std::vector<Vec2> lattice;
  for (int a = 1; a * s < width; ++a)
    for (int b = 1; b * s < height; ++b) lattice.emplace_back(x0 + a * s, y0 + b * s);
  std::vector<Vec2> points;
  for (int k = 0; k < n && !lattice.empty(); ++k) {
    const std::size_t pick = *GenIndex(lattice.size());
    points.push_back(lattice[pick]);
    lattice.erase(lattice.begin() + static_cast<std::ptrdiff_t>(pick));
  }
  return points;
}

/// 1e-9 … 1e-2 · diam(E) inside a wall, a fifth of them next to a corner; 30 % uniform.
std::vector<Vec2> PlaceNearWalls(const Polygon& environment, int n) {
  const double diameter = PolygonDiameter(environment);
  std::vector<Vec2> points;
  for (int k = 0; k < n; ++k) {
    if (Chance(0.3)) {
      points.push_back(PickPointIn(environment));
      continue;
    }
    const std::size_t w = *GenIndex(environment.size());
    const Vec2& a = environment[w];
    const Vec2& b = environment[(w + 1) % environment.size()];
    const Vec2 inward = Vec2(a.y() - b.y(), b.x() - a.x()).normalized();
    const double corner = PickLog10(-9, -2);
    const double t = Chance(0.2) ? (Chance(0.5) ? corner : 1.0 - corner) : Pick(0, 1);
    const double offset = diameter * PickLog10(-9, -2);
    Vec2 p = a + t * (b - a) + offset * inward;
    if (SignedBoundaryDistance(environment, p) >= 0.0) p = a + 0.5 * (b - a) + offset * inward;
    if (SignedBoundaryDistance(environment, p) >= 0.0) p = PickPointIn(environment);
    points.push_back(p);
  }
  return points;
}

/// 1–3 clusters of radius 1–10 % of diam(E) holding 85 % of the robots; the rest alone.
std::vector<Vec2> PlaceClustered(const Polygon& environment, int n) {
  const double diameter = PolygonDiameter(environment);
  std::vector<Vec2> centres(static_cast<std::size_t>(PickInt(1, 3)));
  for (Vec2& c : centres) c = PickPointIn(environment);
  const double radius = diameter * Pick(0.01, 0.1);
  std::vector<Vec2> points;
  for (int k = 0; k < n; ++k) {
    Vec2 p = PickPointIn(environment);
    if (Chance(0.85)) {
      const double r = radius * std::sqrt(Pick(0, 1));
      const double phi = Pick(0, 2 * kPi);
      const Vec2 q = centres[*GenIndex(centres.size())] + r * Vec2(std::cos(phi), std::sin(phi));
      if (SignedBoundaryDistance(environment, q) < 0.0) p = q;
    }
    points.push_back(p);
  }
  return points;
}

/// Integer points (a, b) with a² + b² = 25² (20 of them).
std::vector<Vec2> CircleLatticePoints() {
  std::vector<Vec2> out;
  for (int a = -25; a <= 25; ++a)
    for (int b = -25; b <= 25; ++b)
      if (a * a + b * b == 625) out.emplace_back(a, b);
  return out;
}

/// Distance from c to the nearest wall of E (c inside).
double WallClearance(const Polygon& environment, const Vec2& c) { return -SignedBoundaryDistance(environment, c); }

std::vector<Vec2> PlaceCocircular(const Polygon& environment, int n) {
  const Vec2 guess = PickPointIn(environment);
  const double room = 0.9 * WallClearance(environment, guess);
  std::vector<Vec2> points;
  if (Chance(0.5)) {
    // Exact: s a power of two with 25 s ≤ room, centre on the grid s ℤ², so every coordinate
    // c + s·(a, b) is exact and the points are exactly cocircular.
    const double s = std::exp2(std::floor(std::log2(room / 25.0)) - PickInt(0, 3));
    const Vec2 c(s * std::round(guess.x() / s), s * std::round(guess.y() / s));
    std::vector<Vec2> lattice = CircleLatticePoints();
    for (int k = 0; k < n && !lattice.empty(); ++k) {
      const std::size_t pick = *GenIndex(lattice.size());
      points.push_back(c + s * lattice[pick]);
      lattice.erase(lattice.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    if (Chance(0.3)) points.push_back(c);
  } else {
    const double radius = room * Pick(0.1, 1.0);
    for (int k = 0; k < n; ++k) {
      const double phi = Pick(0, 2 * kPi);
      points.push_back(guess + radius * Vec2(std::cos(phi), std::sin(phi)));
    }
    if (Chance(0.3)) points.push_back(guess);
  }
  const int uniform = Chance(0.3) ? PickInt(1, 2) : 0;
  for (int k = 0; k < uniform; ++k) points.push_back(PickPointIn(environment));
  return points;
}

/// In the wedge of corner v: v + r₁ e₁ + r₂ e₂ with e₁, e₂ the unit edge directions leaving v
/// and r₁, r₂ ∈ [0, ε], ε = diam(E) · 10^u, u ∈ [−7, −4].
std::vector<Vec2> PlaceNearCorner(const Polygon& environment, int n) {
  const std::size_t k = *GenIndex(environment.size());
  const std::size_t m = environment.size();
  const Vec2& v = environment[k];
  const Vec2 e1 = (environment[(k + 1) % m] - v).normalized();
  const Vec2 e2 = (environment[(k + m - 1) % m] - v).normalized();
  const double reach = PolygonDiameter(environment) * PickLog10(-7, -4);
  std::vector<Vec2> points;
  for (int j = 0; j < n; ++j) {
    if (Chance(0.2)) {
      points.push_back(PickPointIn(environment));
      continue;
    }
    const double r1 = Pick(0, reach);
    const double r2 = Pick(0, reach);
    const Vec2 p = v + r1 * e1 + r2 * e2;
    points.push_back(SignedBoundaryDistance(environment, p) < 0.0 ? p : PickPointIn(environment));
  }
  return points;
}

/// Keeps the first of any two points closer than 1e-7 · diam(E); tops up to two robots.
std::vector<Vec2> Separate(const Polygon& environment, const std::vector<Vec2>& points) {
  const double min_separation = 1e-7 * PolygonDiameter(environment);
  std::vector<Vec2> kept;
  const auto try_add = [&](const Vec2& p) {
    for (const Vec2& q : kept)
      if ((p - q).norm() < min_separation) return;
    kept.push_back(p);
  };
  for (const Vec2& p : points) try_add(p);
  for (int attempt = 0; kept.size() < 2 && attempt < 50; ++attempt) try_add(PickPointIn(environment));
  Vec2 mean = Vec2::Zero();
  for (const Vec2& v : environment) mean += v;
  mean /= static_cast<double>(environment.size());
  for (double t : {0.25, 0.5, 0.75})  // distinct interior points: two of them are new
    if (kept.size() < 2) try_add(mean + t * (environment.front() - mean));
  return kept;
}

std::vector<double> NearestNeighbourDistances(const std::vector<Vec2>& points) {
  std::vector<double> nn(points.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < points.size(); ++k)
    for (std::size_t m = 0; m < points.size(); ++m)
      if (m != k) nn[k] = std::min(nn[k], (points[k] - points[m]).norm());
  return nn;
}

/// Moves 1–4 nearest-neighbour pairs to within 1e-9 … 1e-3 of touching: 75 % apart, 20 %
/// overlapping, 5 % exactly touching (ρ_i + ρ_j = ‖q̂_i − q̂_j‖ in floating point).
void MakeNearTouching(const std::vector<Vec2>& points, std::vector<double>& rho) {
  const int pairs = PickInt(1, std::max(1, std::min(4, static_cast<int>(points.size()) / 2)));
  for (int pair = 0; pair < pairs; ++pair) {
    const std::size_t i = *GenIndex(points.size());
    std::size_t j = i == 0 ? 1 : 0;
    for (std::size_t m = 0; m < points.size(); ++m)
      if (m != i && (points[m] - points[i]).norm() < (points[j] - points[i]).norm()) j = m;
    const double distance = (points[i] - points[j]).norm();
    const double kind = Pick(0, 1);
    const double gap = kind < 0.05 ? 0.0 : (kind < 0.8 ? 1.0 : -1.0) * std::min(PickLog10(-9, -3), 0.5 * distance);
    const double target = distance - gap;
    const double sum = rho[i] + rho[j];
    if (sum > 0) {
      rho[i] *= target / sum;
      rho[j] = target - rho[i];
    } else {
      rho[i] = 0.5 * target;
      rho[j] = target - rho[i];
    }
  }
}

std::vector<double> AssignRho(const std::vector<Vec2>& points, RhoMode mode) {
  const std::vector<double> nn = NearestNeighbourDistances(points);
  std::vector<double> rho(points.size(), 0.0);
  switch (mode) {
    case RhoMode::kAny:
    case RhoMode::kZero:
      break;
    case RhoMode::kProportional:
    case RhoMode::kNearTouching:
      for (std::size_t k = 0; k < rho.size(); ++k) rho[k] = Pick(0, 0.95) * 0.5 * nn[k];
      if (mode == RhoMode::kNearTouching) MakeNearTouching(points, rho);
      break;
    case RhoMode::kEqual: {
      const double common = Pick(0, 0.95) * 0.5 * *std::min_element(nn.begin(), nn.end());
      std::fill(rho.begin(), rho.end(), common);
      break;
    }
    case RhoMode::kMixed:
      for (std::size_t k = 0; k < rho.size(); ++k) {
        const int kind = PickInt(0, 2);
        rho[k] = kind == 0 ? 0.0 : kind == 1 ? 1e-9 * nn[k] : Pick(0.5, 0.99) * 0.5 * nn[k];
      }
      break;
    case RhoMode::kOverlapping:
      for (std::size_t k = 0; k < rho.size(); ++k) rho[k] = Pick(0, 1.8) * 0.5 * nn[k];
      break;
  }
  return rho;
}

const char* Name(Placement placement) {
  switch (placement) {
    case Placement::kAny: return "any";
    case Placement::kUniform: return "uniform";
    case Placement::kCollinear: return "collinear";
    case Placement::kGrid: return "grid";
    case Placement::kNearWalls: return "near-walls";
    case Placement::kClustered: return "clustered";
    case Placement::kCocircular: return "cocircular";
    case Placement::kNearCorner: return "near-corner";
  }
  return "?";
}

const char* Name(RhoMode mode) {
  switch (mode) {
    case RhoMode::kAny: return "any";
    case RhoMode::kZero: return "zero";
    case RhoMode::kProportional: return "proportional";
    case RhoMode::kEqual: return "equal";
    case RhoMode::kMixed: return "mixed";
    case RhoMode::kOverlapping: return "overlapping";
    case RhoMode::kNearTouching: return "near-touching";
  }
  return "?";
}

Placement PickPlacement() {
  return *rc::gen::weightedElement<Placement>({{3, Placement::kUniform},
                                              {2, Placement::kCollinear},
                                              {2, Placement::kGrid},
                                              {2, Placement::kNearWalls},
                                              {2, Placement::kClustered}});
}

RhoMode PickRhoMode() {
  return *rc::gen::weightedElement<RhoMode>({{1, RhoMode::kZero},
                                            {3, RhoMode::kProportional},
                                            {1, RhoMode::kEqual},
                                            {2, RhoMode::kMixed},
                                            {1, RhoMode::kOverlapping},
                                            {2, RhoMode::kNearTouching}});
}

std::vector<Vec2> Place(Placement placement, Polygon& environment, int n) {
  switch (placement) {
    case Placement::kAny:
    case Placement::kUniform: return PlaceUniform(environment, n);
    case Placement::kCollinear: return PlaceCollinear(environment, n);
    case Placement::kGrid: return PlaceGrid(environment, n);
    case Placement::kNearWalls: return PlaceNearWalls(environment, n);
    case Placement::kClustered: return PlaceClustered(environment, n);
    case Placement::kCocircular: return PlaceCocircular(environment, n);
    case Placement::kNearCorner: return PlaceNearCorner(environment, n);
  }
  return {};
}


}  // namespace

rc::Gen<std::vector<int>> GenSparseIds(std::size_t n) {
  return rc::gen::exec([n] {
    std::vector<int> ids(n);
    int next = static_cast<int>(*GenIndex(3));
    for (std::size_t k = 0; k < n; ++k) {
      ids[k] = next;
      next += 1 + static_cast<int>(*GenIndex(*GenIndex(2) == 0 ? 3 : 1000));
    }
    for (std::size_t k = n; k > 1; --k) std::swap(ids[k - 1], ids[*GenIndex(k)]);
    // Never the identity (index k listed with id k): code that confuses the two must show.
    bool identity = true;
    for (std::size_t k = 0; k < n; ++k) identity = identity && ids[k] == static_cast<int>(k);
    if (n > 1 && identity) std::swap(ids[0], ids[1]);
    return ids;
  });
}

void showValue(const Scenario& scenario, std::ostream& os) {
  const auto flags = os.flags();
  const auto precision = os.precision(17);
  os << "{\"family\": \"" << scenario.family << "\",\n \"environment\": [";
  for (std::size_t k = 0; k < scenario.environment.size(); ++k)
    os << (k ? ", " : "") << '[' << scenario.environment[k].x() << ", " << scenario.environment[k].y() << ']';
  os << "],\n \"robots\": [";
  for (std::size_t k = 0; k < scenario.robots.size(); ++k) {
    const RobotEstimate& r = scenario.robots[k];
    os << (k ? ",\n   " : "") << "{\"id\": " << r.id << ", \"position\": [" << r.position.x() << ", "
       << r.position.y() << "], \"rho\": " << r.rho << '}';
  }
  os << "]}";
  os.precision(precision);
  os.flags(flags);
}

rc::Gen<double> GenUniform(double lo, double hi) {
  constexpr std::int64_t kSteps = std::int64_t{1} << 53;
  return rc::gen::map(rc::gen::resize(rc::kNominalSize, rc::gen::inRange<std::int64_t>(0, kSteps)),
                      [lo, hi](std::int64_t k) {
                        const double x = lo + (hi - lo) * (static_cast<double>(k) / static_cast<double>(kSteps));
                        return std::min(x, std::nextafter(hi, lo));
                      });
}

rc::Gen<std::size_t> GenIndex(std::size_t n) {
  return rc::gen::resize(rc::kNominalSize, rc::gen::inRange<std::size_t>(0, n));
}

rc::Gen<Polygon> GenEnvironment() {
  return rc::gen::exec([] { return Chance(0.5) ? PickRectangle() : PickEllipsePolygon(); });
}

rc::Gen<Scenario> GenScenario(Placement placement, RhoMode rho, int max_robots, int min_robots) {
  return rc::gen::exec([placement, rho, max_robots, min_robots] {
    const Placement where = placement == Placement::kAny ? PickPlacement() : placement;
    const RhoMode how = rho == RhoMode::kAny ? PickRhoMode() : rho;
    const int n = *rc::gen::inRange(min_robots, max_robots + 1);  // grows with the size
    Scenario scenario;
    scenario.family = std::string(Name(where)) + "/" + Name(how);
    scenario.environment = *GenEnvironment();
    const std::vector<Vec2> points =
        Separate(scenario.environment, Place(where, scenario.environment, n));
    const std::vector<double> radii = AssignRho(points, how);
    const std::vector<int> ids = *GenSparseIds(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) scenario.robots.push_back({ids[k], points[k], radii[k]});
    return scenario;
  });
}

rc::Gen<std::vector<Vec2>> GenTruePositions(const std::vector<RobotEstimate>& robots) {
  return rc::gen::exec([robots] {
    std::vector<Vec2> truth;
    for (const RobotEstimate& r : robots) {
      const double radius = r.rho * (Chance(0.5) ? 1.0 : std::sqrt(Pick(0, 1)));
      const double phi = Pick(0, 2 * kPi);
      truth.push_back(r.position + radius * Vec2(std::cos(phi), std::sin(phi)));
    }
    return truth;
  });
}

double PolygonDiameter(const Polygon& polygon) {
  double best = 0.0;
  for (const Vec2& a : polygon)
    for (const Vec2& b : polygon) best = std::max(best, (a - b).norm());
  return best;
}

}  // namespace cuvtrack::properties
