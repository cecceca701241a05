/// @file
/// Google Benchmark of the exact CUV construction (docs/design.md §3, issue 2 §5): one cell with 4,
/// 8 and 16 neighbours, the full diagram of 20, 50 and 100 robots in 60 m × 60 m, and, in the
/// same run, the sampling construction of B-UAVC/PBVC for the 8-neighbour cell (grid at 0.05 m
/// over the Voronoi cell dilated by twice the largest radius, Def. 1 at every grid point, hull
/// of the accepted points). Its counters `exact_us` and `speed_ratio` compare the two within the
/// same process: speed_ratio = CPU time of the sampled cell / CPU time of the exact cell, and
/// `area_missed` is the share of conv(U_i) the grid hull leaves out.
///
/// Run: cuv_cell_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <numbers>
#include <random>
#include <vector>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/cuv_cell.h"
#include "core/geometry/diagram.h"
#include "core/oracle/scan_diagram.h"
#include "core/geometry/environment.h"
#include "core/geometry/test/scale_teams.h"
#include "core/geometry/uv_cell.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

Environment Square(double side) { return Environment({{0, 0}, {side, 0}, {side, side}, {0, side}}); }

/// Robot 0 at the centre of a 20 m square, ρ = 0.2, with k neighbours on a ring about 2.5 m
/// apart (radius max(3, 2.5 k / 2π) m, ±2 % radial and ±10 % angular jitter), ρ ∈ [0.1, 0.3]:
/// a fixed, reproducible pattern in which all k are CUV neighbours.
std::vector<RobotEstimate> Ring(int k) {
  const Vec2 centre(10, 10);
  const double ring = std::max(3.0, 2.5 * k / (2 * std::numbers::pi));
  std::vector<RobotEstimate> robots{{0, centre, 0.2}};
  for (int m = 0; m < k; ++m) {
    const double angle = 2 * std::numbers::pi * (m + 0.1 * std::sin(1.7 * m)) / k;
    const double radius = ring * (1.0 + 0.02 * std::sin(2.3 * m + 0.5));
    const double rho = 0.2 + 0.1 * std::sin(0.9 * m + 0.3);
    robots.push_back({m + 1, centre + radius * Vec2(std::cos(angle), std::sin(angle)), rho});
  }
  return robots;
}

/// n robots uniform in a 60 m square, at least 2 m apart, ρ ∈ [0.1, 0.3]; fixed seed.
std::vector<RobotEstimate> Team(int n) {
  std::mt19937_64 engine(20240601);
  std::uniform_real_distribution<double> coordinate(0.5, 59.5);
  std::uniform_real_distribution<double> radius(0.1, 0.3);
  std::vector<RobotEstimate> robots;
  while (static_cast<int>(robots.size()) < n) {
    const double x = coordinate(engine);
    const double y = coordinate(engine);
    const Vec2 p(x, y);
    const bool clear = std::all_of(robots.begin(), robots.end(),
                                   [&](const RobotEstimate& r) { return (r.position - p).norm() >= 2.0; });
    if (clear) robots.push_back({static_cast<int>(robots.size()), p, radius(engine)});
  }
  return robots;
}

/// The sampling construction: grid at `spacing` over V_i dilated by 2 max ρ, Def. 1 at each
/// grid point, hull of the accepted ones.
Polygon SampledCuvCell(const Environment& environment, const std::vector<RobotEstimate>& robots, std::size_t index,
                       double spacing) {
  double rho_max = 0.0;
  for (const RobotEstimate& r : robots) rho_max = std::max(rho_max, r.rho);
  const Polygon region = DilateBySquare(ComputeVoronoiCell(environment, robots, index).polygon, 2 * rho_max);
  Vec2 lo = region.front();
  Vec2 hi = region.front();
  for (const Vec2& v : region) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::vector<Vec2> accepted;
  for (double x = lo.x(); x <= hi.x(); x += spacing)
    for (double y = lo.y(); y <= hi.y(); y += spacing) {
      const Vec2 p(x, y);
      if (Contains(region, p) && IsInUvCell(environment, p, index, robots)) accepted.push_back(p);
    }
  return ConvexHull(std::move(accepted));
}

/// Processor time used so far, in microseconds: the ratio below compares CPU times, like the
/// benchmark's CPU column, so that other load on the machine does not skew it.
double CpuMicroseconds() { return 1e6 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// Median over five batches of the CPU time of one exact cell, in microseconds.
double ExactCellMicroseconds(const Environment& environment, const std::vector<RobotEstimate>& robots) {
  constexpr int kBatch = 2000;
  std::vector<double> per_call;
  for (int batch = 0; batch < 5; ++batch) {
    const double start = CpuMicroseconds();
    for (int k = 0; k < kBatch; ++k) {
      CuvCell cell = ComputeCuvCell(environment, robots, 0);
      benchmark::DoNotOptimize(cell.polygon.data());
    }
    per_call.push_back((CpuMicroseconds() - start) / kBatch);
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[2];
}

void BM_CuvCell(benchmark::State& state) {
  const Environment environment = Square(20);
  const std::vector<RobotEstimate> robots = Ring(static_cast<int>(state.range(0)));
  std::size_t neighbours = 0;
  for (auto _ : state) {
    CuvCell cell = ComputeCuvCell(environment, robots, 0);
    neighbours = cell.cuv_neighbors.size();
    benchmark::DoNotOptimize(cell.polygon.data());
  }
  state.counters["cuv_neighbors"] = static_cast<double>(neighbours);
}
BENCHMARK(BM_CuvCell)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);

void BM_SampledCuvCell(benchmark::State& state) {
  const Environment environment = Square(20);
  const std::vector<RobotEstimate> robots = Ring(static_cast<int>(state.range(0)));
  const double exact_us = ExactCellMicroseconds(environment, robots);
  Polygon sampled;
  const double start = CpuMicroseconds();
  for (auto _ : state) {
    sampled = SampledCuvCell(environment, robots, 0, 0.05);
    benchmark::DoNotOptimize(sampled.data());
  }
  const double sampled_us = (CpuMicroseconds() - start) / static_cast<double>(state.iterations());
  const Polygon exact = ComputeCuvCell(environment, robots, 0).polygon;
  state.counters["exact_us"] = exact_us;
  state.counters["speed_ratio"] = sampled_us / exact_us;
  state.counters["area_missed"] = 1.0 - Area(sampled) / Area(exact);  // the grid cuts corners
}
BENCHMARK(BM_SampledCuvCell)->Arg(8)->Unit(benchmark::kMicrosecond);

void BM_Diagram(benchmark::State& state) {
  const Environment environment = Square(60);
  const std::vector<RobotEstimate> robots = Team(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::vector<RobotCells> cells = ComputeDiagram(environment, robots, 0.05);
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["robots"] = static_cast<double>(robots.size());
}
BENCHMARK(BM_Diagram)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

/// The scale benchmark (issue 12 §4): the full diagram of n robots, one per 100 m² (a 10 m
/// lattice, test::LatticeTeam), over a whole square (`Spread`) or over the lower half of one
/// (`HalfEmpty`: the top row's cells reach across the empty half, so 2R covers most of the
/// team), by ComputeDiagram (point index) and by ComputeDiagramByScan (the team scanned, the
/// code before the index) in the same run. Counter `us_per_robot`: time per robot (near-linear growth
/// keeps it flat). Run: cuv_cell_bench --benchmark_filter=BM_Scale
template <bool kHalfEmpty, bool kByScan>
void BM_ScaleDiagram(benchmark::State& state) {
  const test::ScaleTeam team = test::LatticeTeam(static_cast<int>(state.range(0)), kHalfEmpty);
  for (auto _ : state) {
    std::vector<RobotCells> cells = kByScan ? oracle::ComputeDiagramByScan(team.environment, team.robots, 0.05)
                                            : ComputeDiagram(team.environment, team.robots, 0.05);
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["robots"] = static_cast<double>(team.robots.size());
  state.counters["us_per_robot"] = benchmark::Counter(static_cast<double>(team.robots.size()),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}
void BM_ScaleSpread(benchmark::State& state) { BM_ScaleDiagram<false, false>(state); }
void BM_ScaleSpreadByScan(benchmark::State& state) { BM_ScaleDiagram<false, true>(state); }
void BM_ScaleHalfEmpty(benchmark::State& state) { BM_ScaleDiagram<true, false>(state); }
void BM_ScaleHalfEmptyByScan(benchmark::State& state) { BM_ScaleDiagram<true, true>(state); }
// The scan of 10,000 robots next to the empty half would take many minutes: up to 1,000 only.
BENCHMARK(BM_ScaleSpread)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaleSpreadByScan)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ScaleHalfEmpty)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaleHalfEmptyByScan)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace cuvtrack::geometry

BENCHMARK_MAIN();
