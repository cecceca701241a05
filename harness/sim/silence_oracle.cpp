#include "harness/sim/silence_oracle.h"

#include <algorithm>

namespace cuvtrack::sim {

geometry::RobotEstimate SilenceBound(const geometry::RobotEstimate& last, int age, const SilenceModel& m) {
  const double growth = m.step + m.buffer;
  const int stale_age = std::min(age, m.silent_epochs);
  geometry::RobotEstimate bound = last;
  bound.rho = last.rho + stale_age * growth;
  // Gone: the crash bound, and never less than the stale ball the obstacle replaces.
  if (age > m.silent_epochs) bound.rho = std::max(bound.rho, 3.0 * last.rho + m.step);
  return bound;
}

bool BallHolds(const geometry::RobotEstimate& outer, const geometry::RobotEstimate& inner) {
  // Both radii come from sums of the same terms in other orders: allow their rounding.
  const double reach = (inner.position - outer.position).norm() + inner.rho;
  return reach <= outer.rho + 1e-9 * std::max(1.0, outer.rho);
}

}  // namespace cuvtrack::sim
