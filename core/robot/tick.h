#pragma once
/// @file
/// What the harness, or a robot's own drivers, hand a robot agent: the tick that starts an
/// epoch and the deadline that ends it, as kStart messages (the agent has no clock).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/types.h"
#include "core/messages/message.h"
#include "core/phd/sensor_model.h"

namespace cuvtrack::robot {

/// What a robot senses at the start of epoch t.
struct TickInput {
  int epoch = 0;                                  ///< t ≥ 0.
  geometry::Vec2 estimate = geometry::Vec2::Zero();  ///< q̂_i^t, inside E.
  double rho = 0.0;                               ///< ρ_i^t ≥ 0.
  std::vector<phd::Measurement> scan = {};        ///< Z_i^t (tracking, t ≥ 1).
  std::vector<geometry::Vec2> density_means = {}; ///< μ_k of the information density (density task).
  [[nodiscard]] bool operator==(const TickInput&) const = default;
};

/// The tick as a kStart message from the harness to `robot`: session = epoch, values =
/// (q̂_x, q̂_y, ρ, |Z|, r_1, b_1, …, μ_1x, μ_1y, …). Throws std::invalid_argument on a
/// negative epoch or non-finite values.
[[nodiscard]] messages::Message EncodeTick(int robot, const TickInput& tick);

/// The deadline of epoch `epoch` for `robot`: a kStart with session = epoch and no payload.
/// The harness hands it out when the network falls quiet with the robot's epoch unfinished
/// (the next tick's first half: the tick is the only timeout, there is no clock).
[[nodiscard]] messages::Message EncodeDeadline(int robot, int epoch);

/// Timer `round` of epoch `epoch` for `robot`: a kStart with session = epoch and one value,
/// the round. Round 0 is the beacon timer, which ends beacon collection (neighbours.cpp): the
/// harness fires it for every robot when the network first falls quiet after the ticks, a
/// robot's node some time after its tick. Rounds ≥ 1 are retransmission timers: the harness
/// fires them when the network falls quiet with the robot's epoch unfinished, up to its number
/// of rounds, before the deadline; a robot then asks again for what it waits for
/// (RobotAgent::OnTimer). Throws std::invalid_argument for a negative epoch or round.
[[nodiscard]] messages::Message EncodeTimer(int robot, int epoch, int round);

/// What a kStart message from the harness is: a tick (a payload of at least (x, y, ρ, |Z|)),
/// a timer (one value: the beacon timer or a retransmission round) or a deadline (no payload).
enum class StartKind : std::uint8_t { kTick, kTimer, kDeadline };

/// The kind of a kStart message by its payload's size (see StartKind).
[[nodiscard]] StartKind StartKindOf(const messages::Message& start);

/// The tick of a kStart message, or nullopt with `error` set when the payload is malformed.
[[nodiscard]] std::optional<TickInput> DecodeTick(const messages::Message& message, std::string* error);

}  // namespace cuvtrack::robot
