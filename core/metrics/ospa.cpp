#include "core/metrics/ospa.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/metrics/assignment.h"

namespace cuvtrack::metrics {
namespace {

void Validate(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order) {
  if (!std::isfinite(cutoff) || cutoff <= 0.0) throw std::invalid_argument("Ospa: cutoff must be finite and > 0");
  if (!std::isfinite(order) || order < 1.0) throw std::invalid_argument("Ospa: order must be finite and >= 1");
  for (const auto& set : {x, y}) {
    for (const Vec2& p : set) {
      if (!p.allFinite()) throw std::invalid_argument("Ospa: points must be finite");
    }
  }
}

}  // namespace

OspaResult OspaComponents(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order) {
  Validate(x, y, cutoff, order);
  if (x.size() > y.size()) std::swap(x, y);
  const int m = static_cast<int>(x.size());
  const int n = static_cast<int>(y.size());
  OspaResult result;
  if (n == 0) return result;
  CostMatrix cost{m, n, {}};
  cost.values.reserve(static_cast<std::size_t>(m) * static_cast<std::size_t>(n));
  for (const Vec2& xi : x) {
    for (const Vec2& yj : y) cost.values.push_back(std::pow(std::min(cutoff, (xi - yj).norm()), order));
  }
  const double matched = SolveAssignment(cost).cost;
  const double unmatched = std::pow(cutoff, order) * (n - m);
  result.localization = std::pow(matched / n, 1.0 / order);
  result.cardinality = std::pow(unmatched / n, 1.0 / order);
  result.distance = std::min(cutoff, std::pow((matched + unmatched) / n, 1.0 / order));
  return result;
}

double Ospa(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order) {
  return OspaComponents(x, y, cutoff, order).distance;
}

}  // namespace cuvtrack::metrics
