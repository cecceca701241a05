#include "core/agent/exchange_set_agent.h"

#include <algorithm>
#include <stdexcept>

#include "core/agent/exchange_set.h"
#include "core/messages/wire.h"

namespace cuvtrack::agent {

using messages::Kind;
using messages::Message;

ExchangeSetAgent::ExchangeSetAgent(ExchangeSetConfig config) : config_(std::move(config)) {
  config_.neighbors = ids::Canonical(std::move(config_.neighbors));
  if (ids::Contains(config_.neighbors, config_.id)) {
    throw std::invalid_argument("robot " + std::to_string(config_.id) + " lists itself as a neighbour");
  }
}

Outbox ExchangeSetAgent::OnStart() {
  if (started_ || !config_.region) {
    started_ = true;
    return {};
  }
  started_ = true;
  const std::int32_t session = config_.id;
  Frame frame;
  frame.walk_region = *config_.region;
  if (RegionMeetsCell(*config_.region, config_.cell)) frame.found.push_back(config_.id);
  frames_[session] = std::move(frame);
  return Advance(session);
}

Outbox ExchangeSetAgent::OnMessage(const Message& message) {
  CheckAddressedTo(message, config_.id);
  switch (message.kind) {
    case Kind::kExgVisit:
      return OnVisit(message);
    case Kind::kExgReturn:
      return OnReturn(message);
    default:
      return {};
  }
}

Outbox ExchangeSetAgent::OnVisit(const Message& message) {
  std::vector<std::int32_t> found = ids::Canonical(message.ids);
  const bool joins = !ids::Contains(found, config_.id) && RegionMeetsCell(message.region, config_.cell);
  if (joins) ids::Insert(&found, config_.id);
  // Already walking this session (only possible with duplicated messages): answer at once.
  if (!joins || frames_.contains(message.session)) {
    return {MakeMessage(Kind::kExgReturn, config_.id, message.from, message.session, std::move(found))};
  }
  Frame frame;
  frame.parent = message.from;
  frame.walk_region = config_.variant == ExgVariant::kPaper ? config_.cell : message.region;
  frame.found = std::move(found);
  frames_[message.session] = std::move(frame);
  return Advance(message.session);
}

Outbox ExchangeSetAgent::OnReturn(const Message& message) {
  const auto it = frames_.find(message.session);
  if (it == frames_.end() || it->second.waiting_on != message.from) return {};  // stale or duplicated
  it->second.found = ids::Canonical(message.ids);
  it->second.waiting_on = messages::kHarnessId;
  return Advance(message.session);
}

Outbox ExchangeSetAgent::Advance(std::int32_t session) {
  Frame& frame = frames_.at(session);
  while (frame.next < config_.neighbors.size()) {
    const std::int32_t k = config_.neighbors[frame.next++];
    if (ids::Contains(frame.found, k)) continue;  // "skipping any robots already added"
    frame.waiting_on = k;
    return {MakeMessage(Kind::kExgVisit, config_.id, k, session, frame.found, frame.walk_region)};
  }
  Outbox out;
  if (frame.parent == messages::kHarnessId) {
    result_ = frame.found;
  } else {
    out.push_back(MakeMessage(Kind::kExgReturn, config_.id, frame.parent, session, frame.found));
  }
  frames_.erase(session);
  return out;
}

std::vector<Wait> ExchangeSetAgent::waiting_for() const {
  std::vector<Wait> waits;
  for (const auto& [session, frame] : frames_) {
    if (frame.waiting_on != messages::kHarnessId) waits.push_back(Wait{frame.waiting_on, Kind::kExgReturn});
  }
  std::sort(waits.begin(), waits.end(), [](const Wait& a, const Wait& b) { return a.peer < b.peer; });
  return waits;
}

bool ExchangeSetAgent::finished() const {
  return started_ && frames_.empty() && (!config_.region || result_.has_value());
}

void ExchangeSetAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(config_.id);
  w.U8(started_ ? 1 : 0);
  w.U32(static_cast<std::uint32_t>(frames_.size()));
  for (const auto& [session, frame] : frames_) {
    w.I32(session);
    w.I32(frame.parent);
    w.I32List(frame.found);
    w.U32(static_cast<std::uint32_t>(frame.next));
    w.I32(frame.waiting_on);
    w.U32(static_cast<std::uint32_t>(frame.walk_region.size()));
    for (const geometry::Vec2& p : frame.walk_region) {
      w.F64(p.x());
      w.F64(p.y());
    }
  }
  w.U8(result_ ? 1 : 0);
  if (result_) w.I32List(*result_);
}

}  // namespace cuvtrack::agent
