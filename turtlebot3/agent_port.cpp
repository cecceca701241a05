#include "turtlebot3/agent_port.h"

#include <deque>
#include <stdexcept>

#include "core/agent/agent.h"

namespace cuvtrack::tb3 {

AgentPort::AgentPort(robot::RobotAgent agent, int team_size)
    : AgentPort(std::make_unique<robot::RobotAgent>(std::move(agent)), team_size) {}

AgentPort::AgentPort(std::unique_ptr<agent::Agent> agent, int team_size) : agent_(std::move(agent)), team_size_(team_size) {
  if (!agent_) throw std::invalid_argument("AgentPort: null agent");
  if (agent_->id() < 0 || agent_->id() >= team_size) throw std::invalid_argument("AgentPort: robot id outside the team");
  robot_ = dynamic_cast<const robot::RobotAgent*>(agent_.get());
}

const robot::RobotAgent& AgentPort::agent() const {
  if (robot_ == nullptr) throw std::logic_error("AgentPort: the agent is not a robot::RobotAgent");
  return *robot_;
}

bool AgentPort::ready_for_tick() const { return robot_ == nullptr ? !started_ : robot_->epoch() < 0 || robot_->epoch_done(); }

AgentPort::Result AgentPort::Start() {
  if (started_) return {};
  started_ = true;
  return Run(agent::MakeMessage(messages::Kind::kStart, messages::kDriverId, agent_->id(), agent_->id()), true);
}

AgentPort::Result AgentPort::Tick(const robot::TickInput& tick) {
  try {
    started_ = true;
    return Run(robot::EncodeTick(agent_->id(), tick), true);
  } catch (const std::invalid_argument&) {
    ++bad_ticks_;
    return {};
  }
}

AgentPort::Result AgentPort::Timer(int epoch, int round) {
  if (epoch < 0 || round < 0) return {};
  return Run(robot::EncodeTimer(agent_->id(), epoch, round), true);
}

AgentPort::Result AgentPort::Deadline(int epoch) {
  if (epoch < 0) return {};
  return Run(robot::EncodeDeadline(agent_->id(), epoch), true);
}

AgentPort::Result AgentPort::Receive(std::span<const std::uint8_t> bytes) {
  messages::DecodeResult decoded = messages::Decode(bytes);
  if (!decoded) {
    ++decode_errors_;
    return {};
  }
  messages::Message& m = *decoded.message;
  if (m.from == agent_->id() || (m.to != messages::kBroadcastId && m.to != agent_->id())) return {};
  m.to = agent_->id();
  ++received_;
  // The agent ignores what belongs to an epoch it has left (a robot back from a pause hears
  // the end of its old epoch): counted here, so that a run shows how much came too late.
  if (robot_ != nullptr && m.session < robot_->epoch()) ++past_epoch_messages_;
  try {
    return Run(m, false);
  } catch (const std::exception&) {
    // The agent rejects what it cannot place by counting it; a throw here is a bug it must
    // not turn into a crash of the robot.
    ++agent_errors_;
    return {};
  }
}

bool AgentPort::TakeEpochFinished() {
  if (robot_ == nullptr || robot_->epoch() <= reported_epoch_ || !robot_->epoch_done()) return false;
  reported_epoch_ = robot_->epoch();
  return true;
}

AgentPort::Result AgentPort::Run(const messages::Message& input, bool tick) {
  Result result;
  std::deque<messages::Message> local{input};
  bool first = true;
  while (!local.empty()) {
    const messages::Message m = std::move(local.front());
    local.pop_front();
    const agent::Outbox out = first && tick ? agent_->OnTick(m) : agent_->OnMessage(m);
    first = false;
    const std::size_t sent_before = result.radio.size();
    for (const messages::Message& o : out) {
      if (o.to == agent_->id()) {
        local.push_back(o);
        continue;
      }
      try {
        result.radio.push_back(messages::Encode(o));
      } catch (const std::invalid_argument&) {
        ++encode_errors_;
      }
    }
    const bool finished = TakeEpochFinished();
    result.epoch_finished = result.epoch_finished || finished;
    if (observer_ != nullptr) {
      observer_->OnEvent(m, std::span<const Bytes>(result.radio).subspan(sent_before), *this, finished);
    }
  }
  return result;
}

}  // namespace cuvtrack::tb3
