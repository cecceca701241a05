#include "core/agent/naive_blocking_agent.h"

#include "core/messages/wire.h"

namespace cuvtrack::agent {

using messages::Kind;
using messages::Message;

NaiveBlockingAgent::NaiveBlockingAgent(NaiveBlockingConfig config)
    : id_(config.id), targets_(ids::Canonical(std::move(config.targets))) {
  ids::Erase(&targets_, id_);
}

Outbox NaiveBlockingAgent::OnStart() {
  if (started_) return {};
  started_ = true;
  return CallNext();
}

Outbox NaiveBlockingAgent::CallNext() {
  Outbox out;
  if (next_ < targets_.size()) {
    blocked_on_ = targets_[next_++];
    out.push_back(MakeMessage(Kind::kRequest, id_, blocked_on_, id_));
    return out;
  }
  blocked_on_ = messages::kNoRobot;
  for (const std::int32_t j : queued_) out.push_back(MakeMessage(Kind::kReply, id_, j, id_, {id_}));
  queued_.clear();
  return out;
}

Outbox NaiveBlockingAgent::OnMessage(const Message& message) {
  CheckAddressedTo(message, id_);
  if (message.kind == Kind::kRequest) {
    if (blocked_on_ != messages::kNoRobot) {
      queued_.push_back(message.from);
      return {};
    }
    return {MakeMessage(Kind::kReply, id_, message.from, id_, {id_})};
  }
  if (message.kind == Kind::kReply && message.from == blocked_on_) {
    ids::Insert(&received_, message.from);
    return CallNext();
  }
  return {};
}

std::vector<Wait> NaiveBlockingAgent::waiting_for() const {
  if (blocked_on_ == messages::kNoRobot) return {};
  return {Wait{blocked_on_, Kind::kReply}};
}

bool NaiveBlockingAgent::finished() const {
  return started_ && blocked_on_ == messages::kNoRobot && next_ == targets_.size();
}

void NaiveBlockingAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(id_);
  w.U8(started_ ? 1 : 0);
  w.U32(static_cast<std::uint32_t>(next_));
  w.I32(blocked_on_);
  w.I32List(queued_);
  w.I32List(received_);
}

}  // namespace cuvtrack::agent
