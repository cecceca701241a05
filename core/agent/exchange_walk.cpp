#include "core/agent/exchange_walk.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "core/agent/exchange_set.h"
#include "core/messages/wire.h"

namespace cuvtrack::agent {

namespace {

// The first frame whose key is not below `key` (frames ascend by key).
template <class Frames>
auto FirstAtOrAfter(Frames& frames, std::int64_t key) {
  return std::lower_bound(frames.begin(), frames.end(), key, [](const auto& entry, std::int64_t k) { return entry.first < k; });
}

// Appends a frame's found, then its checked, to a step's ids.
template <class Frame>
void AppendSets(const Frame& frame, std::vector<std::int32_t>* ids) {
  ids->insert(ids->end(), frame.found.begin(), frame.found.end());
  ids->insert(ids->end(), frame.checked.begin(), frame.checked.end());
}

}  // namespace

void AppendCanonical(std::span<const std::int32_t> values, std::vector<std::int32_t>* out) {
  const auto first = static_cast<std::ptrdiff_t>(out->size());
  out->insert(out->end(), values.begin(), values.end());
  // A walk's sets arrive canonical: sort only when they are not strictly ascending.
  if (std::adjacent_find(out->begin() + first, out->end(), std::greater_equal<>()) == out->end()) return;
  std::sort(out->begin() + first, out->end());
  out->erase(std::unique(out->begin() + first, out->end()), out->end());
}

std::optional<WalkMessage> ExchangeWalk::Start(std::int64_t key, const geometry::Polygon& region,
                                               const WalkGeometry& geometry) {
  return Start(key, region, geometry, {});
}

std::optional<WalkMessage> ExchangeWalk::Start(std::int64_t key, const geometry::Polygon& region,
                                               const WalkGeometry& geometry, std::span<const std::int32_t> seeds) {
  return Start(key, DecidedRegion{.kept = &region, .meets = RegionMeetsCell(region, *geometry.cell)}, geometry, seeds);
}

std::optional<WalkMessage> ExchangeWalk::Start(std::int64_t key, DecidedRegion region, const WalkGeometry& geometry,
                                               std::span<const std::int32_t> seeds) {
  std::vector<std::int32_t> ids;
  const std::optional<WalkStep> step = StartInto(key, region, geometry, seeds, &ids);
  return ToMessage(key, step, ids);
}

WalkMessage ExchangeWalk::OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found,
                                  const geometry::Polygon& region, const WalkGeometry& geometry,
                                  std::vector<std::int32_t> checked) {
  Frame frame = VisitFrame(found, geometry.skip_checked ? std::span<const std::int32_t>(checked) : std::span<const std::int32_t>{});
  const bool joins = !ids::Contains(frame.found, self_) && RegionMeetsCell(region, *geometry.cell);
  std::vector<std::int32_t> ids;
  const WalkStep step = Visit(key, from, std::move(frame), joins, region, geometry, &ids);
  return *ToMessage(key, step, ids);
}

WalkMessage ExchangeWalk::OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found, DecidedRegion region,
                                  const WalkGeometry& geometry, std::vector<std::int32_t> checked) {
  std::vector<std::int32_t> ids;
  const WalkStep step = OnVisitInto(key, from, found, region, geometry, checked, &ids);
  return *ToMessage(key, step, ids);
}

std::optional<WalkMessage> ExchangeWalk::OnReturn(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found,
                                                  std::vector<std::int32_t> checked) {
  std::vector<std::int32_t> ids;
  const std::optional<WalkStep> step = OnReturnInto(key, from, found, checked, &ids);
  return ToMessage(key, step, ids);
}

std::optional<WalkStep> ExchangeWalk::StartInto(std::int64_t key, DecidedRegion region, const WalkGeometry& geometry,
                                                std::span<const std::int32_t> seeds, std::vector<std::int32_t>* ids) {
  Frame frame = TakeFrame();
  frame.walk_region = *region.kept;
  frame.skip_checked = geometry.skip_checked;
  if (region.meets) frame.found.push_back(self_);
  frame.order.assign(seeds.begin(), seeds.end());
  frame.order.insert(frame.order.end(), geometry.neighbors.begin(), geometry.neighbors.end());
  return Advance(Store(key, std::move(frame)), ids);
}

WalkStep ExchangeWalk::OnVisitInto(std::int64_t key, std::int32_t from, std::span<const std::int32_t> found, DecidedRegion region,
                                   const WalkGeometry& geometry, std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids) {
  if (geometry.walk_own_cell) throw std::invalid_argument("ExchangeWalk::OnVisit: a decided region walks on with S, not C_i");
  Frame frame = VisitFrame(found, geometry.skip_checked ? checked : std::span<const std::int32_t>{});
  const bool joins = !ids::Contains(frame.found, self_) && region.meets;
  return Visit(key, from, std::move(frame), joins, *region.kept, geometry, ids);
}

std::optional<WalkStep> ExchangeWalk::OnReturnInto(std::int64_t key, std::int32_t from, std::span<const std::int32_t> found,
                                                   std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids) {
  const auto it = FrameOf(key);
  if (it == frames_.end() || it->second.waiting_on != from) return std::nullopt;  // stale or duplicated
  Frame& frame = it->second;
  frame.found.clear();
  AppendCanonical(found, &frame.found);
  if (frame.skip_checked) {
    frame.checked.clear();
    AppendCanonical(checked, &frame.checked);
  }
  frame.waiting_on = messages::kNoRobot;
  return Advance(it, ids);
}

ExchangeWalk::Frame ExchangeWalk::VisitFrame(std::span<const std::int32_t> found, std::span<const std::int32_t> checked) {
  Frame frame = TakeFrame();
  AppendCanonical(found, &frame.found);
  AppendCanonical(checked, &frame.checked);
  return frame;
}

WalkStep ExchangeWalk::Visit(std::int64_t key, std::int32_t from, Frame frame, bool joins, const geometry::Polygon& region,
                             const WalkGeometry& geometry, std::vector<std::int32_t>* ids) {
  if (joins) ids::Insert(&frame.found, self_);
  // Already walking this key (only possible with duplicated messages): answer at once.
  if (!joins || FrameOf(key) != frames_.end()) {
    if (!joins && geometry.skip_checked && !ids::Contains(frame.found, self_)) ids::Insert(&frame.checked, self_);
    const WalkStep step{.visit = false, .to = from, .found = frame.found.size()};
    AppendSets(frame, ids);
    KeepSpare(std::move(frame));
    return step;
  }
  frame.parent = from;
  frame.skip_checked = geometry.skip_checked;
  frame.walk_region = geometry.walk_own_cell ? *geometry.cell : region;
  frame.order.assign(geometry.neighbors.begin(), geometry.neighbors.end());
  // A joined robot always has a parent, so Advance ends in a visit or a return.
  return *Advance(Store(key, std::move(frame)), ids);
}

std::optional<WalkStep> ExchangeWalk::Advance(Frames::iterator at, std::vector<std::int32_t>* ids) {
  Frame& frame = at->second;
  while (frame.next < frame.order.size()) {
    const std::int32_t k = frame.order[frame.next++];
    // "skipping any robots already added", and with skip_checked those already turned down.
    if (k == self_ || ids::Contains(frame.found, k) || ids::Contains(frame.checked, k)) continue;
    frame.waiting_on = k;
    AppendSets(frame, ids);
    return WalkStep{.visit = true, .to = k, .found = frame.found.size()};
  }
  std::optional<WalkStep> out;
  if (frame.parent == messages::kNoRobot) {
    results_[at->first] = std::move(frame.found);
  } else {
    out = WalkStep{.visit = false, .to = frame.parent, .found = frame.found.size()};
    AppendSets(frame, ids);
  }
  KeepSpare(std::move(frame));
  frames_.erase(at);
  return out;
}

ExchangeWalk::Frames::iterator ExchangeWalk::FrameOf(std::int64_t key) {
  const auto it = FirstAtOrAfter(frames_, key);
  return it != frames_.end() && it->first == key ? it : frames_.end();
}

ExchangeWalk::Frames::iterator ExchangeWalk::Store(std::int64_t key, Frame frame) {
  const auto it = FirstAtOrAfter(frames_, key);
  if (it != frames_.end() && it->first == key) {
    std::swap(it->second, frame);
    KeepSpare(std::move(frame));
    return it;
  }
  return frames_.emplace(it, key, std::move(frame));
}

ExchangeWalk::Frame ExchangeWalk::TakeFrame() {
  if (spares_.frames.empty()) return Frame{};
  Frame frame = std::move(spares_.frames.back());
  spares_.frames.pop_back();
  return frame;
}

void ExchangeWalk::KeepSpare(Frame frame) {
  // A few suffice: a robot serves a few walks at once.
  constexpr std::size_t kMaxSpares = 32;
  if (spares_.frames.size() >= kMaxSpares) return;
  frame.parent = messages::kNoRobot;
  frame.walk_region.clear();
  frame.found.clear();
  frame.checked.clear();
  frame.order.clear();
  frame.skip_checked = false;
  frame.next = 0;
  frame.waiting_on = messages::kNoRobot;
  spares_.frames.push_back(std::move(frame));
}

std::optional<WalkMessage> ExchangeWalk::ToMessage(std::int64_t key, const std::optional<WalkStep>& step,
                                                   const std::vector<std::int32_t>& ids) const {
  if (!step) return std::nullopt;
  const auto split = ids.begin() + static_cast<std::ptrdiff_t>(step->found);
  WalkMessage m{.visit = step->visit, .to = step->to, .found = {ids.begin(), split}, .region = {}, .checked = {split, ids.end()}};
  if (step->visit) {
    const auto it = FirstAtOrAfter(frames_, key);
    m.region = it->second.walk_region;
  }
  return m;
}

std::optional<std::vector<std::int32_t>> ExchangeWalk::result(std::int64_t key) const {
  const auto it = results_.find(key);
  if (it == results_.end()) return std::nullopt;
  return it->second;
}

void ExchangeWalk::ForgetResultsBefore(std::int64_t key) { results_.erase(results_.begin(), results_.lower_bound(key)); }

std::size_t ExchangeWalk::AbandonBefore(std::int64_t key) {
  const auto end = FirstAtOrAfter(frames_, key);
  const auto count = static_cast<std::size_t>(std::distance(frames_.begin(), end));
  frames_.erase(frames_.begin(), end);
  return count;
}

std::vector<std::int32_t> ExchangeWalk::waiting_on() const {
  std::vector<std::int32_t> peers;
  for (const auto& [key, frame] : frames_) {
    if (frame.waiting_on != messages::kNoRobot) peers.push_back(frame.waiting_on);
  }
  return ids::Canonical(std::move(peers));
}

void ExchangeWalk::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(self_);
  w.U32(static_cast<std::uint32_t>(frames_.size()));
  for (const auto& [key, frame] : frames_) {
    w.U64(static_cast<std::uint64_t>(key));
    w.I32(frame.parent);
    w.I32List(frame.found);
    w.I32List(frame.checked);
    w.U8(frame.skip_checked ? 1 : 0);
    w.I32List(frame.order);
    w.U32(static_cast<std::uint32_t>(frame.next));
    w.I32(frame.waiting_on);
    w.U32(static_cast<std::uint32_t>(frame.walk_region.size()));
    for (const geometry::Vec2& p : frame.walk_region) {
      w.F64(p.x());
      w.F64(p.y());
    }
  }
  w.U32(static_cast<std::uint32_t>(results_.size()));
  for (const auto& [key, found] : results_) {
    w.U64(static_cast<std::uint64_t>(key));
    w.I32List(found);
  }
}

}  // namespace cuvtrack::agent
