#include "core/agent/phd_payload.h"

#include <cstdint>
#include <stdexcept>

namespace cuvtrack::agent {

static_assert(messages::kExactSumLimbs == static_cast<std::uint32_t>(phd::ExactSum::kLimbs));

messages::ExactSumPayload ToPayload(const phd::ExactSum& sum) {
  const phd::ExactSum::Canonical c = sum.ToCanonical();
  messages::ExactSumPayload payload;
  payload.flags = static_cast<std::uint8_t>((c.has_nan ? 1 : 0) | (c.has_positive_infinity ? 2 : 0) |
                                            (c.has_negative_infinity ? 4 : 0));
  for (std::size_t k = 0; k < c.limbs.size(); ++k) {
    if (c.limbs[k] != 0) payload.limbs.push_back(messages::ExactSumLimb{static_cast<std::uint8_t>(k), c.limbs[k]});
  }
  return payload;
}

phd::ExactSum FromPayload(const messages::ExactSumPayload& payload) {
  phd::ExactSum::Canonical c;
  c.has_nan = (payload.flags & 1) != 0;
  c.has_positive_infinity = (payload.flags & 2) != 0;
  c.has_negative_infinity = (payload.flags & 4) != 0;
  for (const messages::ExactSumLimb& limb : payload.limbs) {
    if (limb.index >= c.limbs.size()) throw std::invalid_argument("FromPayload: limb index out of range");
    c.limbs[limb.index] = limb.value;
  }
  return phd::ExactSum(c);
}

std::vector<double> ScanValues(const phd::SensorScan& scan) {
  std::vector<double> values = {scan.position.x(), scan.position.y()};
  for (const phd::Measurement& z : scan.measurements) {
    values.push_back(z.range);
    values.push_back(z.bearing);
  }
  return values;
}

phd::SensorScan ScanFromValues(int robot_id, std::span<const double> values) {
  if (values.size() < 2 || values.size() % 2 != 0) throw std::invalid_argument("ScanFromValues: need (x, y) and (r, b) pairs");
  phd::SensorScan scan;
  scan.robot_id = robot_id;
  scan.position = geometry::Vec2(values[0], values[1]);
  for (std::size_t k = 2; k < values.size(); k += 2) scan.measurements.push_back(phd::Measurement{values[k], values[k + 1]});
  return scan;
}

}  // namespace cuvtrack::agent
