// The tick and deadline codec: what the harness, or a robot's own drivers, hand the agent.
#include "core/robot/tick.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/agent/agent.h"

namespace cuvtrack::robot {

using geometry::Vec2;
using messages::Kind;
using messages::Message;

namespace {

bool AllFinite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

Message EncodeTick(int robot, const TickInput& tick) {
  if (tick.epoch < 0) throw std::invalid_argument("EncodeTick: epoch must be >= 0");
  Message m = agent::MakeMessage(Kind::kStart, messages::kDriverId, robot, tick.epoch);
  m.values = {tick.estimate.x(), tick.estimate.y(), tick.rho, static_cast<double>(tick.scan.size())};
  for (const phd::Measurement& z : tick.scan) {
    m.values.push_back(z.range);
    m.values.push_back(z.bearing);
  }
  for (const Vec2& mu : tick.density_means) {
    m.values.push_back(mu.x());
    m.values.push_back(mu.y());
  }
  if (!AllFinite(m.values)) throw std::invalid_argument("EncodeTick: values must be finite");
  return m;
}

Message EncodeDeadline(int robot, int epoch) {
  if (epoch < 0) throw std::invalid_argument("EncodeDeadline: epoch must be >= 0");
  return agent::MakeMessage(Kind::kStart, messages::kDriverId, robot, epoch);
}

Message EncodeTimer(int robot, int epoch, int round) {
  if (epoch < 0) throw std::invalid_argument("EncodeTimer: epoch must be >= 0");
  if (round < 0) throw std::invalid_argument("EncodeTimer: round must be >= 0");
  Message m = agent::MakeMessage(Kind::kStart, messages::kDriverId, robot, epoch);
  m.values = {static_cast<double>(round)};
  return m;
}

StartKind StartKindOf(const Message& start) {
  if (start.values.empty()) return StartKind::kDeadline;
  return start.values.size() == 1 ? StartKind::kTimer : StartKind::kTick;
}

std::optional<TickInput> DecodeTick(const Message& message, std::string* error) {
  const auto fail = [error](const char* what) -> std::optional<TickInput> {
    if (error != nullptr) *error = what;
    return std::nullopt;
  };
  const std::vector<double>& v = message.values;
  if (message.kind != Kind::kStart) return fail("tick: not a start message");
  if (message.session < 0) return fail("tick: negative epoch");
  if (v.size() < 4 || !AllFinite(v)) return fail("tick: need finite (x, y, rho, |Z|, ...)");
  const double count = v[3];
  if (count < 0 || count != std::floor(count) || 4 + 2 * count > static_cast<double>(v.size())) {
    return fail("tick: measurement count does not match the payload");
  }
  const auto nz = static_cast<std::size_t>(count);
  if ((v.size() - 4 - 2 * nz) % 2 != 0) return fail("tick: density means must be (x, y) pairs");
  if (v[2] < 0.0) return fail("tick: rho must be >= 0");
  TickInput tick;
  tick.epoch = message.session;
  tick.estimate = Vec2(v[0], v[1]);
  tick.rho = v[2];
  for (std::size_t k = 0; k < nz; ++k) tick.scan.push_back(phd::Measurement{v[4 + 2 * k], v[5 + 2 * k]});
  for (std::size_t k = 4 + 2 * nz; k < v.size(); k += 2) tick.density_means.emplace_back(v[k], v[k + 1]);
  return tick;
}

}  // namespace cuvtrack::robot
