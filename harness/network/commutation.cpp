#include "harness/network/commutation.h"

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace cuvtrack::network {
namespace {

agent::Outbox Handle(agent::Agent& agent, const messages::Message& m) {
  return m.kind == messages::Kind::kStart ? agent.OnTick(m) : agent.OnMessage(m);
}

// True when some message of `x` and some of `y` go to the same robot (a broadcast to every one).
bool ShareReceiver(const agent::Outbox& x, const agent::Outbox& y) {
  return std::any_of(x.begin(), x.end(), [&y](const messages::Message& m) {
    return std::any_of(y.begin(), y.end(), [&m](const messages::Message& n) {
      return m.to == messages::kBroadcastId || n.to == messages::kBroadcastId || m.to == n.to;
    });
  });
}

// The messages of `x` then `y` that reach robot `to` (a broadcast reaches every robot).
std::vector<messages::Message> ReachingOf(const agent::Outbox& x, const agent::Outbox& y, int to) {
  std::vector<messages::Message> out;
  for (const agent::Outbox* box : {&x, &y}) {
    for (const messages::Message& m : *box) {
      if (m.to == to || m.to == messages::kBroadcastId) out.push_back(m);
    }
  }
  return out;
}

// Per receiver named in any outbox, and for every other robot (broadcasts only), the same
// sequence after both orders.
bool SameChannels(const agent::Outbox& first_ab, const agent::Outbox& second_ab, const agent::Outbox& first_ba,
                  const agent::Outbox& second_ba) {
  std::set<int> receivers{messages::kBroadcastId};  // stands for a robot no unicast names
  for (const agent::Outbox* box : {&first_ab, &second_ab, &first_ba, &second_ba}) {
    for (const messages::Message& m : *box) receivers.insert(m.to);
  }
  return std::all_of(receivers.begin(), receivers.end(), [&](int to) {
    return ReachingOf(first_ab, second_ab, to) == ReachingOf(first_ba, second_ba, to);
  });
}

}  // namespace

CommuteCheck CheckCommutation(const agent::Agent& agent, const messages::Message& a, const messages::Message& b) {
  const std::unique_ptr<agent::Agent> ab = agent.Clone();
  const agent::Outbox a_first = Handle(*ab, a);
  const agent::Outbox b_second = Handle(*ab, b);
  const std::unique_ptr<agent::Agent> ba = agent.Clone();
  const agent::Outbox b_first = Handle(*ba, b);
  const agent::Outbox a_second = Handle(*ba, a);
  std::string state_ab;
  std::string state_ba;
  ab->AppendState(&state_ab);
  ba->AppendState(&state_ba);
  return CommuteCheck{.same_state = state_ab == state_ba,
                      .same_outboxes = a_first == a_second && b_first == b_second,
                      .disjoint = !ShareReceiver(a_first, b_first),
                      .same_channels = SameChannels(a_first, b_second, b_first, a_second)};
}

}  // namespace cuvtrack::network
