#include "core/agent/phd_agent.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>

#include "core/agent/phd_payload.h"
#include "core/agent/row_spans.h"
#include "core/messages/wire.h"
#include "core/phd/particle_grid.h"

namespace cuvtrack::agent {

using messages::Kind;
using messages::Message;

namespace {

// Index of `id` in the sorted `ids`, or nullopt.
std::optional<std::size_t> Find(std::span<const std::int32_t> ids, std::int32_t id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it == ids.end() || *it != id) return std::nullopt;
  return static_cast<std::size_t>(it - ids.begin());
}

// Calls f(k, column, row) for each of the ascending ids id_at(0 … count − 1), the row found
// when the ids enter it: the next row by a step, another by one division. An id < 0 gets a
// column or row < 0.
template <class IdAt, class F>
void ForEachCell(int columns, std::size_t count, IdAt id_at, F f) {
  int row = 0;
  std::int64_t row_start = 0;
  std::int64_t row_end = 0;  // the ids of `row` are [row_start, row_end)
  for (std::size_t k = 0; k < count; ++k) {
    const std::int32_t id = id_at(k);
    if (id >= row_end && id - row_end < columns && k > 0) {
      ++row;
      row_start = row_end;
      row_end += columns;
    } else if (id < row_start || id >= row_end) {
      row = id / columns;
      row_start = std::int64_t{row} * columns;
      row_end = row_start + columns;
    }
    f(k, static_cast<int>(id - row_start), row);
  }
}

void ForEachCell(int columns, std::span<const std::int32_t> ids, const auto& f) {
  ForEachCell(columns, ids.size(), [ids](std::size_t k) { return ids[k]; }, f);
}

bool InWindow(const phd::GridWindow& window, int column, int row) {
  return column >= window.column0 && column < window.column0 + window.width && row >= window.row0 && row < window.row0 + window.height;
}

// The first and last rows of `cell` with particles; nullopt when it has none.
std::optional<std::pair<int, int>> FilledRows(const RowSpans& cell) {
  std::optional<std::pair<int, int>> rows;
  for (std::size_t k = 0; k < cell.spans.size(); ++k) {
    if (cell.spans[k].first > cell.spans[k].second) continue;
    const int row = cell.first_row + static_cast<int>(k);
    rows = std::pair<int, int>{rows ? rows->first : row, row};
  }
  return rows;
}

// Appends row_start + c for the columns first ≤ c ≤ last that no run of *covered holds,
// ascending (the runs sorted in place).
void AppendUncovered(int row_start, int first, int last, std::vector<std::pair<int, int>>* covered, std::vector<std::int32_t>* out) {
  std::sort(covered->begin(), covered->end());
  int column = first;
  for (const auto& [lo, hi] : *covered) {
    for (; column <= last && column < lo; ++column) out->push_back(row_start + column);
    column = std::max(column, hi + 1);
  }
  for (; column <= last; ++column) out->push_back(row_start + column);
}

// The particles of `cell` whose position no lower overlap cell contains (the lowest-id holder),
// ascending: each row's run of columns minus the lower cells' runs on that row.
std::vector<std::int32_t> Designate(const phd::ParticleGrid& grid, const RowSpans& cell, std::span<const geometry::Polygon> lower_cells) {
  std::vector<std::int32_t> designated;
  const std::optional<std::pair<int, int>> rows = FilledRows(cell);
  if (!rows) return designated;
  std::vector<RowSpans> spans;
  spans.reserve(lower_cells.size());
  // Only the rows of the cell are asked about.
  for (const geometry::Polygon& lower : lower_cells) spans.push_back(ComputeRowSpans(grid, lower, rows->first, rows->second));
  std::vector<std::pair<int, int>> covered;  // the lower cells' runs on one row
  for (std::size_t k = 0; k < cell.spans.size(); ++k) {
    const auto [first, last] = cell.spans[k];
    const int row = cell.first_row + static_cast<int>(k);
    covered.clear();
    for (const RowSpans& s : spans) {
      const int j = row - s.first_row;
      if (j < 0 || j >= static_cast<int>(s.spans.size())) continue;
      const auto run = s.spans[static_cast<std::size_t>(j)];
      if (run.first <= run.second && run.first <= last && run.second >= first) covered.push_back(run);
    }
    AppendUncovered(grid.Id(0, row), first, last, &covered, &designated);
  }
  return designated;
}

// The held particles of F_s (their slots in the held ids), their p_d and ψ, once (the call
// phd::ApplyScan makes), and the partial sums S_z = Σ ψ_z(x) w(x) over the designated ones.
std::vector<phd::ExactSum> HeldPartialSums(const PhdContext& context, const phd::SensorScan& scan, const HeldIndex& index,
                                           std::span<const double> weights, std::vector<std::size_t>* held, std::vector<double>* pd,
                                           std::vector<double>* psi) {
  // Scratch whose capacity is reused from scan to scan (one agent runs at a time per thread).
  thread_local std::vector<int> fov;
  thread_local std::vector<geometry::Vec2> fov_positions;
  thread_local std::vector<geometry::Vec2> positions;
  thread_local std::vector<char> summed;  // designated: its ψ goes into the partial sums
  // Only the part of F_s in the window of the held ids.
  phd::FieldOfViewIds(context.grid, context.sensor, scan, index.window, &fov, &fov_positions);
  // Sized for every id of F_s, then cut to the held ones.
  held->resize(fov.size());
  positions.resize(fov.size());
  summed.resize(fov.size());
  std::size_t n = 0;
  ForEachCell(context.grid.columns(), fov, [&](std::size_t f, int column, int row) {
    const std::int32_t code = index.At(column, row);
    if (code < 0) return;
    (*held)[n] = static_cast<std::size_t>(code >> 1);
    positions[n] = fov_positions[f];
    summed[n] = static_cast<char>(code & 1);
    ++n;
  });
  held->resize(n);
  positions.resize(n);
  summed.resize(n);
  context.sensor.DetectionsAndPsi(positions, scan.position, scan.measurements, pd, psi);
  const std::size_t nz = scan.measurements.size();
  std::vector<phd::ExactSum> sums(nz);
  for (std::size_t f = 0; f < held->size(); ++f) {
    if (summed[f] == 0) continue;
    const double w = weights[(*held)[f]];
    for (std::size_t z = 0; z < nz; ++z) sums[z].Add((*psi)[f * nz + z] * w);
  }
  return sums;
}

// Sorts the replies' (id, weight) pairs by id, stably (the earlier copy of an id first): each
// reply is ascending, so its run is merged into the runs before it.
void MergeReplies(std::vector<std::pair<std::int32_t, double>>* gathered) {
  thread_local std::vector<std::pair<std::int32_t, double>> merged;
  std::vector<std::pair<std::int32_t, double>>& g = *gathered;
  const auto by_id = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::size_t sorted = 0;  // g[0, sorted) is sorted
  while (sorted < g.size()) {
    std::size_t end = sorted + 1;  // the next ascending run is [sorted, end)
    while (end < g.size() && g[end - 1].first < g[end].first) ++end;
    if (sorted > 0 && g[sorted].first < g[sorted - 1].first) {
      merged.clear();
      std::merge(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(sorted), g.begin() + static_cast<std::ptrdiff_t>(sorted),
                 g.begin() + static_cast<std::ptrdiff_t>(end), std::back_inserter(merged), by_id);
      std::copy(merged.begin(), merged.end(), g.begin());
    }
    sorted = end;
  }
}

// The part of the ascending `ids` from the first to the last id of the index's window.
std::span<const std::int32_t> WindowIds(const HeldIndex& index, std::span<const std::int32_t> ids) {
  const phd::GridWindow& w = index.window;
  if (w.width <= 0 || w.height <= 0) return {};
  const std::int64_t first = std::int64_t{w.row0} * index.columns + w.column0;
  const std::int64_t last = std::int64_t{w.row0 + w.height - 1} * index.columns + w.column0 + w.width - 1;
  const auto begin = std::lower_bound(ids.begin(), ids.end(), first, [](std::int32_t id, std::int64_t v) { return id < v; });
  const auto end = std::upper_bound(begin, ids.end(), last, [](std::int64_t v, std::int32_t id) { return v < id; });
  return {begin, end};
}

// The grid window that holds every in-grid kernel source of `cell` (with particles): its rows
// and columns widened by the kernel radius r (|dx|, |dy| ≤ r), clipped to the grid. Its size is
// the cell's extent, not a band of whole grid rows (which grew with the grid's width, i.e. the
// team).
phd::GridWindow SourceWindow(int columns, int rows, const RowSpans& cell, int r) {
  const std::optional<std::pair<int, int>> filled = FilledRows(cell);
  if (!filled) return {};
  int lo = std::numeric_limits<int>::max();
  int hi = std::numeric_limits<int>::min();
  for (const auto& [first, last] : cell.spans) {
    if (first > last) continue;
    lo = std::min(lo, first);
    hi = std::max(hi, last);
  }
  phd::GridWindow window;
  window.column0 = std::max(0, lo - r);
  window.width = std::min(columns - 1, hi + r) - window.column0 + 1;
  window.row0 = std::max(0, filled->first - r);
  window.height = std::min(rows - 1, filled->second + r) - window.row0 + 1;
  return window;
}

// Marks needed[slot] for every in-grid source s of the kernel around the particles of `cell`
// (column c − dx, row j − dy), a row's run of columns at a time (consecutive slots).
void MarkSources(const phd::ParticleGrid& grid, std::span<const phd::KernelOffset> kernel, const RowSpans& cell,
                 const phd::GridWindow& window, std::vector<char>* needed) {
  for (std::size_t k = 0; k < cell.spans.size(); ++k) {
    const auto [first, last] = cell.spans[k];
    if (first > last) continue;
    const int row = cell.first_row + static_cast<int>(k);
    for (const phd::KernelOffset& o : kernel) {
      const int source_row = row - o.dy;
      if (source_row < 0 || source_row >= grid.rows()) continue;
      const int from = std::max(first - o.dx, 0);
      const int to = std::min(last - o.dx, grid.columns() - 1);
      // Columns from … to of one row: consecutive slots.
      if (from <= to) std::memset(needed->data() + window.Slot(from, source_row), 1, static_cast<std::size_t>(to - from + 1));
    }
  }
}

// Appends the grid id of every slot k with marks[k] ≠ 0, ascending; runs of unmarked bytes are
// skipped eight at a time.
void AppendMarked(const std::vector<char>& marks, const phd::GridWindow& window, int columns, std::vector<std::int32_t>* out) {
  const std::size_t n = marks.size();
  std::size_t k = 0;
  while (k < n) {
    if (k + 8 <= n) {
      std::uint64_t word = 0;
      std::memcpy(&word, marks.data() + k, sizeof word);
      if (word == 0) {
        k += 8;
        continue;
      }
    }
    if (marks[k] != 0) {
      const int slot = static_cast<int>(k);
      out->push_back((window.row0 + slot / window.width) * columns + window.column0 + slot % window.width);
    }
    ++k;
  }
}

void WriteIds(messages::ByteWriter& w, std::span<const std::int32_t> ids) { w.I32List(ids); }

void WriteValues(messages::ByteWriter& w, std::span<const double> values) {
  w.U32(static_cast<std::uint32_t>(values.size()));
  for (const double v : values) w.F64(v);
}

void WriteSums(messages::ByteWriter& w, std::span<const phd::ExactSum> sums) {
  w.U32(static_cast<std::uint32_t>(sums.size()));
  for (const phd::ExactSum& sum : sums) {
    const messages::ExactSumPayload payload = ToPayload(sum);
    w.U8(payload.flags);
    w.U8(static_cast<std::uint8_t>(payload.limbs.size()));
    for (const messages::ExactSumLimb& limb : payload.limbs) {
      w.U8(limb.index);
      w.U64(static_cast<std::uint64_t>(limb.value));
    }
  }
}

}  // namespace

HeldIndex HeldIndex::Of(int columns, const RowSpans& cell, std::span<const std::int32_t> designated) {
  HeldIndex index;
  index.columns = columns;
  // The window of the cell's particles: SourceWindow without widening.
  index.window = SourceWindow(columns, std::numeric_limits<int>::max(), cell, 0);
  index.code.assign(index.window.size(), -1);
  std::int32_t code = 0;  // 2k for the k-th id
  std::size_t d = 0;      // designated[d] is the first designated id ≥ the current one
  for (std::size_t j = 0; j < cell.spans.size(); ++j) {
    const auto [first, last] = cell.spans[j];
    if (first > last) continue;
    const int row = cell.first_row + static_cast<int>(j);
    const std::int64_t row_start = std::int64_t{row} * columns;
    std::int32_t* slot = index.code.data() + index.window.Slot(first, row);
    for (int column = first; column <= last; ++column, code += 2) {
      const std::int64_t id = row_start + column;
      while (d < designated.size() && designated[d] < id) ++d;
      *slot++ = code | (d < designated.size() && designated[d] == id ? 1 : 0);
    }
  }
  return index;
}

PhdContext::PhdContext(const phd::PhdParams& p)
    : params(p), grid(p.grid), target(p.target, grid), sensor(p.sensor, grid.resolution()) {
  if (!std::isfinite(p.initial_weight) || p.initial_weight < 0.0) {
    throw std::invalid_argument("PhdContext: initial_weight must be finite and >= 0");
  }
}

PhdAgent::PhdAgent(PhdAgentConfig config)
    : id_(config.id),
      context_(std::move(config.context)),
      variant_(config.variant),
      record_history_(config.record_history),
      first_epoch_(config.first_epoch) {
  if (!context_ || !config.steps) throw std::invalid_argument("PhdAgent: context and steps are required");
  if (first_epoch_ < 1) throw std::invalid_argument("PhdAgent: first_epoch must be >= 1");
  first_plan_epoch_ = first_epoch_;
  epoch_ = first_epoch_ - 1;
  Particles& p = store_.mut();
  const RowSpans cell = ComputeRowSpans(context_->grid, config.initial_cell);
  p.ids = SpanIds(context_->grid, cell);
  p.weights.assign(p.ids.size(), context_->params.initial_weight);
  p.designated = Designate(context_->grid, cell, config.initial_lower_overlap_cells);
  p.Reindex(context_->grid.columns(), cell);
  snapshots_[first_epoch_ - 1] = Snapshot{store_, {}};
  for (const PhdStepPlan& plan : *config.steps) AppendStep(plan);
}

const PhdStepPlan& PhdAgent::Plan(int epoch) const { return *plans_[static_cast<std::size_t>(epoch - first_plan_epoch_)]; }

void PhdAgent::AppendStep(PhdStepPlan plan) {
  if (!plan.scan_holders.empty()) ++expected_normalizations_;
  plans_.push_back(std::make_shared<const PhdStepPlan>(std::move(plan)));
}

void PhdAgent::ForgetOldPlans() {
  // Still needed: the current epoch's plan, the plan after each kept snapshot (its customers),
  // and the plans of own scans whose normalizers have not gone out yet.
  int keep_from = epoch_;
  if (!snapshots_.empty()) keep_from = std::min(keep_from, snapshots_.begin()->first + 1);
  for (int e = first_plan_epoch_; e < keep_from; ++e) {
    if (!Plan(e).scan_holders.empty() && !ids::Contains(normalized_epochs_, e)) {
      keep_from = e;
      break;
    }
  }
  keep_from = std::min(keep_from, planned_epochs() + 1);
  if (keep_from <= first_plan_epoch_) return;
  plans_.erase(plans_.begin(), plans_.begin() + (keep_from - first_plan_epoch_));
  first_plan_epoch_ = keep_from;
}

void PhdAgent::Send(Outbox* out, Message message) {
  ++traffic_.messages;
  traffic_.bytes += static_cast<std::int64_t>(messages::EncodedSize(message));
  out->push_back(std::move(message));
}

Outbox PhdAgent::OnStart() {
  Outbox out;
  if (phase_ == Phase::kIdle) {
    epoch_ = first_epoch_;
  } else if (phase_ != Phase::kDone || epoch_ > planned_epochs()) {
    return out;
  }
  StartEpoch(&out);
  Advance(&out);
  return out;
}

void PhdAgent::StartEpoch(Outbox* out) {
  if (epoch_ > planned_epochs()) {
    phase_ = Phase::kDone;
    return;
  }
  const PhdStepPlan& plan = Plan(epoch_);
  for (const std::int32_t k : plan.scan_holders) {
    if (k == id_) continue;
    Message m = MakeMessage(Kind::kScan, id_, k, epoch_);
    m.values = ScanValues(plan.scan);
    Send(out, std::move(m));
  }
  const phd::ParticleGrid& grid = context_->grid;
  cell_spans_ = ComputeRowSpans(grid, plan.cell);
  cell_ids_ = SpanIds(grid, cell_spans_);
  // N_r: every in-grid source of the kernel around P_r^t; T = N_r minus what r holds. Marks
  // live in the grid window that can hold sources (SourceWindow).
  requested_.clear();
  source_window_ = SourceWindow(grid.columns(), grid.rows(), cell_spans_, context_->target.kernel_radius_cells());
  if (!cell_ids_.empty()) {
    std::vector<char> needed(source_window_.size(), 0);
    MarkSources(grid, context_->target.kernel(), cell_spans_, source_window_, &needed);
    // What r holds needs no request, unless it re-gathers: then only what it was designated for.
    ForEachCell(grid.columns(), plan.regather ? store_->designated : store_->ids, [&](std::size_t, int column, int row) {
      if (InWindow(source_window_, column, row)) needed[source_window_.Slot(column, row)] = 0;
    });
    AppendMarked(needed, source_window_, grid.columns(), &requested_);
  }
  record_ = PhdStepRecord{};
  record_.requested = static_cast<std::int64_t>(requested_.size());
  gathered_.clear();
  awaiting_ = plan.suppliers;
  for (const std::int32_t k : plan.suppliers) Send(out, MakeMessage(Kind::kRequest, id_, k, epoch_, requested_));
  phase_ = Phase::kGather;
}

void PhdAgent::Advance(Outbox* out) {
  while (true) {
    if (phase_ == Phase::kGather) {
      if (!awaiting_.empty()) return;
      Predict();
      phase_ = Phase::kUpdate;
      scan_index_ = 0;
      partial_sent_ = false;
      if (Plan(epoch_).local_update) ApplyLocalShortcut();
    } else if (phase_ == Phase::kUpdate) {
      if (!UpdateStep(out)) return;
      FinishEpoch(out);
    } else {
      return;
    }
  }
}

void PhdAgent::Predict() {
  // Scratch whose capacity is reused from epoch to epoch (one agent runs at a time per thread).
  thread_local std::vector<double> prior;
  GatherPrior(&prior);
  std::vector<double> predicted(cell_ids_.size());
  context_->target.PredictRows(cell_spans_.first_row, cell_spans_.spans, source_window_, prior, predicted.data());
  // A new value rather than mut(): the store is shared with its snapshot, and a copy of it
  // would be overwritten whole.
  Particles p;
  p.ids = cell_ids_;
  p.weights = std::move(predicted);
  p.designated = Designate(context_->grid, cell_spans_, Plan(epoch_).lower_overlap_cells);
  p.Reindex(context_->grid.columns(), cell_spans_);
  store_ = internal::SharedPart<Particles>(std::move(p));
}

// The prior on the source window: the held weights, overwritten by those gathered (the first
// copy of each id; ids outside T are unexpected), and the gather's counts in record_.
void PhdAgent::GatherPrior(std::vector<double>* prior) {
  const phd::GridWindow& window = source_window_;
  const int columns = context_->grid.columns();
  prior->assign(window.size(), 0.0);
  const Particles& held = *store_;
  ForEachCell(columns, held.ids, [&](std::size_t k, int column, int row) {
    if (InWindow(window, column, row)) (*prior)[window.Slot(column, row)] = held.weights[k];
  });
  MergeReplies(&gathered_);
  // gathered_ and requested_ (which lies in the window) ascending, side by side; a requested id
  // neither received nor held is missing.
  std::size_t j = 0;
  const auto pass_to = [&](std::int64_t id) {
    for (; j < requested_.size() && requested_[j] < id; ++j) record_.missing += held.index.At(requested_[j]) < 0 ? 1 : 0;
  };
  const auto gathered_id = [this](std::size_t k) { return gathered_[k].first; };
  ForEachCell(columns, gathered_.size(), gathered_id, [&](std::size_t k, int column, int row) {
    const std::int32_t id = gathered_[k].first;
    if (k > 0 && gathered_[k - 1].first == id) {
      ++record_.duplicates;
      return;
    }
    ++record_.received;
    pass_to(id);
    if (j == requested_.size() || requested_[j] != id) {
      ++record_.unexpected;
      return;
    }
    ++j;
    (*prior)[window.Slot(column, row)] = gathered_[k].second;
  });
  pass_to(std::numeric_limits<std::int64_t>::max());
  gathered_.clear();
}

bool PhdAgent::UpdateStep(Outbox* out) {
  const PhdStepPlan& plan = Plan(epoch_);
  while (scan_index_ < plan.holder_scans.size()) {
    const std::int32_t s = plan.holder_scans[scan_index_];
    const auto key = std::make_pair(epoch_, s);
    const auto scan_it = scans_in_.find(key);
    if (s != id_ && scan_it == scans_in_.end()) return false;
    const phd::SensorScan& scan = s == id_ ? plan.scan : scan_it->second;
    const std::size_t nz = scan.measurements.size();
    if (!partial_sent_) {
      std::vector<phd::ExactSum> sums = HeldPartialSums(*context_, scan, store_->index, store_->weights, &fov_slots_, &fov_pd_, &fov_psi_);
      partial_sent_ = true;
      if (s == id_) {
        partials_in_[key] = std::move(sums);
        TryNormalize(epoch_, out);
      } else {
        Message m = MakeMessage(Kind::kPartial, id_, s, epoch_);
        m.sums.reserve(sums.size());
        for (const phd::ExactSum& sum : sums) m.sums.push_back(ToPayload(sum));
        Send(out, std::move(m));
      }
    }
    std::vector<double> eta;
    if (s == id_) {
      const auto it = own_normalizers_.find(epoch_);
      if (it == own_normalizers_.end()) return false;
      eta = std::move(it->second);
      own_normalizers_.erase(it);
    } else {
      const auto it = normalizers_in_.find(key);
      if (it == normalizers_in_.end()) return false;
      eta = std::move(it->second);
      normalizers_in_.erase(it);
    }
    if (eta.size() == nz) {
      std::vector<double>& weights = store_.mut().weights;
      for (std::size_t f = 0; f < fov_slots_.size(); ++f) {
        double& w = weights[fov_slots_[f]];
        w = phd::UpdatedWeightFromPsi(fov_pd_[f], std::span<const double>(fov_psi_).subspan(f * nz, nz), eta, w);
      }
    }
    if (s != id_) scans_in_.erase(key);
    ++scan_index_;
    partial_sent_ = false;
  }
  return true;
}

void PhdAgent::ApplyLocalShortcut() {
  const PhdStepPlan& plan = Plan(epoch_);
  const phd::ParticleGrid& grid = context_->grid;
  const std::vector<int> fov = phd::FieldOfViewIds(grid, context_->sensor, plan.scan);
  Particles& p = store_.mut();
  std::vector<int> held;
  for (const int id : fov) {
    if (Find(p.ids, id)) held.push_back(id);
  }
  std::vector<double> dense(static_cast<std::size_t>(grid.size()), 0.0);
  for (std::size_t k = 0; k < p.ids.size(); ++k) dense[static_cast<std::size_t>(p.ids[k])] = p.weights[k];
  const std::vector<phd::ExactSum> sums = phd::PartialNormalizers(grid, context_->sensor, plan.scan, held, dense);
  const std::vector<double> eta = phd::Normalizers(context_->sensor, plan.scan, sums);
  for (const int id : held) {
    const std::size_t k = *Find(p.ids, id);
    p.weights[k] = phd::UpdatedWeight(context_->sensor, plan.scan, eta, grid.Position(id), p.weights[k]);
  }
}

void PhdAgent::TryNormalize(int epoch, Outbox* out) {
  if (epoch < first_plan_epoch_ || epoch > planned_epochs() || ids::Contains(normalized_epochs_, epoch)) return;
  const PhdStepPlan& plan = Plan(epoch);
  if (plan.scan_holders.empty()) return;
  for (const std::int32_t k : plan.scan_holders) {
    if (!partials_in_.contains({epoch, k})) return;
  }
  std::vector<phd::ExactSum> merged(plan.scan.measurements.size());
  for (const std::int32_t k : plan.scan_holders) {
    const auto it = partials_in_.find({epoch, k});
    for (std::size_t z = 0; z < merged.size() && z < it->second.size(); ++z) merged[z].Add(it->second[z]);
    partials_in_.erase(it);
  }
  std::vector<double> eta = phd::Normalizers(context_->sensor, plan.scan, merged);
  for (const std::int32_t k : plan.scan_holders) {
    if (k == id_) continue;
    Message m = MakeMessage(Kind::kNormalizer, id_, k, epoch);
    m.values = eta;
    Send(out, std::move(m));
  }
  ids::Insert(&normalized_epochs_, epoch);
  if (ids::Contains(plan.scan_holders, id_)) own_normalizers_[epoch] = std::move(eta);
}

void PhdAgent::FinishEpoch(Outbox* out) {
  last_record_ = record_;
  if (record_history_) {
    record_.ids = store_->ids;
    record_.weights = store_->weights;
    record_.designated = store_->designated;
    history_.mut().push_back(std::move(record_));
  }
  record_ = PhdStepRecord{};
  snapshots_[epoch_] = Snapshot{store_, {}};
  for (auto it = held_requests_.begin(); it != held_requests_.end();) {
    if (it->first.first == epoch_ + 1) {
      Reply(it->first.first, it->first.second, it->second, out);
      it = held_requests_.erase(it);
    } else {
      ++it;
    }
  }
  ++epoch_;
  PruneSnapshots();
  ForgetOldPlans();
  StartEpoch(out);
}

void PhdAgent::Reply(int epoch, std::int32_t to, const std::vector<std::int32_t>& requested, Outbox* out) {
  const bool current = variant_ == PhdVariant::kPaperNoBarrier;
  const auto snapshot = snapshots_.find(epoch - 1);
  if (!current && snapshot == snapshots_.end()) return;
  const Particles& from = current ? *store_ : *snapshot->second.particles;
  Message m = MakeMessage(Kind::kReply, id_, to, epoch);
  // The requested ids it is the designated holder of, ascending, with their weights; only the
  // requested ids from the first to the last id of the held window can be held.
  const std::span<const std::int32_t> near = WindowIds(from.index, requested);
  const std::size_t most = std::min(near.size(), from.designated.size());
  m.ids.reserve(most);
  m.values.reserve(most);
  ForEachCell(from.index.columns, near, [&](std::size_t k, int column, int row) {
    const std::int32_t code = from.index.At(column, row);
    if (code < 0 || (code & 1) == 0) return;
    m.ids.push_back(near[k]);
    m.values.push_back(from.weights[static_cast<std::size_t>(code >> 1)]);
  });
  Send(out, std::move(m));
  if (!current) {
    ids::Insert(&snapshot->second.served, to);
    PruneSnapshots();
  }
}

Outbox PhdAgent::Degrade() {
  Outbox out;
  while (phase_ == Phase::kGather || phase_ == Phase::kUpdate) {
    record_.degraded = true;
    if (phase_ == Phase::kGather) {
      record_.silent_suppliers += static_cast<std::int64_t>(awaiting_.size());
      awaiting_.clear();
    } else {
      // The current scan cannot complete: skip it (its normalizer, if any, is stale later).
      ++record_.skipped_scans;
      const std::int32_t s = Plan(epoch_).holder_scans[scan_index_];
      scans_in_.erase({epoch_, s});
      normalizers_in_.erase({epoch_, s});
      ++scan_index_;
      partial_sent_ = false;
    }
    Advance(&out);
  }
  // Own scans whose holders' partial sums are missing: nobody waits for their η any more.
  for (int e = first_plan_epoch_; e <= planned_epochs() && e < epoch_; ++e) {
    if (Plan(e).scan_holders.empty() || ids::Contains(normalized_epochs_, e)) continue;
    ids::Insert(&normalized_epochs_, e);
    own_normalizers_.erase(e);
    for (auto it = partials_in_.lower_bound({e, std::numeric_limits<std::int32_t>::min()}); it != partials_in_.end() && it->first.first == e;) {
      it = partials_in_.erase(it);
    }
    ++abandoned_normalizations_;
  }
  return out;
}

void PhdAgent::PruneSnapshots() {
  // The snapshot of epoch e serves the requests of epoch e + 1. It stays until the plan of
  // e + 2 is streamed (in a closed loop, the next tick: every customer had its chance by then,
  // even one this robot did not know of), and after that until its known customers are served.
  const int last = planned_epochs();
  for (auto it = snapshots_.begin(); it != snapshots_.end();) {
    const int next = it->first + 1;
    const bool needed = next + 1 > last || !std::includes(it->second.served.begin(), it->second.served.end(),
                                                      Plan(next).customers.begin(), Plan(next).customers.end());
    if (!needed) {
      it = snapshots_.erase(it);
    } else {
      ++it;
    }
  }
}

void PhdAgent::OnRequest(const Message& message, Outbox* out) {
  const int epoch = message.session;
  // A robot sends its request ascending and without repeats: then it needs no sorting.
  const bool canonical = std::adjacent_find(message.ids.begin(), message.ids.end(), std::greater_equal<>()) == message.ids.end();
  std::vector<std::int32_t> sorted;
  if (!canonical) sorted = ids::Canonical(message.ids);
  const std::vector<std::int32_t>& requested = canonical ? message.ids : sorted;
  if (variant_ == PhdVariant::kPaperNoBarrier || snapshots_.contains(epoch - 1)) {
    Reply(epoch, message.from, requested, out);
  } else if (epoch - 1 >= epoch_ && epoch <= planned_epochs()) {
    held_requests_[{epoch, message.from}] = requested;
  }
}

void PhdAgent::OnReply(const Message& message) {
  if (phase_ != Phase::kGather || message.session != epoch_ || message.values.size() != message.ids.size()) return;
  if (!ids::Erase(&awaiting_, message.from)) return;
  for (std::size_t k = 0; k < message.ids.size(); ++k) gathered_.emplace_back(message.ids[k], message.values[k]);
}

Outbox PhdAgent::OnMessage(const Message& message) {
  Outbox out;
  OnMessageInto(message, &out);
  return out;
}

void PhdAgent::OnMessageInto(const Message& message, Outbox* out) {
  CheckAddressedTo(message, id_);
  const int epoch = message.session;
  const auto key = std::make_pair(epoch, message.from);
  switch (message.kind) {
    case Kind::kRequest:
      OnRequest(message, out);
      break;
    case Kind::kReply:
      OnReply(message);
      break;
    case Kind::kScan:
      if (epoch >= epoch_ && message.values.size() >= 2 && message.values.size() % 2 == 0) {
        scans_in_[key] = ScanFromValues(message.from, message.values);
      }
      break;
    case Kind::kPartial:
      if (!ids::Contains(normalized_epochs_, epoch)) {
        try {
          std::vector<phd::ExactSum> sums;
          sums.reserve(message.sums.size());
          for (const messages::ExactSumPayload& p : message.sums) sums.push_back(FromPayload(p));
          partials_in_[key] = std::move(sums);
        } catch (const std::invalid_argument&) {
          break;
        }
        TryNormalize(epoch, out);
      }
      break;
    case Kind::kNormalizer:
      if (epoch >= epoch_) normalizers_in_[key] = message.values;
      break;
    default:
      break;
  }
  Advance(out);
}

std::vector<Wait> PhdAgent::waiting_for() const {
  std::vector<Wait> waits;
  const auto missing_partials = [this, &waits](int epoch) {
    for (const std::int32_t k : Plan(epoch).scan_holders) {
      if (k != id_ && !partials_in_.contains({epoch, k})) waits.push_back(Wait{k, Kind::kPartial});
    }
  };
  if (phase_ == Phase::kGather) {
    for (const std::int32_t k : awaiting_) waits.push_back(Wait{k, Kind::kReply});
  } else if (phase_ == Phase::kUpdate && scan_index_ < Plan(epoch_).holder_scans.size()) {
    const std::int32_t s = Plan(epoch_).holder_scans[scan_index_];
    if (s == id_) {
      missing_partials(epoch_);
    } else {
      waits.push_back(Wait{s, scans_in_.contains({epoch_, s}) ? Kind::kNormalizer : Kind::kScan});
    }
  } else if (phase_ == Phase::kDone) {
    for (int e = first_plan_epoch_; e <= planned_epochs(); ++e) {
      if (!Plan(e).scan_holders.empty() && !ids::Contains(normalized_epochs_, e)) missing_partials(e);
    }
  }
  std::sort(waits.begin(), waits.end(), [](const Wait& a, const Wait& b) {
    return a.peer != b.peer ? a.peer < b.peer : static_cast<int>(a.kind) < static_cast<int>(b.kind);
  });
  waits.erase(std::unique(waits.begin(), waits.end()), waits.end());
  return waits;
}

bool PhdAgent::finished() const { return phase_ == Phase::kDone && normalized_epochs_.size() == expected_normalizations_; }

void PhdAgent::AppendParticles(const Particles& p, std::string* out) {
  messages::ByteWriter w(out);
  WriteIds(w, p.ids);
  WriteValues(w, p.weights);
  WriteIds(w, p.designated);
}

// The particles of the store and of each snapshot appear as the digests of their bytes
// (internal::SharedPart), computed once per value.
void PhdAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(id_);
  w.U8(static_cast<std::uint8_t>(variant_));
  w.U8(static_cast<std::uint8_t>(phase_));
  w.I32(epoch_);
  store_.AppendStateDigest(AppendParticles, out);
  WriteIds(w, cell_ids_);
  w.U32(static_cast<std::uint32_t>(snapshots_.size()));
  for (const auto& [epoch, s] : snapshots_) {
    w.I32(epoch);
    s.particles.AppendStateDigest(AppendParticles, out);
    WriteIds(w, s.served);
  }
  WriteIds(w, requested_);
  WriteIds(w, awaiting_);
  w.U32(static_cast<std::uint32_t>(gathered_.size()));
  for (const auto& [id, weight] : gathered_) {
    w.I32(id);
    w.F64(weight);
  }
  w.U32(static_cast<std::uint32_t>(held_requests_.size()));
  for (const auto& [key, requested] : held_requests_) {
    w.I32(key.first);
    w.I32(key.second);
    WriteIds(w, requested);
  }
  w.U64(scan_index_);
  w.U8(partial_sent_ ? 1 : 0);
  w.U32(static_cast<std::uint32_t>(scans_in_.size()));
  for (const auto& [key, scan] : scans_in_) {
    w.I32(key.first);
    w.I32(key.second);
    WriteValues(w, ScanValues(scan));
  }
  w.U32(static_cast<std::uint32_t>(normalizers_in_.size()));
  for (const auto& [key, eta] : normalizers_in_) {
    w.I32(key.first);
    w.I32(key.second);
    WriteValues(w, eta);
  }
  w.U32(static_cast<std::uint32_t>(partials_in_.size()));
  for (const auto& [key, sums] : partials_in_) {
    w.I32(key.first);
    w.I32(key.second);
    WriteSums(w, sums);
  }
  w.U32(static_cast<std::uint32_t>(own_normalizers_.size()));
  for (const auto& [epoch, eta] : own_normalizers_) {
    w.I32(epoch);
    WriteValues(w, eta);
  }
  WriteIds(w, normalized_epochs_);
  // The history is what the harness checks, so paths with different histories stay apart.
  w.U32(static_cast<std::uint32_t>(history_->size()));
  for (const PhdStepRecord& r : *history_) {
    WriteValues(w, r.weights);
    for (const std::int64_t c : {r.requested, r.received, r.duplicates, r.missing, r.unexpected}) w.U64(static_cast<std::uint64_t>(c));
  }
}

}  // namespace cuvtrack::agent
