// The robot's commutation rule (RobotAgent::Commutes), what the explorer's commuting
// reductions trust; network::CheckCommutation and the commutation tests hold it to what the
// robot does.
#include <algorithm>
#include <array>
#include <span>
#include <utility>

#include "core/robot/robot_agent.h"

namespace cuvtrack::robot {

using messages::Kind;
using messages::Message;

namespace {

bool IsTick(const Message& m) { return m.kind == Kind::kStart && StartKindOf(m) == StartKind::kTick; }

// The pairs of kinds (of one epoch, from different senders) whose handling never depends on
// the order, each with why:
//  - beacon, beacon: kept by sender; before the beacon timer, which comes only once every
//    beacon has arrived, a beacon sends nothing, and an early one waits sorted (Defer);
//  - tick (a kStart with a payload), beacon: an early beacon waits for the tick, a late one
//    is kept; the tick's beacon goes out either way;
//  - request with request, scan or partial: a request is answered at once from the last
//    epoch's posterior, to its sender only, and changes nothing the others read;
//  - scan, partial: a scan is kept by sender, a partial folded into an exact sum by sender;
//  - return of a walk with reply, scan or partial: the walk and the PHD step share no state.
constexpr std::array<std::pair<Kind, Kind>, 9> kCommuting{{
    {Kind::kBeacon, Kind::kBeacon},
    {Kind::kStart, Kind::kBeacon},
    {Kind::kRequest, Kind::kRequest},
    {Kind::kRequest, Kind::kScan},
    {Kind::kRequest, Kind::kPartial},
    {Kind::kScan, Kind::kPartial},
    {Kind::kExgReturn, Kind::kReply},
    {Kind::kExgReturn, Kind::kScan},
    {Kind::kExgReturn, Kind::kPartial},
}};

bool Listed(Kind a, Kind b) {
  return std::any_of(kCommuting.begin(), kCommuting.end(), [a, b](const std::pair<Kind, Kind>& p) {
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
  });
}

}  // namespace

bool RobotAgent::Commutes(const Message& a, const Message& b) const {
  // With retransmission the log of what was sent and timers ahead of quiescence join the
  // state: nothing is claimed.
  if (config_.retransmit || a.from == b.from || a.session != b.session) return false;
  if ((a.kind == Kind::kStart && !IsTick(a)) || (b.kind == Kind::kStart && !IsTick(b))) return false;
  return Listed(a.kind, b.kind);
}

bool RobotAgent::MayCommute(const Message& a) const {
  if (config_.retransmit || (a.kind == Kind::kStart && !IsTick(a))) return false;
  return std::any_of(kCommuting.begin(), kCommuting.end(),
                     [&a](const std::pair<Kind, Kind>& p) { return p.first == a.kind || p.second == a.kind; });
}

bool RobotAgent::BeforeBeaconTimer(int epoch) const {
  if (epoch_ == epoch) return stage_ == Stage::kBeacons && !knowledge_.at(epoch)->beacon_timer;
  return epoch_ == epoch - 1 && (epoch_ < 0 || finished());
}

// The beacon round of epoch e: from the ticks of e (handed out at a quiescent point) to the
// beacon timers of e, which the harness hands out only at the next quiescent point, after
// every beacon of e has arrived. While a beacon or tick of e is in flight the network is not
// quiet, so no robot has its beacon timer of e, and no robot sends anything but its beacon of
// e (on its tick): what can reach this robot before m is beacons of e and its own tick of e.
// Each pair of those commutes in the state sense (the table's beacon pairs: before the
// timer a beacon sends nothing and waits sorted or is kept by sender; the tick's beacon goes
// out whichever came first). The messages in flight here are checked to be of that round.
bool RobotAgent::CommutesWithEveryPriorDelivery(const Message& m, std::span<const Message* const> in_flight) const {
  if (config_.retransmit) return false;
  const int epoch = m.session;
  const auto of_round = [epoch](const Message& x) { return x.session == epoch && (x.kind == Kind::kBeacon || IsTick(x)); };
  return of_round(m) && BeforeBeaconTimer(epoch) &&
         std::all_of(in_flight.begin(), in_flight.end(), [&of_round](const Message* x) { return of_round(*x); });
}

}  // namespace cuvtrack::robot
