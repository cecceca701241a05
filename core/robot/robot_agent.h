#pragma once
/// @file
/// One robot as one deterministic reactor: everything a robot does in an epoch, from what it
/// senses to its motion command, over messages only. No central planner, clock or thread.
///
/// Inputs: a tick per epoch t (its own estimate q̂_i^t, ρ_i^t, its scan Z_i^t and, for the
/// density task, the information density's components) and messages from other robots.
/// Outputs: the messages it sends, and per epoch an EpochOutput (its cells, exchange sets,
/// target point and motion command); its particles are the tracking output.
///
/// Epoch t, robot i (every message carries session = t; later epochs' messages are buffered):
///  1. Beacon. i broadcasts kBeacon(q̂_i, ρ_i). The radio carries it to the robots within
///     r_comm of i's true position and tells i nothing of who heard it. i collects the beacons
///     it hears until its beacon timer (EncodeTimer round 0) has fired and every robot of its
///     expected set X_i^t has been heard: the robots heard at t − 1 that are in range now
///     whatever they did, min(‖q̂_j^{t−1} − q̂_i^t‖ + ρ_j^{t−1} + v_max Δt + ρ_i^t, diam E) ≤ r_comm
///     (neighbours.cpp). A missing one is a loss or a crash: i pulls it on its retransmission
///     timers, and ends the epoch degraded at the deadline.
///  2. Cells. From the beacons it heard, i computes V_i, C_i and M_i by the local discovery rule
///     (geometry::ComputeRobotCells). Knowledge is certified (EpochOutput::certified) when every
///     robot that can shape the cells must have been heard: a robot whose estimate lies within
///     the discovery radius 2R of q̂_i lies within 2R + ρ_i + ρ̄ of i in truth (errors are
///     truncated at ρ), ρ̄ the team's bound on ρ, so it is in range when 2R + ρ_i + ρ̄ ≤ r_comm;
///     from epoch 1 on the bound grows by 2(ρ̄ + v_max Δt), so that such a robot, if heard at
///     t − 1, was expected (both capped by diam E, which bounds every distance). The proof, and the link assumption it needs (no beacon lost in the
///     first epoch its sender is in range and unheard before), are in docs/design.md §5.
///     Otherwise the cell may be too large, and its CAR unsafe. A cell that arrives from a
///     robot it did not hear withdraws the certificate. i broadcasts its owned cell (C_i, or
///     V_i for the baseline) and waits for the cells of the robots it heard.
///  3. Exchange sets (tracking only, t ≥ 1), by the exact FindExgSet walk over the overlap graph
///     of the owned cells (agent::CellsOverlap), as a sub-protocol: the suppliers
///     E_i(C̃_i^t) over the cells of epoch t−1 (graph 0), and the scan holders E_i(F_i) over
///     the cells of epoch t (graph 1). The inverse lists follow from what i was told: customer k
///     when C̃_k^t meets C_i^{t−1}, scan s when F_s meets C_i^t, from the cells and beacons heard.
///  4. The fixed distributed PHD filter (agent::PhdAgent) on a step plan i assembled itself.
///  5. Control: the target (control::ChooseTarget: goal, the PHD centroid of its particles or
///     the density centroid of its cell) and control::DecideMotion.
///
/// Faults (docs/faults.md). There is no clock. A stalled epoch first gets
/// retransmission timers (EncodeTimer, retransmission.cpp): on each the robot pulls what it
/// waits for from each peer (kPull) and resends what prompts it; pulls are answered from the
/// log of the epoch's sent messages. An epoch still unfinished at its deadline
/// (EncodeDeadline, or the next tick) ends degraded (EpochOutput::degraded: the
/// stage, the silent peers, the ledger of what it lost); the robot holds still, abandons its
/// walks and finishes its PHD step with what it has (agent::PhdAgent::Degrade), so one lost
/// message blocks nobody beyond that epoch. Exact repeats of a message are dropped. With
/// RobotConfig::stale_beacon_epochs a silent robot still bounds the motion, its last beacon
/// grown; and a beacon whose sender's last epoch was unclean makes its neighbours re-gather
/// (agent::PhdStepPlan::regather), so the copies of every particle agree again.
///
/// Walk messages: kExgVisit / kExgReturn with ids = (origin, graph, |found|, found set…,
/// robots visited that did not join…); a robot visits none of the latter again
/// (agent::WalkGeometry::skip_checked), so each robot is visited at most once a walk. A visit
/// carries S in a compact form every robot expands the same way, bit for bit: graph 0 the
/// origin's owned cell C_o^t in `region` (S = agent::ExpandedCell of it), graph 1 the origin's
/// q̂_o^t in `values` (S = agent::FieldOfViewPolygon around it). A robot keeps that form in its
/// walk frames and settles S ∩ C_i ≠ ∅ by cheap bounds where they decide it
/// (agent::ExpandedCellMeetsIfClear, agent::FieldOfViewMeetsIfClear), building S only where
/// they do not; its state encodes the compact form (S is a function of it).

#include <compare>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "core/agent/agent.h"
#include "core/agent/exchange_walk.h"
#include "core/agent/phd_agent.h"
#include "core/robot/epoch_output.h"
#include "core/agent/internal/shared_part.h"
#include "core/robot/internal/id_map.h"
#include "core/robot/robot_config.h"
#include "core/robot/tick.h"

namespace cuvtrack::robot {

/// One robot; see the file comment.
class RobotAgent final : public agent::Agent {
 public:
  /// Throws std::invalid_argument for a missing environment, bad parameters or a negative id.
  explicit RobotAgent(RobotConfig config);

  [[nodiscard]] int id() const override { return config_.id; }
  /// A start without a payload: ignored (a robot needs to know where it is; a deadline comes
  /// through OnTick).
  [[nodiscard]] agent::Outbox OnStart() override { return {}; }
  /// Starts epoch tick.session. Throws std::invalid_argument for a malformed payload or an
  /// estimate outside E (the caller's localization is broken). A tick for an epoch not after
  /// the current one, or while the current one is unfinished, is ignored and counted. A tick
  /// that skips epochs (the robot was paused or restarted: epochs come from the clock) rejoins
  /// the team there; a tracking robot then starts its filter again on its new cell (rejoins()). With RobotConfig::degrade_on_deadline the next tick
  /// first ends an unfinished epoch degraded (the tick is the only timeout). A deadline (EncodeDeadline) of the current, unfinished
  /// epoch ends it degraded (RobotConfig::degrade_on_deadline); any other deadline is ignored
  /// and counted.
  [[nodiscard]] agent::Outbox OnTick(const messages::Message& tick) override;
  [[nodiscard]] agent::Outbox OnMessage(const messages::Message& message) override;
  void OnMessageInto(const messages::Message& message, agent::Outbox* out) override;
  [[nodiscard]] std::vector<agent::Wait> waiting_for() const override;
  [[nodiscard]] bool finished() const override;
  /// The commutation rule (commutation.cpp), without retransmission only: a table of kind
  /// pairs of one epoch (beacons; a beacon and the tick; requests with requests, scans and
  /// partials; a scan and a partial; a walk's return with the PHD step's replies, scans and
  /// partials), each pair from different senders.
  [[nodiscard]] bool Commutes(const messages::Message& a, const messages::Message& b) const override;
  [[nodiscard]] bool MayCommute(const messages::Message& a) const override;
  /// The persistent-set rule (commutation.cpp), without retransmission only: a beacon or the
  /// tick of epoch e while this robot has not had its beacon timer of e, and everything in
  /// flight to it is a beacon or tick of e (the beacon round, before any robot's timer).
  [[nodiscard]] bool CommutesWithEveryPriorDelivery(const messages::Message& m,
                                                    std::span<const messages::Message* const> in_flight) const override;
  [[nodiscard]] std::unique_ptr<agent::Agent> Clone() const override { return std::make_unique<RobotAgent>(*this); }
  void AppendState(std::string* out) const override;

  /// What it was configured with.
  [[nodiscard]] const RobotConfig& config() const { return config_; }
  /// The epoch being worked on (−1 before the first tick).
  [[nodiscard]] int epoch() const { return epoch_; }
  /// True when the current epoch produced its output.
  [[nodiscard]] bool epoch_done() const { return stage_ == Stage::kDone; }
  /// True while the current epoch still collects beacons (its beacon timer may end it).
  [[nodiscard]] bool collecting_beacons() const { return stage_ == Stage::kBeacons; }
  /// How many robots' beacons of the current epoch it heard (0 before the first tick).
  [[nodiscard]] std::size_t beacons_heard() const { return epoch_ >= 0 ? knowledge_.at(epoch_)->beacons.size() : 0; }
  /// Outputs of completed epochs (all of them with record_history, else the last).
  [[nodiscard]] const std::vector<EpochOutput>& outputs() const { return *outputs_; }
  /// The last completed epoch's output. Throws std::logic_error before the first.
  [[nodiscard]] const EpochOutput& last_output() const;
  /// The PHD agent (tracking, after epoch 0's cells); null otherwise.
  [[nodiscard]] const agent::PhdAgent* phd() const { return phd_ ? &*phd_ : nullptr; }
  /// Target estimates extracted from this robot's own particles (phd::ExtractTargetPositions
  /// on the PHD that is zero outside its cell); empty when not tracking.
  [[nodiscard]] std::vector<geometry::Vec2> EstimatedTargets() const;
  /// What it sent so far.
  [[nodiscard]] const RobotTraffic& traffic() const { return traffic_; }
  /// Ticks ignored (stale, or arriving while the epoch was unfinished).
  [[nodiscard]] std::int64_t ignored_ticks() const { return ignored_ticks_; }
  /// Ticks that skipped epochs and restarted the filter.
  [[nodiscard]] std::int64_t rejoins() const { return rejoins_; }
  /// Messages dropped as malformed or out of place (a robot never trusts its peers' bytes).
  [[nodiscard]] std::int64_t rejected_messages() const { return rejected_messages_; }
  /// Epochs that ended degraded.
  [[nodiscard]] std::int64_t degraded_epochs() const { return degraded_epochs_; }
  /// Exact repeats of a message already received (link-layer duplicates): ignored.
  [[nodiscard]] std::int64_t duplicate_messages() const { return duplicate_messages_; }
  /// Messages of an epoch already over (late through a delay or duplicate): ignored.
  [[nodiscard]] std::int64_t stale_messages() const { return stale_messages_; }
  /// Scans received from robots whose field of view this robot's geometry says misses its
  /// cell (possible only with uncertified knowledge): answered with empty partial sums.
  [[nodiscard]] std::int64_t unexpected_scans() const { return unexpected_scans_; }
  /// Retransmission timer rounds it acted on (RobotConfig::retransmit).
  [[nodiscard]] std::int64_t timer_rounds() const { return timer_rounds_; }
  /// Pulls it sent: one per peer it waited for, per timer round.
  [[nodiscard]] std::int64_t pulls_sent() const { return pulls_sent_; }
  /// Messages it sent again: prompts on its timers and answers to pulls (counted in traffic()).
  [[nodiscard]] std::int64_t resent_messages() const { return resent_messages_; }
  /// Messages in this epoch's retransmission log: what a pull may ask for. Bounded by the
  /// epoch's protocol traffic, never by its timer rounds (pulls are not logged: no pull
  /// names a pull, so a logged pull would only be memory that grows with every round).
  [[nodiscard]] std::size_t logged_messages() const { return sent_.size(); }
  /// Beacons of the current epoch that arrived after its collection closed: not used.
  [[nodiscard]] std::int64_t late_beacons() const { return late_beacons_; }

 private:
  enum class Stage : std::uint8_t { kWaitTick = 0, kBeacons = 1, kCells = 2, kWalks = 3, kPhd = 4, kDone = 5 };

  // What the robot learnt about one epoch.
  struct Knowledge {
    // Beacon collection (ExpectedPeers): the robots certain to be in radio range, which it
    // waits for, and whether its beacon timer fired. Collection is closed once the stage is
    // past kBeacons.
    std::vector<std::int32_t> expected;
    bool beacon_timer = false;
    internal::IdMap<geometry::RobotEstimate> beacons;  // heard, by id
    internal::IdMap<geometry::Polygon> cells;          // announced owned cells, by id
    geometry::RobotEstimate self;
    std::optional<EpochOutput> output;                     // filled as the epoch goes
    bool graph_ready = false;                              // overlap neighbours known
    // Robots of `expected` whose beacon arrived, and of output->heard whose cell arrived
    // (kept so that a stage check is O(1)).
    std::size_t expected_beacons = 0;
    std::size_t heard_cells = 0;
    // Under faults: robots whose beacon said their last epoch was unclean, and whether this
    // epoch is (degraded, booked losses, or a robot heard again after a silence).
    std::vector<std::int32_t> unclean_peers;
    bool unclean = false;
    // A message came from a robot in range that it did not hear (MissedBeaconOf): it holds.
    bool missed_peer = false;
  };

  using WalkRegions = internal::IdMap<std::pair<geometry::Polygon, std::vector<double>>, std::int64_t>;
  // The state bytes of one epoch's knowledge and of the walk regions (state.cpp).
  static void AppendKnowledge(const Knowledge& k, std::string* out);
  static void AppendWalkRegions(const WalkRegions& regions, std::string* out);

  [[nodiscard]] bool tracking() const { return config_.phd != nullptr; }
  // True while epoch `epoch`'s beacon round is open here: in epoch `epoch` before its beacon
  // timer, or finished with epoch − 1 (the tick not yet delivered).
  [[nodiscard]] bool BeforeBeaconTimer(int epoch) const;
  [[nodiscard]] std::int64_t WalkKey(int epoch, std::int32_t origin, int graph) const;
  // Counts a message in traffic_, logs it (LogSent) and puts it in the outbox.
  void Send(agent::Outbox* out, messages::Message message);
  // Counts and sends without logging: what Send and Resend share.
  void Transmit(agent::Outbox* out, messages::Message message);
  // Hands a message to the PHD agent, which appends to `out`; counts and logs what it appended
  // (as Send does).
  void HandToPhd(const messages::Message& message, agent::Outbox* out);
  void SendAll(agent::Outbox* out, agent::Outbox messages);
  // Handles one message; returns false when it must wait for a later stage (then deferred).
  bool Handle(const messages::Message& message, agent::Outbox* out);
  bool HandleWalk(const messages::Message& message, agent::Outbox* out);
  // Sends the walk step whose message ids are `ids` (origin, graph, a slot for |found|, then
  // the step's found and checked), nothing when there is no step.
  void SendWalk(int epoch, std::int32_t origin, int graph, std::optional<agent::WalkStep> step, std::vector<std::int32_t> ids,
                agent::Outbox* out);
  // The walk's answer to a well-formed visit of a robot with cells `o`, its ids appended to `ids`.
  [[nodiscard]] agent::WalkStep VisitWalk(const messages::Message& visit, const EpochOutput& o, std::span<const std::int32_t> found,
                                          std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids);
  // agent::ExpandedCell of robot `origin`'s cell of `epoch`, computed once: the walk visits
  // and the customer test both need it when the bounds do not settle it.
  const geometry::Polygon& ExpandedCellOf(int epoch, std::int32_t origin, const geometry::Polygon& cell) const;
  // agent::RegionMeetsCell(ExpandedCell(cell), mine), by the bounds of
  // agent::ExpandedCellMeetsIfClear where they settle it (most visits and customers), else
  // on ExpandedCellOf.
  [[nodiscard]] bool ExpandedCellMeets(int epoch, std::int32_t origin, const geometry::Polygon& cell, const geometry::Polygon& mine) const;
  // agent::RegionMeetsCell(FieldOfViewPolygon(position), mine), by the bounds of
  // agent::FieldOfViewMeetsIfClear where they settle it.
  [[nodiscard]] bool FieldOfViewMeets(const geometry::Vec2& position, const geometry::Polygon& mine) const;
  // walk_regions_ holds (cell, position) for walk `key`, bit for bit.
  [[nodiscard]] bool WalkRegionIs(std::int64_t key, const geometry::Polygon& cell, std::span<const double> position) const;
  // Keeps the answer `meets` of walk `key`'s test of `region` (cell, or position as values)
  // against `mine`, the owned cell of `cells_epoch`, when walk_regions_ holds that region.
  void KeepVisitAnswer(int cells_epoch, std::int64_t key, const geometry::Polygon& mine, const geometry::Polygon& cell,
                       std::span<const double> position, bool meets);
  // The kept answer of walk `key` against `mine` of `cells_epoch` when walk_regions_ holds
  // `cell` (graph 0) or `position` (graph 1) for it, nullopt otherwise.
  [[nodiscard]] std::optional<bool> VisitAnswerOf(int cells_epoch, std::int64_t key, const geometry::Polygon& mine, const geometry::Polygon& cell,
                                                  std::span<const double> position) const;
  void Advance(agent::Outbox* out);
  // X_i^t: the robots heard at t − 1 that are in radio range at t whatever they did (file
  // comment, step 1), ascending.
  [[nodiscard]] std::vector<std::int32_t> ExpectedPeers() const;
  // Books the discovery that a robot in range went unheard this epoch (neighbours.cpp).
  void MissedBeaconOf(Knowledge& k);
  // The beacon timer of `epoch` (EncodeTimer round 0, neighbours.cpp).
  [[nodiscard]] agent::Outbox OnBeaconTimer(int epoch);
  void Redispatch(agent::Outbox* out);
  // Keeps a message for a later stage. Beacons are kept sorted by (epoch, sender) within the
  // run of beacons at the end: handling beacons sends nothing and touches only beacon
  // knowledge, so their order changes nothing but the state's encoding, which it makes
  // independent of the order they arrived in (Commutes).
  void Defer(const messages::Message& message);
  [[nodiscard]] agent::Outbox OnDeadline(int epoch);
  // Retransmission timer round `round` of `epoch` (retransmission.cpp).
  [[nodiscard]] agent::Outbox OnTimer(int epoch, double round);
  // Resends from the log what `pull` asks for.
  void AnswerPull(const messages::Message& pull, agent::Outbox* out);
  // Keeps a message of this epoch for later pulls (RobotConfig::retransmit).
  void LogSent(const messages::Message& message);
  // Sends a logged message again, to `to`.
  void Resend(agent::Outbox* out, const messages::Message& logged, std::int32_t to);
  // True when epoch_ − 1 degraded, booked a loss, or heard a robot again after a silence.
  [[nodiscard]] bool LastEpochUnclean() const;
  void Degrade(agent::Outbox* out);
  // The PHD step of a degraded epoch without exchanges: predict the own particles and apply the
  // own scan to them alone.
  // Returns true when it applied its own scan (normalized over its own particles only).
  bool RunHeldStep(agent::Outbox* out);
  // The cells of this epoch's lower-id overlap neighbours: where i is not the designated
  // holder of a particle.
  [[nodiscard]] std::vector<geometry::Polygon> LowerOverlapCells() const;
  // The part of this epoch's step plan that needs no exchange: owned cell, lower-id overlap
  // cells, own scan.
  [[nodiscard]] agent::PhdStepPlan LocalStepPlan() const;
  // Customers: the heard robots k whose expanded cell C̃_k^t meets C_i^{t−1}.
  [[nodiscard]] std::vector<std::int32_t> CustomersOfOldCell() const;
  // Scans to apply: the sensors s (i and the heard) whose field of view F_s meets C_i^t.
  [[nodiscard]] std::vector<std::int32_t> ScansOnOwnCell() const;
  // Creates the PHD agent on this epoch's owned cell (its first step is the next epoch's).
  void StartPhd(agent::Outbox* out);
  // The cells of this robot among `beacons` (the baseline with ρ = 0 and no CAR).
  [[nodiscard]] geometry::RobotCells CellsOf(const internal::IdMap<geometry::RobotEstimate>& beacons,
                                             std::vector<std::int32_t>* rejected) const;
  void ComputeCells(agent::Outbox* out);
  // The robots whose beacon of this epoch arrived, ascending.
  [[nodiscard]] std::vector<std::int32_t> HeardBeacons() const;
  // The epoch's cells from the beacons of `heard` (which all arrived).
  void BuildOutput(std::vector<std::int32_t> heard);
  // Some stale robot can shape its knowledge (its grown ball within needed + ρ_i of q̂_i).
  [[nodiscard]] bool StaleShapes(const std::vector<geometry::RobotEstimate>& stale_balls, double needed) const;
  void LearnGraph();
  // The CAR without what lies within R + ρ_i of a gone robot's obstacle (cells.cpp).
  [[nodiscard]] std::optional<geometry::Polygon> ClearOfObstacles(const geometry::Polygon& car,
                                                                  const std::vector<geometry::RobotEstimate>& silent_balls,
                                                                  const std::vector<std::int32_t>& gone) const;
  // Puts the grown last beacons of the robots silent this epoch (those not in `used`) in
  // `silent`, naming them in `stale`.
  void AddStaleBeacons(const internal::IdMap<geometry::RobotEstimate>& used,
                       internal::IdMap<geometry::RobotEstimate>* silent, std::vector<std::int32_t>* stale);
  void StartWalks(int graph, agent::Outbox* out);
  void StartPhdStep(agent::Outbox* out);
  void FinishEpoch();
  // The command of an epoch it must not move in: stay where it is.
  [[nodiscard]] control::MotionCommand HoldCommand() const;
  [[nodiscard]] std::optional<geometry::Vec2> WeightedCentroid(const geometry::Polygon& cell) const;

  RobotConfig config_;
  int epoch_ = -1;
  Stage stage_ = Stage::kWaitTick;
  TickInput tick_;
  // Epochs epoch_ − 1 and epoch_. The parts below are shared with copies until written
  // (agent::internal::SharedPart): a step changes one or two of them.
  std::map<int, agent::internal::SharedPart<Knowledge>> knowledge_;
  agent::ExchangeWalk walk_;
  agent::internal::SharedPart<agent::PhdAgent> phd_;
  std::vector<messages::Message> deferred_;  // in arrival order
  // ExpandedCellOf's results by (epoch, robot): the cell and its expansion. A function of the
  // messages received, so not part of AppendState.
  mutable agent::internal::SharedPart<std::map<std::pair<int, std::int32_t>, std::pair<geometry::Polygon, geometry::Polygon>>> expanded_{std::in_place};
  // The compact form of S of every walk passing through (cell or sensor position), by key.
  agent::internal::SharedPart<WalkRegions> walk_regions_{std::in_place};
  // The answers of the walk visits' meets-tests (VisitWalk) against the owned cell `mine` of
  // one epoch, by walk key (ascending), each kept only when the visit's region is the one in
  // walk_regions_; the customer and scan tests of StartPhdStep reuse them. A function of the
  // messages received, so not part of AppendState.
  struct VisitAnswers {
    geometry::Polygon mine;
    std::vector<std::pair<std::int64_t, bool>> meets;
  };
  // By the epoch of the cells tested against.
  agent::internal::SharedPart<std::map<int, VisitAnswers>> visit_answers_{std::in_place};
  agent::internal::SharedPart<std::vector<EpochOutput>> outputs_{std::in_place};
  RobotTraffic traffic_;
  std::int64_t ignored_ticks_ = 0;
  std::int64_t rejoins_ = 0;
  std::int64_t rejected_messages_ = 0;
  std::int64_t unexpected_scans_ = 0;
  // The last beacon heard from each robot, with its epoch (stale_beacon_epochs > 0).
  std::map<std::int32_t, std::pair<int, geometry::RobotEstimate>> last_beacons_;
  // Robots declared gone (silent longer than stale_beacon_epochs): frozen obstacles for the
  // CAR until heard again, since a crashed robot still stands where it stopped.
  std::map<std::int32_t, geometry::RobotEstimate> gone_;
  std::int64_t degraded_epochs_ = 0;
  std::int64_t stale_messages_ = 0;
  std::int64_t duplicate_messages_ = 0;
  // (session, sender, kind, payload hash) of the messages of the last two epochs, sorted.
  // Without faults and timers no message repeats, so this changes what a robot does only with
  // retransmission on, and is part of AppendState only then (exhaustive search merges states;
  // with timer choices its robots retransmit). A sorted
  // vector rather than a std::set: new keys land in the current session's block at the end,
  // and a node per message was a tenth of a crowded closed-loop step. Trivially copyable (not
  // a std::tuple), so an insertion moves the keys after it as one block.
  struct ReceivedKey {
    int session;
    int from;
    int kind;
    std::uint64_t hash;
    auto operator<=>(const ReceivedKey&) const = default;
  };
  std::vector<ReceivedKey> received_;
  // What it sent in this epoch (but pulls), in order: what pulls and timers resend. Like
  // received_ it changes what a robot does only once a timer has fired, so it is part of
  // AppendState only with retransmission on.
  std::vector<messages::Message> sent_;
  std::int64_t timer_rounds_ = 0;
  std::int64_t pulls_sent_ = 0;
  std::int64_t resent_messages_ = 0;
  std::int64_t late_beacons_ = 0;
};

}  // namespace cuvtrack::robot

