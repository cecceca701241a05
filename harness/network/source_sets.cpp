/// @file
/// Source-set DPOR (Abdulla, Aronis, Jonsson, Sagonas, POPL 2014 / JACM 2017, Algorithm 1)
/// with sleep sets over the virtual network, and its sound combination with state matching.
///
/// Model. A "process" is a channel: its events are the deliveries of its messages, in FIFO
/// order; a timer step {kTimerSource, r} is an event of its own, scheduled wherever it is
/// enabled (DPOR assumes an enabled event stays enabled until it runs; a timer does not). Two events are dependent iff
/// they act on the same robot, or one is a timer step (a timer's enabledness reads the epoch,
/// the robot and a budget shared by every timer). Happens-before (hb) is the transitive closure
/// of: dependent events in path order, send -> receive (a message is sent by the step that
/// delivered to its sender), and the quiescence sync point: the step that empties the network
/// makes the driver hand out the next epoch's ticks (Driver::OnQuiet), so every step before it
/// happens before every step after it. A race is a pair of dependent events e < e' not ordered
/// by hb except through their own dependency, with e' not caused by e (not sent by e; a timer
/// e' enabled before e). Each race adds to the node before e one initial of v = notdep(e).e'
/// unless one is scheduled there already: the node's backtrack set becomes a source set.
///
/// State matching at epoch boundaries (Reduction::kSourceSetsEpochCache). DPOR with naive state
/// matching is unsound: a pruned subtree would have added backtrack points to the path above
/// it. Here states are matched only right after a sync step, and that is sound: (1) no race
/// crosses a sync step (every later step happens after every earlier one), so the subtree
/// below a boundary never adds backtrack points above it; (2) the sleep set at a boundary is
/// empty (the sync step was the only message in flight, and a timer wakes everything), checked
/// below; (3) so the subtree below a boundary state is a function of that state alone, and a
/// second visit would explore exactly what the first did.
///
/// State matching everywhere (Reduction::kSourceSetsStateCache), after Yang, Chen,
/// Gopalakrishnan and Kirby, "Efficient stateful dynamic partial order reduction" (SPIN 2008):
/// every state keeps the summary of its explored subtree (the channels, timers included, of
/// every step below it up to the next epoch boundary) and the sleep set it was explored with. A
/// state met again with a sleep set that includes the stored one is not explored again; instead
/// the races its subtree could have with the path that reached it now are added
/// conservatively (ReplaySummary). Why that suffices: the subtree's exploration is a function of
/// the state and its sleep set (races inside it are reversed inside it), so what the second
/// visit would have added is only the backtrack points for races between a step of the path
/// and a step below. A step e' below on robot X races at most with the path's last step on X
/// (or last timer), e_last: every earlier one happens before e_last. Its reversal needs at the
/// node before e_last an initial of v = notdep(e_last).e'; when notdep is not empty its
/// initials are initials of v, whatever e' is; when it is empty, v lies below the match and
/// starts with e' or with steps below that do not depend on e_last, each the head of a channel
/// of the summary in flight before e_last: all of those are scheduled. The summary
/// over-approximates e' (every channel below, not only the first step on X), which only adds
/// exploration.
///
/// Commuting deliveries (Reduction::kCommutingSourceSets, kCommutingSourceSetsStateCache). Two
/// deliveries to one robot from different senders are independent too when the robot's agent
/// says they commute (agent::Agent::Commutes). Its contract makes that a valid independence:
/// either order reaches the same state, neither disables the other (channels stay in flight),
/// and each sends the same messages whichever comes first, so every message keeps its sender
/// and send -> receive stays an order of the trace. The rule is a function of the two messages,
/// so a past step's dependence is decided from its node's head message. What changes: a step's
/// direct predecessors are every earlier dependent step of its segment (steps at one robot are
/// no longer totally ordered), and the summary replay cannot take the path's last step on X as
/// the only racing one: it takes every step on X (and timer) since X's barrier, the last step
/// whose message commutes with nothing (Agent::MayCommute) or the last timer, before which every
/// step happens before the barrier, on which a step below on X depends.

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "harness/network/search_support.h"

namespace cuvtrack::network::detail {
namespace {

bool Has(const std::vector<ChannelKey>& sorted, const ChannelKey& key) { return std::binary_search(sorted.begin(), sorted.end(), key); }

void Add(std::vector<ChannelKey>* sorted, const ChannelKey& key) {
  const auto it = std::lower_bound(sorted->begin(), sorted->end(), key);
  if (it == sorted->end() || *it != key) sorted->insert(it, key);
}

bool IsTimer(const ChannelKey& c) { return c.from == kTimerSource; }

// A set of depths of the current path (bit k: the step at depth k).
class DepthSet {
 public:
  void Set(std::size_t k) {
    if (k / 64 >= words_.size()) words_.resize(k / 64 + 1, 0);
    words_[k / 64] |= std::uint64_t{1} << (k % 64);
  }
  [[nodiscard]] bool Has(std::size_t k) const { return k / 64 < words_.size() && ((words_[k / 64] >> (k % 64)) & 1U) != 0; }
  void Join(const DepthSet& other) {
    if (other.words_.size() > words_.size()) words_.resize(other.words_.size(), 0);
    for (std::size_t w = 0; w < other.words_.size(); ++w) words_[w] |= other.words_[w];
  }

 private:
  std::vector<std::uint64_t> words_;
};

// One step of the current path, with what happens-before needs.
struct Event {
  ChannelKey channel;
  std::optional<std::size_t> sender;  // depth of the step that sent the delivered message
  DepthSet before;                    // steps of its epoch segment that happen before it
};

bool Dependent(const ChannelKey& a, const ChannelKey& b) { return IsTimer(a) || IsTimer(b) || a.to == b.to; }

// Per channel in flight, the depths of the steps that sent its messages, in FIFO order
// (nullopt: in flight before the search's first step).
using Senders = std::map<ChannelKey, std::vector<std::optional<std::size_t>>>;

// The state before the step at depth `nodes_` index.
struct Node {
  World world;
  std::vector<ChannelKey> enabled;    // sorted: the channels in flight and the timer choices
  std::vector<ChannelKey> backtrack;  // sorted: every step scheduled here, explored or not
  std::vector<ChannelKey> sleep;      // sorted
  Senders senders;
  std::size_t segment = 0;  // depth of the first step of this node's epoch segment
  Step via;
  std::uint64_t trace_hash = kEmptyPathHash;
  std::vector<ChannelKey> summary;  // sorted: the channels of the steps explored below, this segment
  std::optional<StateKey> key;      // its entry in the state cache (kSourceSetsStateCache)
};

// A state explored (or being explored) by kSourceSetsStateCache.
struct Visited {
  std::vector<ChannelKey> sleep;    // the sleep set it was explored with (intersected over visits)
  std::vector<ChannelKey> summary;  // Node::summary, once complete
  bool complete = false;            // its subtree is explored (a state on the path is not)
};

void Unite(std::vector<ChannelKey>* sorted, const std::vector<ChannelKey>& other) {
  std::vector<ChannelKey> both;
  std::set_union(sorted->begin(), sorted->end(), other.begin(), other.end(), std::back_inserter(both));
  *sorted = std::move(both);
}

bool IsSubset(const std::vector<ChannelKey>& a, const std::vector<ChannelKey>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

class SourceSetSearch {
 public:
  SourceSetSearch(const Model& model, const ExploreOptions& options, ExploreResult* result)
      : model_(model), options_(options), ledger_(model, options, result),
        commute_(options.reduction == Reduction::kCommutingSourceSets || options.reduction == Reduction::kCommutingSourceSetsStateCache),
        match_all_(options.reduction == Reduction::kSourceSetsStateCache || options.reduction == Reduction::kCommutingSourceSetsStateCache),
        match_boundaries_(options.reduction != Reduction::kSourceSets && options.reduction != Reduction::kCommutingSourceSets) {}

  void Run() {
    Node root{.world = model_.initial, .enabled = {}, .backtrack = {}, .sleep = {}, .senders = {}, .segment = 0, .via = {},
              .trace_hash = kEmptyPathHash, .summary = {}, .key = std::nullopt};
    for (const ChannelKey& c : root.world.Enabled()) root.senders[c].assign(root.world.Pending(c), std::nullopt);
    Push(std::move(root));
    bool budget_hit = false;
    while (!nodes_.empty()) {
      if (ledger_.BudgetSpent()) {
        budget_hit = true;
        break;
      }
      const std::optional<ChannelKey> next = NextStep(nodes_.back());
      if (next) {
        Take(*next);
      } else {
        Pop();
      }
    }
    ledger_.Finish(!budget_hit, boundaries_.size() + visited_.size());
  }

 private:
  static std::optional<ChannelKey> NextStep(const Node& node) {
    for (const ChannelKey& c : node.backtrack) {
      if (!Has(node.sleep, c)) return c;
    }
    return std::nullopt;
  }

  // The top node's subtree is explored: its summary is stored and joins its parent's, unless a
  // boundary lies between them (no race crosses one).
  void Pop() {
    Node& done = nodes_.back();
    if (done.key) {
      Visited& v = visited_.at(*done.key);
      v.summary = done.summary;
      v.complete = true;
    }
    if (nodes_.size() >= 2 && nodes_[nodes_.size() - 2].segment == done.segment) Unite(&nodes_[nodes_.size() - 2].summary, done.summary);
    nodes_.pop_back();
  }

  // Executes `t` from the top node: races first (they need the path as it is), then the child.
  void Take(const ChannelKey& t) {
    const std::size_t depth = nodes_.size() - 1;
    events_.resize(depth);
    Event event = MakeEvent(nodes_.back(), t, depth);
    DetectRaces(event, nodes_.back().world, depth, nodes_.back().segment);
    Node& top = nodes_.back();
    const bool timer = IsTimer(t);
    Node child{.world = top.world, .enabled = {}, .backtrack = {}, .sleep = {}, .senders = {}, .segment = top.segment,
               .via = Step{t, timer ? Action::kTimer : Action::kDeliver}, .trace_hash = 0, .summary = {}, .key = std::nullopt};
    child.trace_hash = ExtendHash(top.trace_hash, child.world.Apply(child.via));
    ledger_.CountStep(timer);
    bool sync = false;
    child.senders = NextSenders(top.senders, child.world, t, depth, &sync);
    if (!timer) {  // a timer commutes with nothing: nothing sleeps after it
      for (const ChannelKey& u : top.sleep) {
        if (!DependentAt(top.world, u, top.world, t)) child.sleep.push_back(u);
      }
    }
    Add(&top.sleep, t);
    Add(&top.summary, t);
    events_.push_back(std::move(event));
    if (sync) {
      if (!child.sleep.empty()) throw std::logic_error("source sets: a step slept across an epoch boundary");
      child.segment = depth + 1;
      if (match_boundaries_ && !boundaries_.insert(KeyOf(child.world)).second) {
        ledger_.CountMerged();
        return;
      }
    } else if (match_all_ && Matched(&child, depth + 1)) {
      ledger_.CountMerged();
      return;
    }
    Push(std::move(child));
  }

  // kSourceSetsStateCache: true when `child` (at `depth`) was explored with a sleep set it
  // includes; then its summary's races with the path are added. Else it gets its cache entry.
  bool Matched(Node* child, std::size_t depth) {
    const StateKey key = KeyOf(child->world);
    const auto [it, inserted] = visited_.try_emplace(key, Visited{.sleep = child->sleep, .summary = {}, .complete = false});
    Visited& v = it->second;
    if (!inserted && v.complete && IsSubset(v.sleep, child->sleep)) {
      Unite(&nodes_.back().summary, v.summary);
      ReplaySummary(v.summary, depth);
      return true;
    }
    if (!inserted) {  // explored again, with less asleep
      std::vector<ChannelKey> both;
      std::set_intersection(v.sleep.begin(), v.sleep.end(), child->sleep.begin(), child->sleep.end(), std::back_inserter(both));
      v.sleep = std::move(both);
    }
    if (child->world.Quiescent()) v.complete = true;  // a final state: nothing below it
    child->key = key;
    return false;
  }

  // The races a matched state's subtree (its summary) may have with the path's steps before
  // `depth`, scheduled conservatively (the file comment argues why).
  void ReplaySummary(const std::vector<ChannelKey>& summary, std::size_t depth) {
    if (commute_) {
      ReplaySummaryCommuting(summary, depth);
      return;
    }
    const std::size_t first = nodes_.back().segment;
    for (const ChannelKey& c : summary) {
      std::optional<std::size_t> last;  // the path's last step dependent on a step of channel c
      for (std::size_t j = depth; j-- > first && !last;) {
        if (Dependent(events_[j].channel, c)) last = j;
      }
      if (!last) continue;
      std::vector<std::size_t> notdep;
      for (std::size_t j = *last + 1; j < depth; ++j) {
        if (!events_[j].before.Has(*last)) notdep.push_back(j);
      }
      Node& node = nodes_[*last];
      if (!notdep.empty()) {
        ScheduleInitial(&node, notdep);
        continue;
      }
      // v lies below the match: its initials are e' or steps below that do not depend on
      // e_last, all heads of channels in flight at the node. Which of them v starts with is not
      // known here, so every such channel of the summary is scheduled.
      for (const ChannelKey& d : summary) {
        if ((d == c || !Dependent(d, events_[*last].channel)) && Has(node.enabled, d)) Add(&node.backtrack, d);
      }
    }
  }

  // ReplaySummary when deliveries to one robot may commute. A step e' below on robot X (of
  // unknown message) may then race with any path step on X, or timer, from X's barrier on:
  // the segment's last timer or step on X whose message commutes with none (MayCommute); each
  // earlier one happens before the barrier, which e' depends on. For each such step e_j the
  // reversal is scheduled as in ReplaySummary, where the initials of a v below the match are
  // any channel of the summary (e' itself, or a step that may commute with e_j). A timer of the
  // summary is handled as there: it races with the path's last step only.
  void ReplaySummaryCommuting(const std::vector<ChannelKey>& summary, std::size_t depth) {
    const std::size_t first = nodes_.back().segment;
    if (depth == first) return;
    DepthSet candidates;
    bool any = false;
    for (const ChannelKey& c : summary) {
      if (IsTimer(c)) {
        candidates.Set(depth - 1);
        any = true;
        continue;
      }
      for (std::size_t j = depth; j-- > first;) {
        const ChannelKey& e = events_[j].channel;
        if (!IsTimer(e) && e.to != c.to) continue;
        candidates.Set(j);
        any = true;
        if (IsTimer(e) || !nodes_[j].world.agent(e.to).MayCommute(nodes_[j].world.Head(e))) break;  // the barrier
      }
    }
    if (!any) return;
    for (std::size_t i = first; i < depth; ++i) {
      if (!candidates.Has(i)) continue;
      std::vector<std::size_t> notdep;
      for (std::size_t j = i + 1; j < depth; ++j) {
        if (!events_[j].before.Has(i)) notdep.push_back(j);
      }
      Node& node = nodes_[i];
      if (!notdep.empty()) {
        ScheduleInitial(&node, notdep);
        continue;
      }
      for (const ChannelKey& d : summary) {
        if (Has(node.enabled, d) && (!IsTimer(d) || i == depth - 1)) Add(&node.backtrack, d);
      }
    }
  }

  // Schedules at `node` an initial of the path's steps at `depths` unless one is scheduled.
  void ScheduleInitial(Node* node, const std::vector<std::size_t>& depths) {
    std::optional<ChannelKey> pick;
    for (std::size_t k = 0; k < depths.size(); ++k) {
      const Event& e = events_[depths[k]];
      const bool initial = std::none_of(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(k), [&e](std::size_t d) { return e.before.Has(d); });
      if (!initial) continue;
      if (Has(node->backtrack, e.channel)) return;
      if (!Has(node->enabled, e.channel)) throw std::logic_error("source sets: an initial of a reversal is not enabled where it is scheduled");
      if (!pick || (Has(node->sleep, *pick) && !Has(node->sleep, e.channel))) pick = e.channel;
    }
    if (pick) Add(&node->backtrack, *pick);
  }

  // Records that the step at depth `j` happens before `event`.
  void Precede(Event* event, std::size_t j) const {
    event->before.Join(events_[j].before);
    event->before.Set(j);
  }

  // Whether step `a` in `wa` and step `b` in `wb` (each a channel in flight there, or a timer)
  // are dependent: Dependent, except that under commute_ two deliveries to one robot from
  // different senders are not when its agent's rule says they commute.
  bool DependentAt(const World& wa, const ChannelKey& a, const World& wb, const ChannelKey& b) const {
    if (!Dependent(a, b)) return false;
    if (!commute_ || IsTimer(a) || IsTimer(b) || a.from == b.from) return true;
    return !wa.agent(a.to).Commutes(wa.Head(a), wb.Head(b));
  }

  // `t`'s event at `depth`: whom it acts on, who sent its message, and what happens before it.
  Event MakeEvent(const Node& node, const ChannelKey& t, std::size_t depth) const {
    Event event{.channel = t, .sender = std::nullopt, .before = {}};
    const std::size_t first = node.segment;
    if (IsTimer(t)) {
      for (std::size_t j = first; j < depth; ++j) event.before.Set(j);
      return event;
    }
    if (const auto it = node.senders.find(t); it != node.senders.end() && !it->second.empty()) event.sender = it->second.front();
    if (commute_) {  // every earlier dependent step of the segment is a direct predecessor
      for (std::size_t j = first; j < depth; ++j) {
        if (DependentAt(nodes_[j].world, events_[j].channel, node.world, t)) Precede(&event, j);
      }
      if (event.sender && *event.sender >= first) Precede(&event, *event.sender);
      return event;
    }
    // The direct predecessors: the segment's last step at the same robot and its last timer
    // (each happens after every earlier step dependent on it), and the sender.
    std::optional<std::size_t> same;
    std::optional<std::size_t> timer;
    for (std::size_t j = depth; j-- > first && !(same && timer);) {
      if (!same && events_[j].channel.to == t.to) same = j;
      if (!timer && IsTimer(events_[j].channel)) timer = j;
    }
    for (const std::optional<std::size_t>& d : {same, timer, event.sender}) {
      if (!d || *d < first) continue;
      event.before.Join(events_[*d].before);
      event.before.Set(*d);
    }
    return event;
  }

  // Every race of `event` (at `depth`, taken in `world`) with an earlier step of its segment
  // `first`..depth-1.
  void DetectRaces(const Event& event, const World& world, std::size_t depth, std::size_t first) {
    std::vector<std::size_t> dependent;
    DepthSet through;  // steps that happen before `event` through another step
    for (std::size_t j = first; j < depth; ++j) {
      if (!DependentAt(nodes_[j].world, events_[j].channel, world, event.channel)) continue;
      dependent.push_back(j);
      through.Join(events_[j].before);
    }
    if (event.sender && *event.sender >= first) {
      through.Join(events_[*event.sender].before);
      through.Set(*event.sender);  // sent by it: caused, not a race
    }
    for (const std::size_t j : dependent) {
      if (!through.Has(j)) Reverse(j, event, depth);
    }
  }

  // The race of the step at depth `i` with `event`: schedules at node i an initial of
  // v = notdep(e_i).event unless one is scheduled there already.
  void Reverse(std::size_t i, const Event& event, std::size_t depth) {
    std::vector<std::size_t> v;  // depths of v's steps on the path (`event` at `depth`)
    for (std::size_t j = i + 1; j < depth; ++j) {
      if (!events_[j].before.Has(i)) v.push_back(j);
    }
    v.push_back(depth);
    Node& node = nodes_[i];
    std::optional<ChannelKey> pick;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Event& e = v[k] == depth ? event : events_[v[k]];
      const bool initial = std::none_of(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), [&e](std::size_t d) { return e.before.Has(d); });
      if (!initial) continue;
      if (Has(node.backtrack, e.channel)) return;  // a source for this reversal is scheduled already
      if (!Has(node.enabled, e.channel)) {
        // Only a timer that was not yet enabled at node i (e_i enabled it): not reversible.
        if (IsTimer(e.channel)) continue;
        throw std::logic_error("source sets: an initial of a reversal is not enabled where it is scheduled");
      }
      if (!pick || (Has(node.sleep, *pick) && !Has(node.sleep, e.channel))) pick = e.channel;  // prefer one awake
    }
    if (pick) Add(&node.backtrack, *pick);
  }

  // The senders after `t` at `depth`: its message leaves, what its receiver sent joins; ticks
  // handed out on quiescence make `sync` true.
  static Senders NextSenders(const Senders& parent, const World& world, const ChannelKey& t, std::size_t depth, bool* sync) {
    Senders out = parent;
    if (!IsTimer(t)) {
      const auto it = out.find(t);
      if (it == out.end() || it->second.empty()) throw std::logic_error("source sets: a delivery without a sender record");
      it->second.erase(it->second.begin());
      if (it->second.empty()) out.erase(it);
    }
    const std::vector<ChannelKey> enabled = world.Enabled();
    for (const ChannelKey& c : enabled) {
      std::vector<std::optional<std::size_t>>& queue = out[c];
      const std::size_t pending = world.Pending(c);
      if (pending < queue.size()) throw std::logic_error("source sets: a message vanished from a channel");
      if (pending == queue.size()) continue;
      if (c.from == messages::kDriverId) {
        *sync = true;
      } else if (c.from != t.to) {
        throw std::logic_error("source sets: a robot other than the receiver sent");
      }
      queue.insert(queue.end(), pending - queue.size(), depth);
    }
    if (out.size() != enabled.size()) throw std::logic_error("source sets: a channel emptied without a delivery");
    return out;
  }

  // A new node: a complete run when it is quiescent (or at the step limit), a sleep-set-blocked
  // path when every enabled step sleeps, else scheduled with one step awake (deliveries first).
  void Push(Node node) {
    const bool limit = static_cast<std::int64_t>(nodes_.size()) >= options_.max_steps;
    if (node.world.Quiescent() || limit) {
      ledger_.CompleteRun(node.world, limit && !node.world.Quiescent(), detail::PathThrough(nodes_, node.via), node.trace_hash);
      return;
    }
    node.world.Enabled(&node.enabled);
    const std::vector<ChannelKey> timers = node.world.TimerChoices();
    node.enabled.insert(node.enabled.end(), timers.begin(), timers.end());
    std::sort(node.enabled.begin(), node.enabled.end());
    std::optional<ChannelKey> first;
    for (const ChannelKey& c : node.enabled) {
      if (Has(node.sleep, c)) continue;
      if (!first || (IsTimer(*first) && !IsTimer(c))) first = c;
    }
    if (!first) {
      ledger_.CountSleepBlocked();
      return;
    }
    node.backtrack.push_back(*first);
    // Every awake timer too: a timer is disabled by steps it is dependent on (its robot
    // finishing, quiescence, another timer spending the budget) without ever meeting them in a
    // race, so a search that waited for races to schedule it would never fire it at all.
    for (const ChannelKey& c : node.enabled) {
      if (IsTimer(c) && !Has(node.sleep, c)) Add(&node.backtrack, c);
    }
    nodes_.push_back(std::move(node));
  }

  const Model& model_;
  const ExploreOptions& options_;
  SearchLedger ledger_;
  const bool commute_;           // deliveries to one robot may commute (agent::Agent::Commutes)
  const bool match_all_;         // state matching everywhere
  const bool match_boundaries_;  // state matching at epoch boundaries
  std::vector<Node> nodes_;    // nodes_[k]: the state before the step at depth k
  std::vector<Event> events_;  // events_[k]: the step taken at nodes_[k] on the current path
  std::unordered_set<StateKey, StateKeyHash> boundaries_;  // epoch-boundary states explored
  std::unordered_map<StateKey, Visited, StateKeyHash> visited_;  // kSourceSetsStateCache
};

}  // namespace

void RunSourceSetSearch(const Model& model, const ExploreOptions& options, ExploreResult* result) {
  SourceSetSearch(model, options, result).Run();
}

}  // namespace cuvtrack::network::detail
