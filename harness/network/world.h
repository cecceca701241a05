#pragma once
/// @file
/// The virtual network: agents plus the messages in flight between them, one FIFO channel per
/// ordered pair of robots. Nothing moves unless a caller applies a Step, so whoever chooses
/// the steps (a scheduler, a replay, a model checker) controls the interleaving completely.

#include <compare>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/agent/agent.h"
#include "core/messages/message.h"
#include "core/messages/state_digest.h"
#include "onboard/recording_line.h"

namespace cuvtrack::network {

using messages::Digest;
using messages::DigestBuilder;
using messages::DigestOf;

/// A directed link; `from` is messages::kDriverId for the start events the harness injects.
struct ChannelKey {
  int from = 0;  ///< Sender id, or messages::kDriverId.
  int to = 0;    ///< Receiver id.
  auto operator<=>(const ChannelKey&) const = default;
};

/// What a step does to the head message of its channel (onboard::Action).
using onboard::Action;
using onboard::ActionFromName;
using onboard::ActionName;

/// The source of a timer step's channel: {kTimerSource, robot} names robot's timer.
inline constexpr std::int32_t kTimerSource = -3;

/// One scheduling decision.
struct Step {
  ChannelKey channel;                ///< Whose head message it acts on.
  Action action = Action::kDeliver;  ///< What it does to it.
  [[nodiscard]] bool operator==(const Step&) const = default;
};

/// What a step did: the record that goes into a trace (onboard::TraceEntry).
using onboard::TraceEntry;

class World;

/// The physical world of a closed loop, outside the network: it decides which robots a
/// broadcast reaches (radio range over the true positions) and, whenever nothing is in
/// flight, advances the world (motion, localization, sensing) and hands out the next ticks.
/// That a tick follows quiescence is the only synchronisation the harness imposes.
class Driver {
 public:
  virtual ~Driver() = default;
  /// A deep copy (exploration copies worlds).
  [[nodiscard]] virtual std::unique_ptr<Driver> Clone() const = 0;
  /// The robots a broadcast from `sender` reaches now, ascending, never `sender`.
  [[nodiscard]] virtual std::vector<int> Reach(int sender) const = 0;
  /// True when a unicast from `from` to `to` sent now can arrive; false when their link is
  /// down (a partition): then it never enters the network, as a broadcast never reaches a
  /// robot outside Reach, so no schedule (nor shrinking one) can carry it across.
  [[nodiscard]] virtual bool Carries(int from, int to) const {
    static_cast<void>(from);
    static_cast<void>(to);
    return true;
  }
  /// Robots whose retransmission timer may fire now, ahead of quiescence (exhaustive
  /// exploration's timer choices), ascending; none by default.
  [[nodiscard]] virtual std::vector<int> TimerChoices(const World& world) const {
    static_cast<void>(world);
    return {};
  }
  /// True when TimerChoices may be non-empty at some point of a run (timer steps ahead of
  /// quiescence exist); false by default. A persistent-set reduction that rests on the
  /// harness's messages coming only at quiescence is off then.
  [[nodiscard]] virtual bool HasTimerChoices() const { return false; }
  /// The timer message (a kStart from the harness) for `robot`, one of TimerChoices; counts it.
  [[nodiscard]] virtual messages::Message FireTimer(const World& world, int robot);
  /// Called when nothing is in flight (and once at the start): the next ticks, kStart
  /// messages from messages::kDriverId, or none when the run is over.
  [[nodiscard]] virtual std::vector<messages::Message> OnQuiet(const World& world) = 0;
  /// Canonical encoding of the driver's state (part of World::AppendState).
  virtual void AppendState(std::string* out) const = 0;

 protected:
  Driver() = default;
  Driver(const Driver&) = default;
  Driver& operator=(const Driver&) = default;
};

/// Agents and in-flight messages. A copy of a World behaves as a deep copy, but shares its
/// agents and driver with the original until one of them changes (copy on write: the step
/// that delivers to a robot clones that robot first, Agent::Clone, and the driver is cloned
/// when it is asked for ticks or a timer while shared), so that a copy per explored step costs
/// one agent and not the team. A world assigned another keeps the agents it owned alone and
/// copies into them (Agent::AssignFrom) instead of cloning, when their types allow it.
/// A message parked by a kLate step is not in flight: it goes back to the tail of its channel
/// as soon as a harness message (tick, start or delivery report) of session ≥ its session +
/// late_epochs() is queued, in the order the messages were parked; when the run ends first it
/// is never delivered. The World knows no epochs, only sessions: in a closed loop a
/// message's session is its epoch and the ticks of epoch e have session e.
/// A message addressed to messages::kBroadcastId reaches every robot of Driver::Reach (all
/// other robots without a driver) as one copy each. As on a broadcast radio, the sender is
/// told nothing of who got it: the robots learn their neighbours from what they hear.
class World {
 public:
  /// Takes the team; every robot gets its start event in flight. Throws std::invalid_argument
  /// on a null agent or a repeated id.
  explicit World(std::vector<std::unique_ptr<agent::Agent>> agents);
  /// A closed loop: the driver's ticks replace the start events, and it is asked for more
  /// whenever the network falls quiet. Throws as the other constructor, or on a null driver.
  World(std::vector<std::unique_ptr<agent::Agent>> agents, std::unique_ptr<Driver> driver);
  World(const World& other);
  /// A copy of `other` that keeps this world's buffers (the channels' queues, the rows, the
  /// opening log's capacity): copying a model's initial world into the world of the previous
  /// run allocates nothing for the channels.
  World& operator=(const World& other);
  World(World&&) noexcept = default;
  World& operator=(World&&) noexcept = default;
  ~World() = default;

  /// Channels with a message in flight, ascending.
  [[nodiscard]] std::vector<ChannelKey> Enabled() const;
  /// How many channels have a message in flight (the size of Enabled()), in O(1).
  [[nodiscard]] std::size_t EnabledCount() const { return in_flight_; }
  /// Enabled()[k] without listing the channels, in O(log robots): a random schedule picks
  /// the same channel as from the list. Throws std::out_of_range when k ≥ EnabledCount().
  [[nodiscard]] ChannelKey NthEnabled(std::size_t k) const;
  /// Appends the enabled channels (ascending) to `out` after clearing it; no allocation when
  /// `out` has capacity.
  void Enabled(std::vector<ChannelKey>* out) const;
  /// Channels opened so far (a channel opens when a message enters it empty): grows by one at
  /// each opening; a copy of the world starts its log (OpenedSince) empty at the same count.
  [[nodiscard]] std::uint64_t OpenedCount() const { return opened_total_; }
  /// The channels opened since OpenedCount() was `count`, in the order opened (some may have
  /// emptied since), or nullopt when the world no longer holds them all: it keeps the last
  /// kOpenedLog (and a copy none from before it was made). For a policy that follows the
  /// channels in flight without listing them (PctPolicy).
  [[nodiscard]] std::optional<std::span<const ChannelKey>> OpenedSince(std::uint64_t count) const;
  /// How many openings OpenedSince keeps: a bound on its memory, big enough for every step of
  /// a 1 000-robot closed loop.
  static constexpr std::size_t kOpenedLog = 4096;
  /// The smallest channel with a message in flight, in O(log robots). Throws std::logic_error when
  /// nothing is in flight.
  [[nodiscard]] ChannelKey FirstEnabled() const;
  /// True when `channel` has a message in flight, or is {kTimerSource, r} for a robot r of
  /// TimerChoices (a kTimer step may be applied).
  [[nodiscard]] bool IsEnabled(const ChannelKey& channel) const;
  /// The timer channels {kTimerSource, r} of the driver's TimerChoices, ascending.
  [[nodiscard]] std::vector<ChannelKey> TimerChoices() const;
  /// Messages in flight on `channel`.
  [[nodiscard]] std::size_t Pending(const ChannelKey& channel) const;
  /// The next message of `channel`. Throws std::invalid_argument when it has none.
  [[nodiscard]] const messages::Message& Head(const ChannelKey& channel) const;
  /// The messages in flight on `channel`, oldest first (empty when none).
  [[nodiscard]] std::span<const messages::Message> InFlight(const ChannelKey& channel) const;
  /// True when nothing is in flight (parked messages are not).
  [[nodiscard]] bool Quiescent() const { return in_flight_ == 0; }
  /// Messages parked by kLate steps and not yet back in their channels.
  [[nodiscard]] std::size_t Parked() const { return parked_.size(); }
  /// How many sessions a parked message waits (default 1; FaultSpec's late=P@K sets K).
  [[nodiscard]] int late_epochs() const { return late_epochs_; }
  /// Sets late_epochs(). Throws std::invalid_argument when `epochs` < 1.
  void set_late_epochs(int epochs);

  /// Applies one step and returns its record. Throws std::invalid_argument when the channel
  /// has nothing in flight, and std::runtime_error when an agent addresses an unknown robot
  /// or sends in another robot's name.
  TraceEntry Apply(const Step& step);
  /// Apply(Step{channel, Action::kDeliver}) without its record (no payload hash), for long
  /// runs that keep no trace. Throws as Apply.
  void Deliver(const ChannelKey& channel);

  /// The agents, ascending by id; shared with copies of this world (never change one
  /// through this: mutable_agent unshares it first).
  [[nodiscard]] const std::vector<std::shared_ptr<agent::Agent>>& agents() const { return agents_; }
  /// The agent with that id. Throws std::invalid_argument when there is none.
  [[nodiscard]] const agent::Agent& agent(int id) const;
  /// The same agent, for a closed loop that hands a robot what it learns between ticks (e.g.
  /// agent::PhdAgent::AppendStep), unshared from the world's copies first. Throws
  /// std::invalid_argument when there is none.
  [[nodiscard]] agent::Agent& mutable_agent(int id);
  /// Queues a tick (a kStart from the harness) for robot `id`, as the constructor does for
  /// every robot: the start of the next round of a closed loop. Throws std::invalid_argument
  /// when there is no such robot.
  void Tick(int id);
  /// Queues `tick` (a kStart from the harness to a robot, carrying what it senses). Throws
  /// std::invalid_argument when it is not such a message or there is no such robot.
  void Tick(messages::Message tick);
  /// The driver of a closed loop, or null.
  [[nodiscard]] const Driver* driver() const { return driver_.get(); }
  /// Steps applied so far.
  [[nodiscard]] std::int64_t steps() const { return steps_; }

  /// Appends a canonical encoding of the whole state (agents and channels, not the step
  /// count): equal encodings mean equal futures.
  void AppendState(std::string* out) const;
  /// A digest of the parts of AppendState: each agent's encoding, the channels' and parked
  /// messages', the driver's, each digested apart (DigestOf) and the digests combined in that
  /// order. Equal states have equal digests; an agent's and the driver's digests are kept
  /// until they change (and shared with copies), so a step re-digests its receiver and the
  /// channels only.
  [[nodiscard]] Digest StateDigest() const;

 private:
  [[nodiscard]] std::size_t IndexOf(int id) const;
  // IndexOf without the throw: npos when there is no robot `id`.
  [[nodiscard]] std::size_t FindIndex(int id) const;
  // Apply for a kTimer step.
  TraceEntry ApplyTimer(const Step& step);
  // Queues what `sender` sent (moving the messages out of `outbox`).
  void Post(int sender, std::span<messages::Message> outbox);
  // Queues a broadcast from `sender` for each of `receivers` (ascending, checked).
  void PostBroadcast(int sender, messages::Message message, const std::vector<int>& receivers);
  void QueueStart(int id);
  // Queues a message from the harness, then takes back what its session releases.
  void QueueFromHarness(messages::Message message);
  // Puts every parked message whose release session is ≤ `session` at the tail of its channel.
  void Unpark(int session);
  void Dispatch(const messages::Message& message);
  // The agent at index k, cloned first when a copy of this world shares it; its digest is
  // dropped.
  agent::Agent& MutableAgentAt(std::size_t k);
  // Moves the agents no copy shares into spare_agents_ (before agents_ is assigned).
  void KeepSpareAgents();
  // The driver, cloned first when shared; its digest is dropped.
  Driver& MutableDriver();
  // Appends the channels' and parked messages' part of AppendState.
  void AppendMessages(std::string* out) const;
  // Asks the driver for the next ticks when nothing is in flight.
  void Refill();

  // One channel in flight: its receiver and its messages, oldest first. Channels hold a few
  // messages, so a vector (cheap to copy, which the exhaustive search does at every step)
  // beats a deque.
  struct Channel {
    std::int32_t to = 0;
    std::vector<messages::Message> queue;
  };
  // A sender's channels in flight, ascending by receiver: a flat array, searched by bisection.
  // Closing its first channel (lockstep delivers a broadcast's channels in ascending order)
  // moves the row's start instead of shifting the others down, so a broadcast to n robots
  // closes in O(n) and not O(n²). The slots before the start are dead (their queues moved
  // out); an opening in front reuses one, and they are dropped before the array would grow.
  class Row {
   public:
    using iterator = std::vector<Channel>::iterator;
    using const_iterator = std::vector<Channel>::const_iterator;
    Row() = default;
    // A copy holds the live channels only (a world's copy); World::operator= copies channel
    // by channel into spare queues instead (CopyChannels).
    Row(const Row& other) : slots_(other.begin(), other.end()) {}
    Row& operator=(const Row& other) = delete;
    Row(Row&&) noexcept = default;
    Row& operator=(Row&&) noexcept = default;
    ~Row() = default;

    [[nodiscard]] iterator begin() { return slots_.begin() + static_cast<std::ptrdiff_t>(head_); }
    [[nodiscard]] iterator end() { return slots_.end(); }
    [[nodiscard]] const_iterator begin() const { return slots_.begin() + static_cast<std::ptrdiff_t>(head_); }
    [[nodiscard]] const_iterator end() const { return slots_.end(); }
    [[nodiscard]] std::size_t size() const { return slots_.size() - head_; }
    [[nodiscard]] std::size_t capacity() const { return slots_.capacity(); }
    void reserve(std::size_t n) { slots_.reserve(n); }
    [[nodiscard]] Channel& operator[](std::size_t k) { return slots_[head_ + k]; }
    [[nodiscard]] const Channel& operator[](std::size_t k) const { return slots_[head_ + k]; }
    // The place in the row of one of its channels.
    [[nodiscard]] std::size_t PlaceOf(const Channel* channel) const { return static_cast<std::size_t>(channel - (slots_.data() + head_)); }
    // Inserts `channel` at place `at` and returns it.
    Channel& Insert(std::size_t at, Channel channel);
    // Removes the channel at place `at`.
    void Erase(std::size_t at);
    // Removes every slot (capacity kept).
    void Clear() {
      slots_.clear();
      head_ = 0;
    }

   private:
    std::vector<Channel> slots_;
    std::size_t head_ = 0;  // slots_' first live channel
  };
  // Empties rows_ and the counts (a closed loop replaces the start events).
  void ResetChannels();
  // The row of sender `from` (rows ascend by sender id, the harness's row where −1 sorts), or
  // npos for a sender that is no robot.
  [[nodiscard]] std::size_t RowOf(std::int32_t from) const;
  // The channel, or null when it has nothing in flight.
  [[nodiscard]] const Channel* Find(const ChannelKey& channel) const;
  [[nodiscard]] Channel* Find(const ChannelKey& channel);
  // The queue of `channel`, opened when it is not in flight (with a spare queue's capacity).
  std::vector<messages::Message>& QueueOf(const ChannelKey& channel);
  // Opens channel (row, to) at `at`, its place in the row; returns the new channel.
  Channel& OpenAt(std::size_t row, std::size_t at, std::int32_t to);
  // Takes an emptied channel out of flight and keeps its queue's capacity for the next one.
  void Close(std::size_t row, const Channel* channel);
  // A spare queue (empty, with capacity) or a new one.
  [[nodiscard]] std::vector<messages::Message> TakeSpare();
  // Keeps the empty `queue`'s capacity for a channel to come (moves it out).
  void KeepSpare(std::vector<messages::Message>& queue);
  // Makes rows_ a copy of other.rows_, its queues taken from the spare ones.
  void CopyChannels(const World& other);
  // Adds `delta` to the count of channels in flight of row `row` (a Fenwick tree).
  void CountRow(std::size_t row, int delta);

  std::vector<std::shared_ptr<agent::Agent>> agents_;
  // The agents this world owned alone when it was assigned another world, by index, for the
  // copy on write of the agent at that index (Agent::AssignFrom instead of a Clone): scratch,
  // never copied, not part of the state.
  std::vector<std::shared_ptr<agent::Agent>> spare_agents_;
  // Per agent, the digest of its AppendState while it has not changed (StateDigest); the
  // driver's likewise. Caches, not state: copied along with what they digest.
  mutable std::vector<std::optional<Digest>> agent_digests_;
  mutable std::optional<Digest> driver_digest_;
  std::vector<int> ids_;  // agents_' ids, ascending (looked up for every message)
  // ids_ are first_id_, first_id_ + 1, … (the usual team): IndexOf is a subtraction.
  bool dense_ids_ = false;
  // The senders of rows_, ascending: ids_ with messages::kDriverId where it sorts.
  std::vector<std::int32_t> senders_;
  std::size_t driver_row_ = 0;  // senders_' index of messages::kDriverId
  // Channels in flight by sender: a flat array indexed by robot instead of a std::map, whose
  // node per channel and tree searches were a tenth of a 1 000-robot step.
  std::vector<Row> rows_;
  // Fenwick tree over rows_' channel counts (1-based), for NthEnabled in O(log robots).
  std::vector<std::uint32_t> row_counts_;
  std::size_t fenwick_top_ = 1;  // the tree's rows: the least power of two ≥ rows_.size()
  std::size_t in_flight_ = 0;  // channels in flight
  // Where NthEnabled last found a channel (row, place in the row), for the Find of the step
  // that follows: a hint, checked before use (the row's sender and the channel's receiver
  // name the channel), so no change to rows_ needs to reset it.
  mutable std::size_t hint_row_ = 0;
  mutable std::size_t hint_at_ = 0;
  // The last openings (at most kOpenedLog; empty after a copy) and how many there were in all.
  std::vector<ChannelKey> opened_;
  std::uint64_t opened_total_ = 0;
  // Queues of channels that emptied, capacity kept, for the next channels to open: in
  // lockstep nearly every delivery empties a channel and nearly every send opens one. Never
  // copied; not part of the state.
  std::vector<std::vector<messages::Message>> spare_;
  // The receiver's outbox of the event being dispatched, reused (capacity kept) so that an
  // event allocates none: scratch, never copied, not part of the state.
  agent::Outbox outbox_;
  // A message out of flight until a harness message of session ≥ `release` is queued.
  struct ParkedMessage {
    std::int64_t release = 0;
    ChannelKey channel;
    messages::Message message;
  };
  std::vector<ParkedMessage> parked_;  // in the order parked
  int late_epochs_ = 1;
  std::int64_t steps_ = 0;
  std::shared_ptr<Driver> driver_;
};

}  // namespace cuvtrack::network
