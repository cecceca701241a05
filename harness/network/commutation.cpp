#include "harness/network/commutation.h"

#include <algorithm>
#include <memory>
#include <string>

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
                      .disjoint = !ShareReceiver(a_first, b_first)};
}

}  // namespace cuvtrack::network
