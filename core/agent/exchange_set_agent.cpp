#include "core/agent/exchange_set_agent.h"

#include <algorithm>
#include <stdexcept>

#include "core/agent/exchange_set.h"
#include "core/messages/wire.h"

namespace cuvtrack::agent {

using messages::Kind;
using messages::Message;

ExchangeSetAgent::ExchangeSetAgent(ExchangeSetConfig config) : config_(std::move(config)), walk_(config_.id) {
  config_.neighbors = ids::Canonical(std::move(config_.neighbors));
  if (ids::Contains(config_.neighbors, config_.id)) {
    throw std::invalid_argument("robot " + std::to_string(config_.id) + " lists itself as a neighbour");
  }
}

WalkGeometry ExchangeSetAgent::Geometry() const {
  return WalkGeometry{.cell = &config_.cell, .neighbors = config_.neighbors, .walk_own_cell = config_.variant == ExgVariant::kPaper};
}

Outbox ExchangeSetAgent::Send(std::int32_t session, std::optional<WalkMessage> step) const {
  if (!step) return {};
  return {MakeMessage(step->visit ? Kind::kExgVisit : Kind::kExgReturn, config_.id, step->to, session, std::move(step->found),
                      std::move(step->region))};
}

Outbox ExchangeSetAgent::OnStart() {
  if (started_ || !config_.region) {
    started_ = true;
    return {};
  }
  started_ = true;
  const std::int32_t session = config_.id;
  Outbox out = Send(session, walk_.Start(session, *config_.region, Geometry()));
  result_ = walk_.result(session);
  return out;
}

Outbox ExchangeSetAgent::OnMessage(const Message& message) {
  CheckAddressedTo(message, config_.id);
  Outbox out;
  switch (message.kind) {
    case Kind::kExgVisit:
      return Send(message.session, walk_.OnVisit(message.session, message.from, message.ids, message.region, Geometry()));
    case Kind::kExgReturn:
      out = Send(message.session, walk_.OnReturn(message.session, message.from, message.ids));
      if (!result_) result_ = walk_.result(config_.id);
      return out;
    default:
      return {};
  }
}

std::vector<Wait> ExchangeSetAgent::waiting_for() const {
  std::vector<Wait> waits;
  for (const std::int32_t peer : walk_.waiting_on()) waits.push_back(Wait{peer, Kind::kExgReturn});
  return waits;
}

bool ExchangeSetAgent::finished() const { return started_ && walk_.idle() && (!config_.region || result_.has_value()); }

void ExchangeSetAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.U8(started_ ? 1 : 0);
  walk_.AppendState(out);
  w.U8(result_ ? 1 : 0);
  if (result_) w.I32List(*result_);
}

}  // namespace cuvtrack::agent
