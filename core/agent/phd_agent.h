#pragma once
/// @file
/// The distributed PHD filter (Sec. 4, Alg. 4–6) as a deterministic agent, fixed so that the
/// union of the robots' particles equals the centralized filter (phd::PhdFilter) bit for bit
/// under every delivery order.
///
/// Ownership. Robot r holds P_r^t = {j : x_j ∈ C_r^t} (closed cell, phd::ContainsClosed), so
/// particles in overlaps are held by several robots; all copies agree. For sums, each particle
/// has one designated holder, the lowest-id robot whose cell contains it; r decides this from
/// the cells of its overlap neighbours with lower ids.
///
/// One filter step t (epoch t), per robot r:
///  1. Gather (Alg. 4 and Alg. 5 lines 1–9 in one round). The prediction of P_r^t needs the
///     posterior of step t−1 on N_r = {j − o : j ∈ P_r^t, o ∈ kernel}, which lies in the
///     expanded cell C̃_r = conv(C_r ⊕ B(v_max Δt)). r sends T = N_r \ P_r^{t−1} (particle
///     ids) to every supplier k ∈ E_r(C̃_r) over the cells C^{t−1}; k answers with the ids of
///     T it is designated for at t−1 and their weights, so every particle of T arrives exactly
///     once. Suppliers answer from their epoch-(t−1) snapshot (a double-buffered prior): a
///     request of epoch t that arrives before k has finished step t−1 is held, and the
///     snapshot is kept until the plan of epoch t + 1 is streamed and every known customer of
///     epoch t is served (a customer the robot did not know of is still answered).
///  2. Predict (Alg. 5 lines 12–13): v̄_j = TargetModel::PredictAt(j, prior) for j ∈ P_r^t
///     only, by TargetModel::PredictRows over the rows of C_r (the centralized filter's call).
///     Every holder computes its copies from full support, so the write-back of lines 14–16 is
///     not needed (and would be wrong outside C_r).
///  3. Update (Alg. 6 without the local shortcut, order of Sec. 4.4 across all robots whose
///     fields of view meet the cell). r walks the scans s whose disc F_s meets C_r^t in
///     ascending robot id; for each it computes the partial normalizers
///     S_z^r = Σ_{j designated, x_j ∈ F_s} fl(ψ_z(x_j) w_j) (exact, phd::ExactSum), sends them
///     to s, waits for η_z = fl(c(z) + Σ_r S_z^r) from s and applies (10b) to every copy it
///     holds in F_s. As scan owner, r sends its scan to its holders E_r(F_r) at the start of
///     the epoch, merges their partial sums when all have arrived and sends η back.
///
/// Messages: kRequest (ids = T), kReply (ids, values = weights), kScan (values = q̂, z),
/// kPartial (sums), kNormalizer (values = η); session = the epoch.
///
/// The agent's building blocks have their own headers, included here: row_spans.h (P_r as
/// column intervals), phd_payload.h (the wire codec of sums and scans) and phd_regions.h (C̃_r
/// and F_r as polygons). The centralized plans are an oracle, in core/oracle/phd_plans.h.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/agent/internal/shared_part.h"
#include "core/agent/agent.h"
#include "core/agent/phd_payload.h"
#include "core/agent/phd_regions.h"
#include "core/agent/row_spans.h"
#include "core/geometry/types.h"
#include "core/phd/exact_sum.h"
#include "core/phd/phd_filter.h"

namespace cuvtrack::agent {

/// Which protocol runs: the fixed one, or one of the paper's slips as printed.
enum class PhdVariant : std::uint8_t {
  /// Epoch snapshots, exact id regions, no shortcut (ships).
  kFixed = 0,
  /// Alg. 4/5 without a barrier: suppliers answer from their current, single-buffered store,
  /// which may already hold the next prediction and have dropped C_k^{t−1} \ C_k^t.
  kPaperNoBarrier = 1,
  /// Alg. 6 line 1: a robot with F_r ⊂ int(C_r) updates its own copies alone, ignoring copies
  /// in overlapping cells and the update order.
  kPaperLocalShortcut = 2,
};

/// The immutable models every agent of a team shares.
struct PhdContext {
  /// @throws std::invalid_argument for invalid parameters (as phd::PhdFilter).
  explicit PhdContext(const phd::PhdParams& params);
  phd::PhdParams params;     ///< As given.
  phd::ParticleGrid grid;    ///< The particle grid (stable ids).
  phd::TargetModel target;   ///< f, p_s, b of (10a).
  phd::SensorModel sensor;   ///< p_d, g, c of (10b)–(10d).
};

/// What robot r knows about one epoch: its cell, who it exchanges with, and its scan. A robot
/// (robot::RobotAgent) assembles it itself: the forward lists by FindExgSet (Alg. 3) over the
/// regions named here, the inverse ones from the cells and beacons it heard. Protocol fixtures
/// and tests may compute them centrally instead (the oracle::ComputePhdPlans of
/// core/oracle/phd_plans.h), each agent reading only its own row.
struct PhdStepPlan {
  /// C_r^t.
  geometry::Polygon cell;
  /// C_m^t of the overlap neighbours m < r (decides the designated holder).
  std::vector<geometry::Polygon> lower_overlap_cells;
  /// E_r(C̃_r^t) over the cells C^{t−1}, without r, ascending: whom r asks for the prior.
  std::vector<std::int32_t> suppliers;
  /// {k ≠ r : r ∈ suppliers of k}, ascending: who asks r.
  std::vector<std::int32_t> customers;
  /// Z_r^t and the sensor position q̂_r^t (robot_id = r).
  phd::SensorScan scan;
  /// E_r(F_r) over the cells C^t (r included when F_r meets C_r), ascending: who sends r a
  /// partial normalizer. Empty when r takes the local shortcut.
  std::vector<std::int32_t> scan_holders;
  /// {s : r ∈ scan_holders of s}, ascending: the scans r applies, in this order.
  std::vector<std::int32_t> holder_scans;
  /// kPaperLocalShortcut and F_r ⊂ int(C_r): update alone (Alg. 6 lines 1–2).
  bool local_update = false;
  /// Re-gather: ask the suppliers for every source N_r that r was not the designated holder of
  /// at t − 1, its own copies included, so that after a degraded epoch every holder predicts
  /// from the designated holders' values and the copies in overlaps agree again.
  bool regather = false;
};

/// A robot's configuration: its id, the shared models, the initial ownership and the plans of
/// epochs 1 … T.
struct PhdAgentConfig {
  int id = 0;
  std::shared_ptr<const PhdContext> context;
  PhdVariant variant = PhdVariant::kFixed;
  /// C_r^0 and the lower overlap cells at epoch 0: every held particle starts at the
  /// initial weight.
  geometry::Polygon initial_cell;
  std::vector<geometry::Polygon> initial_lower_overlap_cells;
  /// Epochs 1 … T.
  std::shared_ptr<const std::vector<PhdStepPlan>> steps;
  /// Keep each epoch's posterior in history() (the harness checks them); off for long runs.
  bool record_history = true;
  /// The first filter epoch (≥ 1): the initial ownership is the posterior of first_epoch − 1.
  /// A robot that joins late (its first epochs ended degraded) starts at its robot epoch.
  int first_epoch = 1;
};

/// The robot's particles after one epoch, and how its gather went.
struct PhdStepRecord {
  /// P_r^t ascending.
  std::vector<std::int32_t> ids;
  /// The posterior weights w_j^t, parallel to ids.
  std::vector<double> weights;
  /// Designated subset of ids, ascending.
  std::vector<std::int32_t> designated;
  /// |T| requested, ids received, ids received twice or more, requested ids never received,
  /// and ids received that were not requested.
  std::int64_t requested = 0;   ///< |T|.
  std::int64_t received = 0;    ///< Distinct ids received.
  std::int64_t duplicates = 0;  ///< Extra copies received (0 when each arrives once).
  std::int64_t missing = 0;     ///< Ids of T never received.
  std::int64_t unexpected = 0;  ///< Ids received outside T.
  /// Degraded epochs (PhdAgent::Degrade): suppliers that never answered, and scans this robot
  /// holds that it did not apply (their scan or normalizer never came). Zero otherwise.
  std::int64_t silent_suppliers = 0;
  std::int64_t skipped_scans = 0;
  /// True when the epoch ended degraded.
  bool degraded = false;
};

/// What one robot has sent so far: Σ messages and Σ wire bytes (messages::EncodedSize).
struct PhdTraffic {
  std::int64_t messages = 0;  ///< Messages sent.
  std::int64_t bytes = 0;  ///< Wire bytes.
};

/// Where each held particle lies in the held ids: over the grid window of the held ids (the
/// rows and columns they span), code[slot] = 2k + d for the particle ids[k] there (d = 1 when
/// designated), −1 when not held. Built once per epoch from the held ids, so that a scan's
/// field of view and a request find their particles by one look-up each instead of a merge per
/// scan or request; its size is the cell's extent, not a band of whole grid rows.
struct HeldIndex {
  int columns = 0;                  ///< The grid's columns.
  phd::GridWindow window;           ///< The rows and columns of the held ids.
  std::vector<std::int32_t> code;   ///< As above, by window slot.
  /// The index of ids = SpanIds(cell) on a grid of `columns` columns and of their subset
  /// `designated` (ascending).
  [[nodiscard]] static HeldIndex Of(int columns, const RowSpans& cell, std::span<const std::int32_t> designated);
  /// The code of the particle at (column, row), −1 outside the window.
  [[nodiscard]] std::int32_t At(int column, int row) const {
    const auto c = static_cast<std::uint32_t>(column - window.column0);
    const auto r = static_cast<std::uint32_t>(row - window.row0);
    return c < static_cast<std::uint32_t>(window.width) && r < static_cast<std::uint32_t>(window.height) ? code[window.Slot(column, row)] : -1;
  }
  /// The code of `id`, −1 outside the window (and for id < 0).
  [[nodiscard]] std::int32_t At(std::int32_t id) const { return id < 0 || columns <= 0 ? -1 : At(id % columns, id / columns); }
};

/// One robot of the distributed PHD filter; see the file comment for the protocol.
class PhdAgent final : public Agent {
 public:
  /// @throws std::invalid_argument for a null context or steps.
  explicit PhdAgent(PhdAgentConfig config);

  [[nodiscard]] int id() const override { return id_; }
  [[nodiscard]] Outbox OnStart() override;
  [[nodiscard]] Outbox OnMessage(const messages::Message& message) override;
  void OnMessageInto(const messages::Message& message, Outbox* out) override;
  [[nodiscard]] std::vector<Wait> waiting_for() const override;
  [[nodiscard]] bool finished() const override;
  [[nodiscard]] std::unique_ptr<Agent> Clone() const override { return std::make_unique<PhdAgent>(*this); }
  void AppendState(std::string* out) const override;

  /// Epochs completed so far (0 … T).
  [[nodiscard]] int completed_epochs() const { return epoch_ - 1; }
  /// Epochs planned so far: 1 … planned_epochs() (T of the configuration plus AppendStep's).
  [[nodiscard]] int planned_epochs() const { return first_plan_epoch_ + static_cast<int>(plans_.size()) - 1; }
  /// Streams the plan of epoch planned_epochs() + 1, for closed loops where the next cell
  /// depends on this step's estimate. A robot that has run out of plans is finished() and
  /// keeps serving requests; the next tick (kStart) makes it start the new epoch.
  void AppendStep(PhdStepPlan plan);
  /// Ends the epoch being worked on at its deadline (the robot's next tick came first):
  /// suppliers that did not answer are silent (the particles they owed weigh 0 in the
  /// prediction: PhdStepRecord::missing), scans whose scan or normalizer did not come are not
  /// applied, and own scans still missing partial sums are never normalized (their holders end
  /// the epoch degraded too). The epoch then finishes as any other, so its snapshot serves the
  /// next epoch's customers. Returns what that sends; nothing when nothing was unfinished.
  [[nodiscard]] Outbox Degrade();
  /// The counts of the last completed epoch's record (PhdStepRecord without ids and weights),
  /// kept with or without record_history: the robot's ledger of what that epoch lost.
  [[nodiscard]] const PhdStepRecord& last_record() const { return last_record_; }
  /// Own scans given up unnormalized by Degrade.
  [[nodiscard]] std::int64_t abandoned_normalizations() const { return abandoned_normalizations_; }
  /// Records of epochs 1 … completed_epochs() (empty unless record_history).
  [[nodiscard]] const std::vector<PhdStepRecord>& history() const { return *history_; }
  /// The current particles, ids ascending.
  [[nodiscard]] const std::vector<std::int32_t>& particle_ids() const { return store_->ids; }
  /// Their weights, parallel to particle_ids().
  [[nodiscard]] const std::vector<double>& particle_weights() const { return store_->weights; }
  /// Messages and bytes sent.
  [[nodiscard]] const PhdTraffic& traffic() const { return traffic_; }

 private:
  enum class Phase : std::uint8_t { kIdle = 0, kGather = 1, kUpdate = 2, kDone = 3 };

  // Particles held: ids ascending, their weights, and the ids this robot is the designated
  // holder of. Shared between the store, its snapshot and copies of the agent until written
  // (internal::SharedPart): most messages change neither. `index` is a function of ids and
  // designated (Reindex), so not part of the state bytes.
  struct Particles {
    std::vector<std::int32_t> ids;
    std::vector<double> weights;
    std::vector<std::int32_t> designated;
    HeldIndex index;
    // `cell` is the RowSpans of ids.
    void Reindex(int columns, const RowSpans& cell) { index = HeldIndex::Of(columns, cell, designated); }
  };
  // Posterior of one epoch, kept while customers may still ask for it.
  struct Snapshot {
    internal::SharedPart<Particles> particles;
    std::vector<std::int32_t> served;
  };

  static void AppendParticles(const Particles& p, std::string* out);
  [[nodiscard]] const PhdStepPlan& Plan(int epoch) const;
  void ForgetOldPlans();
  void Send(Outbox* out, messages::Message message);
  void StartEpoch(Outbox* out);
  void Advance(Outbox* out);
  void Predict();
  void GatherPrior(std::vector<double>* prior);
  bool UpdateStep(Outbox* out);
  void FinishEpoch(Outbox* out);
  void ApplyLocalShortcut();
  void TryNormalize(int epoch, Outbox* out);
  void Reply(int epoch, std::int32_t to, const std::vector<std::int32_t>& requested, Outbox* out);
  void OnRequest(const messages::Message& message, Outbox* out);
  void OnReply(const messages::Message& message);
  void PruneSnapshots();

  int id_ = 0;
  std::shared_ptr<const PhdContext> context_;
  PhdVariant variant_ = PhdVariant::kFixed;
  // Plans of epochs first_plan_epoch_ …; older ones are dropped once nothing can need them
  // (a long closed-loop run would otherwise keep every cell it ever had).
  std::vector<std::shared_ptr<const PhdStepPlan>> plans_;
  int first_plan_epoch_ = 1;
  bool record_history_ = true;

  Phase phase_ = Phase::kIdle;
  int epoch_ = 0;  // the epoch being worked on, 1 … T; T + 1 when done
  // Current store: posterior of epoch_ − 1 until the prediction, then epoch_'s weights.
  internal::SharedPart<Particles> store_{std::in_place};
  std::vector<std::int32_t> cell_ids_;  // P_r^{epoch_}, computed when the epoch starts
  // The same as row spans, and the grid window that holds every kernel source of them: functions
  // of the plan's cell, so not part of AppendState.
  RowSpans cell_spans_;
  phd::GridWindow source_window_;
  std::map<int, Snapshot> snapshots_;  // by epoch (posterior of that epoch)
  // Gather of epoch_.
  std::vector<std::int32_t> requested_;
  std::vector<std::int32_t> awaiting_;  // suppliers not yet answered
  std::vector<std::pair<std::int32_t, double>> gathered_;  // ascending by id once complete
  PhdStepRecord record_;
  // Requests of epochs whose snapshot does not exist yet: (epoch, from) → ids.
  std::map<std::pair<int, std::int32_t>, std::vector<std::int32_t>> held_requests_;
  // Update of epoch_: position in holder_scans and whether its partial sums went out.
  std::size_t scan_index_ = 0;
  bool partial_sent_ = false;
  // The current scan's held particles in F_s (indices into ids_), p_d and ψ (row-major by
  // particle, then measurement), computed with the partial sums and reused by the update;
  // a function of the state above, so not part of AppendState.
  std::vector<std::size_t> fov_slots_;
  std::vector<double> fov_pd_;
  std::vector<double> fov_psi_;
  // Inbox by (epoch, sender).
  std::map<std::pair<int, std::int32_t>, phd::SensorScan> scans_in_;
  std::map<std::pair<int, std::int32_t>, std::vector<double>> normalizers_in_;
  std::map<std::pair<int, std::int32_t>, std::vector<phd::ExactSum>> partials_in_;
  // Own η not yet applied by this robot: epoch → η; epochs whose η went out, ascending.
  std::map<int, std::vector<double>> own_normalizers_;
  std::vector<std::int32_t> normalized_epochs_;
  std::size_t expected_normalizations_ = 0;
  internal::SharedPart<std::vector<PhdStepRecord>> history_{std::in_place};
  PhdTraffic traffic_;
  int first_epoch_ = 1;
  std::int64_t abandoned_normalizations_ = 0;
  PhdStepRecord last_record_;  // counts only (ids and weights are empty)
};

}  // namespace cuvtrack::agent
