#include "core/agent/sequential_exchange_agent.h"

#include <cstdio>
#include <cstdlib>

#include "core/messages/wire.h"

namespace cuvtrack::agent {

using messages::Kind;
using messages::Message;

SequentialExchangeAgent::SequentialExchangeAgent(SequentialConfig config)
    : id_(config.id), variant_(config.variant), exchange_set_(ids::Canonical(std::move(config.exchange_set))) {
  ids::Insert(&exchange_set_, id_);
  pending_ = exchange_set_;
}

void SequentialExchangeAgent::Send(Outbox* out, Kind kind, std::int32_t to) const {
  // Built in place (MakeMessage's fields). A reply carries this robot's data; here the data
  // is its id.
  Message& m = out->emplace_back();
  m.kind = kind;
  m.from = id_;
  m.to = to;
  m.session = id_;
  if (kind == Kind::kReply) m.ids.push_back(id_);
}

Outbox SequentialExchangeAgent::OnStart() {
  Outbox out;
  if (started_) return out;
  started_ = true;
  Step(&out);
  return out;
}

void SequentialExchangeAgent::Step(Outbox* out) {
  if (!started_) return;
  // Every pass of the loop either returns or retires the front of pending_: a pass that does
  // neither is a bug in the turn logic, and it must abort here rather than spin forever.
  const std::size_t passes = pending_.size();
  for (std::size_t pass = 0; !pending_.empty(); ++pass) {
    if (pass >= passes) {
      std::fprintf(stderr, "SequentialExchangeAgent %d: turn loop made no progress\n", id_);
      std::abort();
    }
    const std::int32_t m = pending_.front();
    if (m == id_) {
      if (!turn_started_) {
        turn_started_ = true;
        out->reserve(out->size() + exchange_set_.size());  // one allocation for the requests
        awaiting_.reserve(exchange_set_.size());            // and one for whom they wait on
        for (const std::int32_t j : exchange_set_) {
          if (j == id_) continue;
          awaiting_.push_back(j);
          Send(out, Kind::kRequest, j);
        }
      }
      if (!awaiting_.empty()) return;
      turn_over_ = true;
      for (const std::int32_t j : queriers_) Send(out, Kind::kTurnDone, j);
      queriers_.clear();
      pending_.erase(pending_.begin());
      continue;
    }
    if (variant_ == SequentialVariant::kPaper) {
      if (!ids::Erase(&held_, m)) return;  // line 8: wait for r_min's request
      Send(out, Kind::kReply, m);
    } else {
      if (!ids::Contains(turn_done_, m)) {
        if (ids::Insert(&queried_, m)) Send(out, Kind::kTurnQuery, m);
        return;
      }
    }
    pending_.erase(pending_.begin());
  }
}

Outbox SequentialExchangeAgent::OnMessage(const Message& message) {
  Outbox out;
  OnMessageInto(message, &out);
  return out;
}

void SequentialExchangeAgent::OnMessageInto(const Message& message, Outbox* out) {
  CheckAddressedTo(message, id_);
  const std::int32_t from = message.from;
  switch (message.kind) {
    case Kind::kRequest:
      if (variant_ == SequentialVariant::kFixed) {
        Send(out, Kind::kReply, from);
        return;
      }
      ids::Insert(&held_, from);
      Step(out);
      return;
    case Kind::kReply:
      if (!ids::Erase(&awaiting_, from)) return;
      ids::Insert(&received_, from);
      Step(out);
      return;
    case Kind::kTurnQuery:
      if (variant_ != SequentialVariant::kFixed) return;
      if (turn_over_) {
        Send(out, Kind::kTurnDone, from);
      } else {
        ids::Insert(&queriers_, from);
      }
      return;
    case Kind::kTurnDone:
      if (variant_ != SequentialVariant::kFixed) return;
      ids::Insert(&turn_done_, from);
      Step(out);
      return;
    default:
      return;
  }
}

std::vector<Wait> SequentialExchangeAgent::waiting_for() const {
  std::vector<Wait> waits;
  if (!started_ || pending_.empty()) return waits;
  const std::int32_t m = pending_.front();
  if (m == id_) {
    for (const std::int32_t j : awaiting_) waits.push_back(Wait{j, Kind::kReply});
  } else {
    waits.push_back(Wait{m, variant_ == SequentialVariant::kPaper ? Kind::kRequest : Kind::kTurnDone});
  }
  return waits;
}

void SequentialExchangeAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(id_);
  w.U8(static_cast<std::uint8_t>(variant_));
  w.U8(static_cast<std::uint8_t>((started_ ? 1 : 0) | (turn_started_ ? 2 : 0) | (turn_over_ ? 4 : 0)));
  for (const auto* list : {&exchange_set_, &pending_, &awaiting_, &received_, &held_, &queried_, &turn_done_, &queriers_}) {
    w.I32List(*list);
  }
}

}  // namespace cuvtrack::agent
