#pragma once
/// @file
/// The wire codec of the distributed PHD filter's payloads: an exact partial sum S_z^r
/// (phd::ExactSum) as messages::ExactSumPayload, and a scan (q̂_r, Z_r) as the flat value list
/// of a kScan message. Both directions are exact, so FromPayload(ToPayload(S)) = S and
/// ScanFromValues(r, ScanValues(s)) = s bit for bit.

#include <span>
#include <vector>

#include "core/messages/message.h"
#include "core/phd/exact_sum.h"
#include "core/phd/phd_filter.h"

namespace cuvtrack::agent {

/// An exact sum in wire form: the non-finite flags (bit 0 NaN, bit 1 +∞, bit 2 −∞) and the
/// non-zero limbs (i, L_i) of the canonical form S = Σ_i L_i · 2^(32 i − 1074), ascending by i.
[[nodiscard]] messages::ExactSumPayload ToPayload(const phd::ExactSum& sum);
/// The inverse of ToPayload: limbs not listed are 0.
/// @throws std::invalid_argument if the payload is not a canonical sum (a limb index
/// ≥ kExactSumLimbs, or a lower limb outside [0, 2³²)).
[[nodiscard]] phd::ExactSum FromPayload(const messages::ExactSumPayload& payload);

/// A scan as message values (q̂_x, q̂_y, r_1, b_1, …, r_m, b_m): the sensor position, then each
/// measurement z_i = (range r_i, bearing b_i) of Z in order.
[[nodiscard]] std::vector<double> ScanValues(const phd::SensorScan& scan);
/// The inverse of ScanValues for robot `robot_id`.
/// @throws std::invalid_argument for an odd or short value list (fewer than 2 values).
[[nodiscard]] phd::SensorScan ScanFromValues(int robot_id, std::span<const double> values);

}  // namespace cuvtrack::agent
