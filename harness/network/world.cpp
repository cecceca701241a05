#include "harness/network/world.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "core/messages/wire.h"

namespace cuvtrack::network {

World::World(std::vector<std::unique_ptr<agent::Agent>> agents) : agents_(std::move(agents)) {
  for (const auto& a : agents_) {
    if (!a) throw std::invalid_argument("World: null agent");
  }
  std::sort(agents_.begin(), agents_.end(), [](const auto& a, const auto& b) { return a->id() < b->id(); });
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    const int id = agents_[k]->id();
    if (k > 0 && agents_[k - 1]->id() == id) throw std::invalid_argument("World: repeated robot id " + std::to_string(id));
    if (id == messages::kDriverId) throw std::invalid_argument("World: robot id -1 is reserved for the harness");
    ids_.push_back(id);
    QueueStart(id);
  }
}

World::World(std::vector<std::unique_ptr<agent::Agent>> agents, std::unique_ptr<Driver> driver) : World(std::move(agents)) {
  if (!driver) throw std::invalid_argument("World: null driver");
  channels_.clear();
  driver_ = std::move(driver);
  Refill();
}

std::vector<messages::Message>& World::QueueOf(const ChannelKey& channel) { return OpenChannel(channel, channels_.end())->second; }

World::Channels::iterator World::OpenChannel(const ChannelKey& channel, Channels::iterator after) {
  // `after` is a channel before `channel` (or end): when the next one is not before it either,
  // that is where `channel` is or goes, without a search from the root.
  Channels::iterator it;
  if (after != channels_.end() && after->first < channel) {
    it = std::next(after);
    if (it != channels_.end() && it->first < channel) it = channels_.lower_bound(channel);
  } else {
    it = channels_.lower_bound(channel);
  }
  if (it != channels_.end() && it->first == channel) return it;
  if (spare_.empty()) return channels_.emplace_hint(it, channel, std::vector<messages::Message>());
  auto node = std::move(spare_.back());
  spare_.pop_back();
  node.key() = channel;
  return channels_.insert(it, std::move(node));
}

void World::Retire(Channels::iterator channel) {
  // Bounded: after a burst of open channels the world keeps no more than this many nodes.
  constexpr std::size_t kMaxSpares = 1 << 16;
  auto node = channels_.extract(channel);
  if (spare_.size() < kMaxSpares) spare_.push_back(std::move(node));
}

void World::Refill() {
  if (!driver_ || !channels_.empty()) return;
  for (messages::Message& tick : driver_->OnQuiet(*this)) Tick(std::move(tick));
}

void World::Tick(messages::Message tick) {
  if (tick.kind != messages::Kind::kStart || tick.from != messages::kDriverId) {
    throw std::invalid_argument("World::Tick: a tick is a start message from the harness");
  }
  static_cast<void>(IndexOf(tick.to));
  QueueFromHarness(std::move(tick));
}

void World::QueueStart(int id) { QueueFromHarness(agent::MakeMessage(messages::Kind::kStart, messages::kDriverId, id, id)); }

void World::QueueFromHarness(messages::Message message) {
  const int session = message.session;
  QueueOf(ChannelKey{messages::kDriverId, message.to}).push_back(std::move(message));
  Unpark(session);
}

void World::Unpark(int session) {
  if (parked_.empty()) return;
  const auto due = std::stable_partition(parked_.begin(), parked_.end(), [session](const ParkedMessage& p) { return p.release > session; });
  for (auto it = due; it != parked_.end(); ++it) QueueOf(it->channel).push_back(std::move(it->message));
  parked_.erase(due, parked_.end());
}

void World::set_late_epochs(int epochs) {
  if (epochs < 1) throw std::invalid_argument("World: late epochs must be >= 1, got " + std::to_string(epochs));
  late_epochs_ = epochs;
}

World::World(const World& other)
    : ids_(other.ids_),
      channels_(other.channels_),
      parked_(other.parked_),
      late_epochs_(other.late_epochs_),
      steps_(other.steps_),
      driver_(other.driver_ ? other.driver_->Clone() : nullptr) {
  agents_.reserve(other.agents_.size());
  for (const auto& a : other.agents_) agents_.push_back(a->Clone());
}

World& World::operator=(const World& other) {
  if (this != &other) {
    World copy(other);
    *this = std::move(copy);
  }
  return *this;
}

std::vector<ChannelKey> World::Enabled() const {
  std::vector<ChannelKey> keys;
  Enabled(&keys);
  return keys;
}

void World::Enabled(std::vector<ChannelKey>* out) const {
  out->clear();
  for (const auto& [key, queue] : channels_) out->push_back(key);
}

ChannelKey World::FirstEnabled() const {
  if (channels_.empty()) throw std::logic_error("FirstEnabled: nothing is in flight");
  return channels_.begin()->first;
}

bool World::IsEnabled(const ChannelKey& channel) const {
  if (channel.from != kTimerSource) return channels_.contains(channel);
  const std::vector<ChannelKey> timers = TimerChoices();
  return std::binary_search(timers.begin(), timers.end(), channel);
}

std::vector<ChannelKey> World::TimerChoices() const {
  std::vector<ChannelKey> out;
  if (driver_) {
    for (const int robot : driver_->TimerChoices(*this)) out.push_back(ChannelKey{kTimerSource, robot});
  }
  return out;
}

messages::Message Driver::FireTimer(const World& world, int robot) {
  static_cast<void>(world);
  throw std::logic_error("robot " + std::to_string(robot) + ": this driver fires no timer");
}

std::size_t World::Pending(const ChannelKey& channel) const {
  const auto it = channels_.find(channel);
  return it == channels_.end() ? 0 : it->second.size();
}

const messages::Message& World::Head(const ChannelKey& channel) const {
  const auto it = channels_.find(channel);
  if (it == channels_.end()) {
    throw std::invalid_argument("no message in flight from " + std::to_string(channel.from) + " to " +
                                std::to_string(channel.to));
  }
  return it->second.front();
}

std::size_t World::IndexOf(int id) const {
  const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  if (it == ids_.end() || *it != id) throw std::invalid_argument("no robot " + std::to_string(id));
  return static_cast<std::size_t>(it - ids_.begin());
}

const agent::Agent& World::agent(int id) const { return *agents_[IndexOf(id)]; }

agent::Agent& World::mutable_agent(int id) { return *agents_[IndexOf(id)]; }

void World::Tick(int id) {
  static_cast<void>(IndexOf(id));
  QueueStart(id);
}

void World::Post(int sender, agent::Outbox outbox) {
  for (messages::Message& m : outbox) {
    if (m.from != sender) {
      throw std::runtime_error("robot " + std::to_string(sender) + " sent a message in the name of " + std::to_string(m.from));
    }
    if (m.to == sender) throw std::runtime_error("robot " + std::to_string(sender) + " sent a message to itself");
    if (m.to == messages::kBroadcastId) {
      std::vector<int> receivers;
      if (driver_) {
        receivers = driver_->Reach(sender);
      } else {
        for (const auto& a : agents_) {
          if (a->id() != sender) receivers.push_back(a->id());
        }
      }
      // Receivers come in ascending order, so each channel is found next to the previous one.
      auto previous = channels_.end();
      for (const int to : receivers) {
        (void)IndexOf(to);
        messages::Message copy = m;
        copy.to = to;
        previous = OpenChannel(ChannelKey{m.from, to}, previous);
        previous->second.push_back(std::move(copy));
      }
      continue;
    }
    try {
      (void)IndexOf(m.to);
    } catch (const std::invalid_argument&) {
      throw std::runtime_error("robot " + std::to_string(sender) + " sent a message to unknown robot " + std::to_string(m.to));
    }
    if (driver_ && !driver_->Carries(m.from, m.to)) continue;
    QueueOf(ChannelKey{m.from, m.to}).push_back(std::move(m));
  }
}

namespace {

[[noreturn]] void ThrowEmptyChannel(const ChannelKey& channel) {
  throw std::invalid_argument("step on an empty channel " + std::to_string(channel.from) + ">" + std::to_string(channel.to));
}

}  // namespace

void World::Deliver(const ChannelKey& channel) {
  const auto it = channels_.find(channel);
  if (it == channels_.end()) ThrowEmptyChannel(channel);
  ++steps_;
  messages::Message message = std::move(it->second.front());
  it->second.erase(it->second.begin());
  if (it->second.empty()) Retire(it);
  Dispatch(message);
  Refill();
}

void World::Dispatch(const messages::Message& message) {
  agent::Agent& receiver = *agents_[IndexOf(message.to)];
  agent::Outbox out = message.kind == messages::Kind::kStart ? receiver.OnTick(message) : receiver.OnMessage(message);
  Post(receiver.id(), std::move(out));
}

TraceEntry World::Apply(const Step& step) {
  if (step.action == Action::kTimer) return ApplyTimer(step);
  const auto it = channels_.find(step.channel);
  if (it == channels_.end()) ThrowEmptyChannel(step.channel);
  std::vector<messages::Message>& queue = it->second;
  TraceEntry entry;
  entry.index = steps_++;
  entry.action = step.action;
  entry.from = step.channel.from;
  entry.to = step.channel.to;
  entry.kind = queue.front().kind;
  entry.session = queue.front().session;
  entry.hash = messages::PayloadHash(queue.front());

  messages::Message message;
  switch (step.action) {
    case Action::kDrop:
      queue.erase(queue.begin());
      break;
    case Action::kDelay:
      std::rotate(queue.begin(), queue.begin() + 1, queue.end());
      break;
    case Action::kDeliver:
      message = std::move(queue.front());
      queue.erase(queue.begin());
      break;
    case Action::kDuplicate:
      message = queue.front();
      break;
    case Action::kLate:
      parked_.push_back(ParkedMessage{queue.front().session + std::int64_t{late_epochs_}, step.channel, std::move(queue.front())});
      queue.erase(queue.begin());
      break;
  }
  if (queue.empty()) Retire(it);
  if (step.action == Action::kDeliver || step.action == Action::kDuplicate) Dispatch(message);
  Refill();
  return entry;
}

TraceEntry World::ApplyTimer(const Step& step) {
  if (step.channel.from != kTimerSource || !IsEnabled(step.channel)) {
    throw std::invalid_argument("no timer of robot " + std::to_string(step.channel.to) + " can fire now");
  }
  const messages::Message timer = driver_->FireTimer(*this, step.channel.to);
  TraceEntry entry;
  entry.index = steps_++;
  entry.action = Action::kTimer;
  entry.from = kTimerSource;
  entry.to = step.channel.to;
  entry.kind = timer.kind;
  entry.session = timer.session;
  entry.hash = messages::PayloadHash(timer);
  Dispatch(timer);
  Refill();
  return entry;
}

void World::AppendState(std::string* out) const {
  for (const auto& a : agents_) a->AppendState(out);
  messages::ByteWriter w(out);
  w.U32(static_cast<std::uint32_t>(channels_.size()));
  for (const auto& [key, queue] : channels_) {
    w.I32(key.from);
    w.I32(key.to);
    w.U32(static_cast<std::uint32_t>(queue.size()));
    for (const messages::Message& m : queue) messages::AppendEncoded(m, out);
  }
  w.U32(static_cast<std::uint32_t>(parked_.size()));
  for (const ParkedMessage& p : parked_) {
    w.U64(static_cast<std::uint64_t>(p.release));
    messages::AppendEncoded(p.message, out);  // the message names its channel
  }
  if (driver_) driver_->AppendState(out);
}

}  // namespace cuvtrack::network
