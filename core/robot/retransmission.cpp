// Retransmission: a robot whose epoch stalls asks again for what it waits for, and answers such
// requests from the log of what it sent this epoch.
//
// Repair is driven by the receiver, because a broadcast radio never says who heard a beacon
// or a cell: only the robot that waits knows what it misses. On each timer round a robot sends
// every peer it waits for one kPull naming the kinds it waits for, and resends to that peer
// the messages that prompt those answers (a walk visit prompts its return, a request its
// reply, a scan its partial sums, partial sums their normalizer). A robot that receives a pull
// resends, from its log, every message of those kinds it sent to the puller this epoch (a
// broadcast as the copy the puller would have got). An answer is the acknowledgement of its
// prompt, so nothing is acknowledged twice, and at 0 % loss no timer fires and nothing extra
// is sent. Receivers stay idempotent: an exact repeat is dropped by the duplicate filter
// (RobotAgent::OnMessage), so a resent message that had arrived changes nothing.
#include "core/robot/robot_agent.h"

#include <algorithm>
#include <optional>

namespace cuvtrack::robot {

using agent::Outbox;
using messages::Kind;
using messages::Message;

namespace {

// The message this robot sent whose answer is `awaited`, if the answer has a prompt.
std::optional<Kind> PromptOf(Kind awaited) {
  switch (awaited) {
    case Kind::kExgReturn:
      return Kind::kExgVisit;
    case Kind::kReply:
      return Kind::kRequest;
    case Kind::kPartial:
      return Kind::kScan;
    case Kind::kNormalizer:
      return Kind::kPartial;
    default:
      return std::nullopt;  // beacons, cells and scans come unprompted
  }
}

bool IsRepairableKind(std::int32_t kind) {
  switch (static_cast<Kind>(kind)) {
    case Kind::kBeacon:
    case Kind::kCell:
    case Kind::kExgVisit:
    case Kind::kExgReturn:
    case Kind::kRequest:
    case Kind::kReply:
    case Kind::kScan:
    case Kind::kPartial:
    case Kind::kNormalizer:
      return true;
    default:
      return false;
  }
}

}  // namespace

void RobotAgent::LogSent(const Message& message) {
  if (config_.retransmit && message.session == epoch_ && message.kind != Kind::kPull) sent_.push_back(message);
}

void RobotAgent::Resend(Outbox* out, const Message& logged, std::int32_t to) {
  Message copy = logged;
  copy.to = to;  // a broadcast goes again as the copy `to` would have got
  ++resent_messages_;
  Transmit(out, std::move(copy));
}

Outbox RobotAgent::OnTimer(int epoch, double round) {
  if (round == 0.0) return OnBeaconTimer(epoch);
  Outbox out;
  if (!config_.retransmit || epoch != epoch_ || finished()) {
    ++ignored_ticks_;
    return out;
  }
  ++timer_rounds_;
  // Only the beacon timer ends collection: a round that comes first (a node's clock, an
  // explorer's timer choice) must not cut it short.
  if (stage_ == Stage::kBeacons && config_.seeded_bug == SeededBug::kTimerClosesCollection) {
    knowledge_.at(epoch_).mut().beacon_timer = true;
    Advance(&out);
    if (finished()) return out;
  }
  const std::vector<agent::Wait> waits = waiting_for();  // by peer, then kind
  for (auto first = waits.begin(); first != waits.end();) {
    const std::int32_t peer = first->peer;
    const auto last = std::find_if(first, waits.end(), [peer](const agent::Wait& w) { return w.peer != peer; });
    Message pull = agent::MakeMessage(Kind::kPull, config_.id, peer, epoch_);
    pull.values = {round};  // each round's pull differs, so the duplicate filter keeps it
    std::vector<Kind> prompts;
    for (auto w = first; w != last; ++w) {
      pull.ids.push_back(static_cast<std::int32_t>(w->kind));
      if (const std::optional<Kind> prompt = PromptOf(w->kind)) prompts.push_back(*prompt);
    }
    for (const Message& m : sent_) {
      if (m.to == peer && std::find(prompts.begin(), prompts.end(), m.kind) != prompts.end()) Resend(&out, m, peer);
    }
    ++pulls_sent_;
    Send(&out, std::move(pull));
    first = last;
  }
  return out;
}

void RobotAgent::AnswerPull(const Message& pull, Outbox* out) {
  if (pull.values.size() != 1 || pull.ids.empty() || !std::all_of(pull.ids.begin(), pull.ids.end(), IsRepairableKind)) {
    ++rejected_messages_;
    return;
  }
  for (const Message& m : sent_) {
    const bool to_puller = m.to == pull.from || m.to == messages::kBroadcastId;
    if (to_puller && std::find(pull.ids.begin(), pull.ids.end(), static_cast<std::int32_t>(m.kind)) != pull.ids.end()) {
      Resend(out, m, pull.from);
    }
  }
}

}  // namespace cuvtrack::robot
