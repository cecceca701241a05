#include "core/metrics/ospa.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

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

// The assignment and its parts computed relative to a scale s > 0: with r_ij = d_c(x_i, y_j),
// the costs are (r_ij / s)^p, so c^p never has to be formed (it overflows for c = 1e200,
// p = 2, or c = 5, p = 1000). Costs above 2m + 2 are clamped there: an assignment that used
// one would cost more than any assignment of costs ≤ 1, so the optimum is unchanged and no
// sum can overflow.
struct ScaledAssignment {
  double matched = 0.0;  // Σ_i (r_{i,π(i)} / s)^p
  double largest = 0.0;  // max_i r_{i,π(i)}
};

ScaledAssignment SolveScaled(const std::vector<double>& r, int m, int n, double scale, double order) {
  const double clamp = 2.0 * m + 2.0;
  CostMatrix cost{m, n, {}};
  cost.values.reserve(r.size());
  for (const double rij : r) cost.values.push_back(std::min(clamp, std::pow(rij / scale, order)));
  const Assignment assignment = SolveAssignment(cost);
  ScaledAssignment out;
  for (int i = 0; i < m; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(assignment.column_of_row[i]);
    out.matched += cost.values[k];
    out.largest = std::max(out.largest, r[k]);
  }
  return out;
}

// Eq. (11) as written, for powers that neither overflow nor underflow.
OspaResult PlainOspa(const std::vector<double>& r, int m, int n, double cutoff, double order) {
  CostMatrix cost{m, n, {}};
  cost.values.reserve(r.size());
  for (const double rij : r) cost.values.push_back(std::pow(rij, order));
  const double matched = SolveAssignment(cost).cost;
  const double unmatched = std::pow(cutoff, order) * (n - m);
  OspaResult result;
  result.localization = std::pow(matched / n, 1.0 / order);
  result.cardinality = std::pow(unmatched / n, 1.0 / order);
  result.distance = std::min(cutoff, std::pow((matched + unmatched) / n, 1.0 / order));
  return result;
}

}  // namespace

OspaResult OspaComponents(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order) {
  Validate(x, y, cutoff, order);
  if (x.size() > y.size()) std::swap(x, y);
  const int m = static_cast<int>(x.size());
  const int n = static_cast<int>(y.size());
  OspaResult result;
  if (n == 0) return result;
  std::vector<double> r;
  r.reserve(static_cast<std::size_t>(m) * static_cast<std::size_t>(n));
  for (const Vec2& xi : x) {
    for (const Vec2& yj : y) r.push_back(std::min(cutoff, (xi - yj).norm()));
  }
  // The plain formula of eq. (11) whenever every power is a normal double (always for the
  // paper's c = 10, p = 1): same bits as ever.
  double smallest = cutoff;
  for (const double rij : r) smallest = rij > 0.0 ? std::min(smallest, rij) : smallest;
  const double c_p = std::pow(cutoff, order);
  if (c_p * n < 1e300 && std::pow(smallest, order) > 1e-250) return PlainOspa(r, m, n, cutoff, order);
  // Otherwise localization = s (Σ (r/s)^p / n)^{1/p} for any s > 0. The first pass scales by the
  // largest r, so nothing overflows; terms far below the scale may underflow to 0, which for
  // large p changes the answer, so the assignment is re-solved with s = its own largest
  // matched r until that scale stops changing (at most three passes; one when nothing
  // underflows, e.g. p = 1).
  double localization = 0.0;
  if (m > 0) {
    double scale = *std::max_element(r.begin(), r.end());
    if (scale > 0.0) {
      const bool may_underflow = std::pow(smallest / scale, order) < 1e-250;
      ScaledAssignment pass = SolveScaled(r, m, n, scale, order);
      for (int k = 0; may_underflow && k < 2 && pass.largest > 0.0 && pass.largest < scale; ++k) {
        scale = pass.largest;
        pass = SolveScaled(r, m, n, scale, order);
      }
      localization = scale * std::pow(pass.matched / n, 1.0 / order);
      // distance^p = localization^p + c^p (n − m) / n, in units of c:
      //   distance = c ((localization / c)^p + (n − m) / n)^{1/p}.
      const double unmatched = static_cast<double>(n - m) / n;
      result.distance = m == n ? localization
                               : cutoff * std::pow(std::pow(localization / cutoff, order) + unmatched, 1.0 / order);
    } else {
      result.distance = cutoff * std::pow(static_cast<double>(n - m) / n, 1.0 / order);
    }
  } else {
    result.distance = cutoff;
  }
  result.localization = localization;
  result.cardinality = cutoff * std::pow(static_cast<double>(n - m) / n, 1.0 / order);
  result.distance = std::min(cutoff, result.distance);
  return result;
}

double Ospa(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order) {
  return OspaComponents(x, y, cutoff, order).distance;
}

}  // namespace cuvtrack::metrics
