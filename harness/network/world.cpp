#include "harness/network/world.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

#include "core/messages/wire.h"

namespace cuvtrack::network {

World::World(std::vector<std::unique_ptr<agent::Agent>> agents) {
  for (auto& a : agents) {
    if (!a) throw std::invalid_argument("World: null agent");
    agents_.push_back(std::move(a));
  }
  agent_digests_.assign(agents_.size(), std::nullopt);
  std::sort(agents_.begin(), agents_.end(), [](const auto& a, const auto& b) { return a->id() < b->id(); });
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    const int id = agents_[k]->id();
    if (k > 0 && agents_[k - 1]->id() == id) throw std::invalid_argument("World: repeated robot id " + std::to_string(id));
    if (id == messages::kDriverId) throw std::invalid_argument("World: robot id -1 is reserved for the harness");
    ids_.push_back(id);
  }
  dense_ids_ = !ids_.empty() && static_cast<std::int64_t>(ids_.back()) - ids_.front() + 1 == static_cast<std::int64_t>(ids_.size());
  driver_row_ = static_cast<std::size_t>(std::lower_bound(ids_.begin(), ids_.end(), messages::kDriverId) - ids_.begin());
  senders_ = ids_;
  senders_.insert(senders_.begin() + static_cast<std::ptrdiff_t>(driver_row_), messages::kDriverId);
  ResetChannels();
  for (const int id : ids_) QueueStart(id);
}

World::World(std::vector<std::unique_ptr<agent::Agent>> agents, std::unique_ptr<Driver> driver) : World(std::move(agents)) {
  if (!driver) throw std::invalid_argument("World: null driver");
  ResetChannels();
  driver_ = std::move(driver);
  Refill();
}

void World::ResetChannels() {
  rows_.clear();
  rows_.resize(senders_.size());
  // A power of two of rows (the rows past senders_ stay empty), so NthEnabled's descent never
  // leaves the tree and needs no bounds test.
  fenwick_top_ = 1;
  while (fenwick_top_ < senders_.size()) fenwick_top_ *= 2;
  row_counts_.assign(fenwick_top_ + 1, 0);
  in_flight_ = 0;
}

std::size_t World::RowOf(std::int32_t from) const {
  if (from == messages::kDriverId) return driver_row_;
  const std::size_t k = FindIndex(from);
  if (k == std::string::npos) return k;
  return k < driver_row_ ? k : k + 1;
}

namespace {

// Channels a row makes room for when its first one opens.
constexpr std::size_t kFirstRowCapacity = 8;

// The first channel of `row` whose receiver is not below `to`.
template <typename Row>
auto LowerBound(Row& row, std::int32_t to) {
  return std::lower_bound(row.begin(), row.end(), to, [](const auto& c, std::int32_t t) { return c.to < t; });
}

}  // namespace

const World::Channel* World::Find(const ChannelKey& channel) const {
  if (hint_row_ < rows_.size() && senders_[hint_row_] == channel.from && hint_at_ < rows_[hint_row_].size() &&
      rows_[hint_row_][hint_at_].to == channel.to) {
    return &rows_[hint_row_][hint_at_];
  }
  const std::size_t row = RowOf(channel.from);
  if (row == std::string::npos) return nullptr;
  const auto it = LowerBound(rows_[row], channel.to);
  return it != rows_[row].end() && it->to == channel.to ? &*it : nullptr;
}

World::Channel* World::Find(const ChannelKey& channel) { return const_cast<Channel*>(std::as_const(*this).Find(channel)); }

std::vector<messages::Message>& World::QueueOf(const ChannelKey& channel) {
  const std::size_t row = RowOf(channel.from);
  if (row == std::string::npos) throw std::logic_error("World: no sender " + std::to_string(channel.from));
  const auto it = LowerBound(rows_[row], channel.to);
  if (it != rows_[row].end() && it->to == channel.to) return it->queue;
  return OpenAt(row, static_cast<std::size_t>(it - rows_[row].begin()), channel.to).queue;
}

World::Channel& World::Row::Insert(std::size_t at, Channel channel) {
  if (at == 0 && head_ > 0) {
    --head_;
    slots_[head_] = std::move(channel);
    return slots_[head_];
  }
  if (head_ > 0 && slots_.size() == slots_.capacity()) {
    slots_.erase(slots_.begin(), slots_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  return *slots_.insert(slots_.begin() + static_cast<std::ptrdiff_t>(head_ + at), std::move(channel));
}

void World::Row::Erase(std::size_t at) {
  if (at > 0) {
    slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(head_ + at));
    return;
  }
  ++head_;
  if (head_ == slots_.size()) {
    slots_.clear();
    head_ = 0;
  }
}

std::vector<messages::Message> World::TakeSpare() {
  if (spare_.empty()) return {};
  std::vector<messages::Message> queue = std::move(spare_.back());
  spare_.pop_back();
  return queue;
}

void World::KeepSpare(std::vector<messages::Message>& queue) {
  // Bounded: after a burst of open channels the world keeps no more than this many queues.
  constexpr std::size_t kMaxSpares = 1 << 16;
  if (spare_.size() < kMaxSpares) spare_.push_back(std::move(queue));
}

World::Channel& World::OpenAt(std::size_t row, std::size_t at, std::int32_t to) {
  Channel channel{.to = to, .queue = TakeSpare()};
  CountRow(row, 1);
  ++in_flight_;
  if (opened_.size() == kOpenedLog) opened_.clear();  // who follows falls back to listing
  opened_.push_back(ChannelKey{senders_[row], to});
  ++opened_total_;
  Row& r = rows_[row];
  // A copied world's rows come without capacity: one allocation for a robot's first few
  // channels instead of a doubling series from one.
  if (r.capacity() == 0) r.reserve(std::min<std::size_t>(kFirstRowCapacity, senders_.size()));
  return r.Insert(at, std::move(channel));
}

void World::Close(std::size_t row, const Channel* channel) {
  Row& r = rows_[row];
  const std::size_t at = r.PlaceOf(channel);
  KeepSpare(r[at].queue);
  r.Erase(at);
  CountRow(row, -1);
  --in_flight_;
}

void World::CountRow(std::size_t row, int delta) {
  for (std::size_t i = row + 1; i < row_counts_.size(); i += i & (~i + 1)) row_counts_[i] += static_cast<std::uint32_t>(delta);
}

std::optional<std::span<const ChannelKey>> World::OpenedSince(std::uint64_t count) const {
  const std::uint64_t first = opened_total_ - opened_.size();
  if (count < first || count > opened_total_) return std::nullopt;
  return std::span<const ChannelKey>(opened_).subspan(static_cast<std::size_t>(count - first));
}

ChannelKey World::NthEnabled(std::size_t k) const {
  if (k >= in_flight_) throw std::out_of_range("NthEnabled: only " + std::to_string(in_flight_) + " channels in flight");
  // Fenwick descent: the last row whose prefix count is ≤ k, then the k-th channel in the next.
  // Without branches: k is random, so a branch per level would be mispredicted half the time.
  std::size_t pos = 0;
  for (std::size_t step = fenwick_top_ / 2; step > 0; step /= 2) {
    const std::size_t count = row_counts_[pos + step];
    const bool right = count <= k;
    pos += right ? step : 0;
    k -= right ? count : 0;
  }
  hint_row_ = pos;
  hint_at_ = k;
  return ChannelKey{senders_[pos], rows_[pos][k].to};
}

void World::Refill() {
  if (!driver_ || in_flight_ != 0) return;
  for (messages::Message& tick : MutableDriver().OnQuiet(*this)) Tick(std::move(tick));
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
    : agents_(other.agents_),
      agent_digests_(other.agent_digests_),
      driver_digest_(other.driver_digest_),
      ids_(other.ids_),
      dense_ids_(other.dense_ids_),
      senders_(other.senders_),
      driver_row_(other.driver_row_),
      rows_(other.rows_),
      row_counts_(other.row_counts_),
      fenwick_top_(other.fenwick_top_),
      in_flight_(other.in_flight_),
      opened_total_(other.opened_total_),
      parked_(other.parked_),
      late_epochs_(other.late_epochs_),
      steps_(other.steps_),
      driver_(other.driver_) {}

agent::Agent& World::MutableAgentAt(std::size_t k) {
  std::shared_ptr<agent::Agent>& a = agents_[k];
  if (a.use_count() > 1) {
    std::shared_ptr<agent::Agent>* spare = k < spare_agents_.size() && spare_agents_[k] ? &spare_agents_[k] : nullptr;
    if (spare != nullptr && (*spare)->AssignFrom(*a)) {
      a = std::move(*spare);
    } else {
      a = std::shared_ptr<agent::Agent>(a->Clone());
    }
  }
  agent_digests_[k].reset();
  return *a;
}

void World::KeepSpareAgents() {
  spare_agents_.resize(agents_.size());
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    if (agents_[k].use_count() == 1) spare_agents_[k] = std::move(agents_[k]);
  }
}

Driver& World::MutableDriver() {
  if (driver_.use_count() > 1) driver_ = std::shared_ptr<Driver>(driver_->Clone());
  driver_digest_.reset();
  return *driver_;
}

World& World::operator=(const World& other) {
  if (this == &other) return *this;
  KeepSpareAgents();
  agents_ = other.agents_;
  agent_digests_ = other.agent_digests_;
  driver_digest_ = other.driver_digest_;
  ids_ = other.ids_;
  dense_ids_ = other.dense_ids_;
  senders_ = other.senders_;
  driver_row_ = other.driver_row_;
  CopyChannels(other);
  row_counts_ = other.row_counts_;
  fenwick_top_ = other.fenwick_top_;
  in_flight_ = other.in_flight_;
  hint_row_ = 0;
  hint_at_ = 0;
  opened_.clear();
  opened_total_ = other.opened_total_;
  parked_ = other.parked_;
  late_epochs_ = other.late_epochs_;
  steps_ = other.steps_;
  driver_ = other.driver_;
  return *this;
}

void World::CopyChannels(const World& other) {
  rows_.resize(other.rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    Row& row = rows_[r];
    for (Channel& c : row) {
      c.queue.clear();
      KeepSpare(c.queue);
    }
    row.Clear();
    const Row& from = other.rows_[r];
    row.reserve(from.size());
    for (const Channel& c : from) row.Insert(row.size(), Channel{.to = c.to, .queue = TakeSpare()}).queue = c.queue;
  }
}

std::vector<ChannelKey> World::Enabled() const {
  std::vector<ChannelKey> keys;
  Enabled(&keys);
  return keys;
}

void World::Enabled(std::vector<ChannelKey>* out) const {
  out->clear();
  out->reserve(in_flight_);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (const Channel& c : rows_[r]) out->push_back(ChannelKey{senders_[r], c.to});
  }
}

ChannelKey World::FirstEnabled() const {
  if (in_flight_ == 0) throw std::logic_error("FirstEnabled: nothing is in flight");
  return NthEnabled(0);
}

bool World::IsEnabled(const ChannelKey& channel) const {
  if (channel.from != kTimerSource) return Find(channel) != nullptr;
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
  const Channel* c = Find(channel);
  return c == nullptr ? 0 : c->queue.size();
}

const messages::Message& World::Head(const ChannelKey& channel) const {
  const Channel* c = Find(channel);
  if (c == nullptr) {
    throw std::invalid_argument("no message in flight from " + std::to_string(channel.from) + " to " +
                                std::to_string(channel.to));
  }
  return c->queue.front();
}

std::span<const messages::Message> World::InFlight(const ChannelKey& channel) const {
  const Channel* c = Find(channel);
  if (c == nullptr) return {};
  return c->queue;
}

std::size_t World::FindIndex(int id) const {
  if (dense_ids_) {
    const std::int64_t k = static_cast<std::int64_t>(id) - ids_.front();
    return k >= 0 && k < static_cast<std::int64_t>(ids_.size()) ? static_cast<std::size_t>(k) : std::string::npos;
  }
  const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  if (it == ids_.end() || *it != id) return std::string::npos;
  return static_cast<std::size_t>(it - ids_.begin());
}

std::size_t World::IndexOf(int id) const {
  const std::size_t k = FindIndex(id);
  if (k == std::string::npos) throw std::invalid_argument("no robot " + std::to_string(id));
  return k;
}

const agent::Agent& World::agent(int id) const { return *agents_[IndexOf(id)]; }

agent::Agent& World::mutable_agent(int id) { return MutableAgentAt(IndexOf(id)); }

void World::Tick(int id) {
  static_cast<void>(IndexOf(id));
  QueueStart(id);
}

void World::Post(int sender, std::span<messages::Message> outbox) {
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
      PostBroadcast(sender, std::move(m), receivers);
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

void World::PostBroadcast(int sender, messages::Message message, const std::vector<int>& receivers) {
  const std::size_t row = RowOf(sender);
  // Receivers come in ascending order, so each channel is found at or after the previous one.
  std::size_t at = 0;
  for (const int to : receivers) {
    (void)IndexOf(to);
    while (at < rows_[row].size() && rows_[row][at].to < to) ++at;
    Channel& channel = at < rows_[row].size() && rows_[row][at].to == to ? rows_[row][at] : OpenAt(row, at, to);
    // The last receiver takes the message itself: one copy fewer per broadcast.
    messages::Message& copy = &to == &receivers.back() ? channel.queue.emplace_back(std::move(message)) : channel.queue.emplace_back(message);
    copy.to = to;
  }
}

namespace {

[[noreturn]] void ThrowEmptyChannel(const ChannelKey& channel) {
  throw std::invalid_argument("step on an empty channel " + std::to_string(channel.from) + ">" + std::to_string(channel.to));
}

}  // namespace

void World::Deliver(const ChannelKey& channel) {
  Channel* c = Find(channel);
  if (c == nullptr) ThrowEmptyChannel(channel);
  ++steps_;
  messages::Message message = std::move(c->queue.front());
  c->queue.erase(c->queue.begin());
  if (c->queue.empty()) Close(RowOf(channel.from), c);
  Dispatch(message);
  Refill();
}

void World::Dispatch(const messages::Message& message) {
  agent::Agent& receiver = MutableAgentAt(IndexOf(message.to));
  outbox_.clear();
  if (message.kind == messages::Kind::kStart) {
    receiver.OnTickInto(message, &outbox_);
  } else {
    receiver.OnMessageInto(message, &outbox_);
  }
  Post(receiver.id(), outbox_);
}

TraceEntry World::Apply(const Step& step) {
  if (step.action == Action::kTimer) return ApplyTimer(step);
  Channel* c = Find(step.channel);
  if (c == nullptr) ThrowEmptyChannel(step.channel);
  std::vector<messages::Message>& queue = c->queue;
  TraceEntry entry;
  entry.index = steps_++;
  entry.action = step.action;
  entry.from = step.channel.from;
  entry.to = step.channel.to;
  entry.kind = queue.front().kind;
  entry.session = queue.front().session;
  entry.hash = messages::PayloadHash(queue.front());

  // Constructed only for the steps that dispatch it (moved, not assigned, out of the queue).
  std::optional<messages::Message> message;
  switch (step.action) {
    case Action::kDrop:
      queue.erase(queue.begin());
      break;
    case Action::kDelay:
      std::rotate(queue.begin(), queue.begin() + 1, queue.end());
      break;
    case Action::kDeliver:
      message.emplace(std::move(queue.front()));
      queue.erase(queue.begin());
      break;
    case Action::kDuplicate:
      message.emplace(queue.front());
      break;
    case Action::kLate:
      parked_.push_back(ParkedMessage{queue.front().session + std::int64_t{late_epochs_}, step.channel, std::move(queue.front())});
      queue.erase(queue.begin());
      break;
  }
  if (queue.empty()) Close(RowOf(step.channel.from), c);
  if (message) Dispatch(*message);
  Refill();
  return entry;
}

TraceEntry World::ApplyTimer(const Step& step) {
  if (step.channel.from != kTimerSource || !IsEnabled(step.channel)) {
    throw std::invalid_argument("no timer of robot " + std::to_string(step.channel.to) + " can fire now");
  }
  const messages::Message timer = MutableDriver().FireTimer(*this, step.channel.to);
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
  AppendMessages(out);
  if (driver_) driver_->AppendState(out);
}

Digest World::StateDigest() const {
  DigestBuilder builder;
  // Reused between calls (its capacity only): a state's parts are a few kilobytes.
  thread_local std::string bytes;
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    if (!agent_digests_[k]) {
      bytes.clear();
      agents_[k]->AppendState(&bytes);
      agent_digests_[k] = DigestOf(bytes);
    }
    builder.Add(*agent_digests_[k]);
  }
  bytes.clear();
  AppendMessages(&bytes);
  builder.Bytes(bytes);
  if (driver_ && !driver_digest_) {
    bytes.clear();
    driver_->AppendState(&bytes);
    driver_digest_ = DigestOf(bytes);
  }
  if (driver_) builder.Add(*driver_digest_);
  return builder.Finish();
}

void World::AppendMessages(std::string* out) const {
  messages::ByteWriter w(out);
  w.U32(static_cast<std::uint32_t>(in_flight_));
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (const Channel& c : rows_[r]) {
      w.I32(senders_[r]);
      w.I32(c.to);
      w.U32(static_cast<std::uint32_t>(c.queue.size()));
      for (const messages::Message& m : c.queue) messages::AppendEncoded(m, out);
    }
  }
  w.U32(static_cast<std::uint32_t>(parked_.size()));
  for (const ParkedMessage& p : parked_) {
    w.U64(static_cast<std::uint64_t>(p.release));
    messages::AppendEncoded(p.message, out);  // the message names its channel
  }
}

}  // namespace cuvtrack::network
