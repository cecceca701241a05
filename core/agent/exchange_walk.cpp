#include "core/agent/exchange_walk.h"

#include <algorithm>
#include <stdexcept>

#include "core/agent/exchange_set.h"
#include "core/messages/wire.h"

namespace cuvtrack::agent {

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
  Frame frame;
  frame.walk_region = *region.kept;
  frame.skip_checked = geometry.skip_checked;
  if (region.meets) frame.found.push_back(self_);
  frame.order.assign(seeds.begin(), seeds.end());
  frame.order.insert(frame.order.end(), geometry.neighbors.begin(), geometry.neighbors.end());
  frames_[key] = std::move(frame);
  return Advance(key);
}

WalkMessage ExchangeWalk::OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found,
                                  const geometry::Polygon& region, const WalkGeometry& geometry,
                                  std::vector<std::int32_t> checked) {
  found = ids::Canonical(std::move(found));
  const bool joins = !ids::Contains(found, self_) && RegionMeetsCell(region, *geometry.cell);
  return Visit(key, from, std::move(found), joins, region, geometry, std::move(checked));
}

WalkMessage ExchangeWalk::OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found, DecidedRegion region,
                                  const WalkGeometry& geometry, std::vector<std::int32_t> checked) {
  if (geometry.walk_own_cell) throw std::invalid_argument("ExchangeWalk::OnVisit: a decided region walks on with S, not C_i");
  found = ids::Canonical(std::move(found));
  const bool joins = !ids::Contains(found, self_) && region.meets;
  return Visit(key, from, std::move(found), joins, *region.kept, geometry, std::move(checked));
}

WalkMessage ExchangeWalk::Visit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found, bool joins,
                                const geometry::Polygon& region, const WalkGeometry& geometry, std::vector<std::int32_t> checked) {
  checked = geometry.skip_checked ? ids::Canonical(std::move(checked)) : std::vector<std::int32_t>{};
  if (joins) ids::Insert(&found, self_);
  // Already walking this key (only possible with duplicated messages): answer at once.
  if (!joins || frames_.contains(key)) {
    if (!joins && geometry.skip_checked && !ids::Contains(found, self_)) ids::Insert(&checked, self_);
    return WalkMessage{.visit = false, .to = from, .found = std::move(found), .region = {}, .checked = std::move(checked)};
  }
  Frame frame;
  frame.parent = from;
  frame.skip_checked = geometry.skip_checked;
  frame.checked = std::move(checked);
  frame.walk_region = geometry.walk_own_cell ? *geometry.cell : region;
  frame.found = std::move(found);
  frame.order.assign(geometry.neighbors.begin(), geometry.neighbors.end());
  frames_[key] = std::move(frame);
  // A joined robot always has a parent, so Advance ends in a visit or a return.
  return *Advance(key);
}

std::optional<WalkMessage> ExchangeWalk::OnReturn(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found,
                                                  std::vector<std::int32_t> checked) {
  const auto it = frames_.find(key);
  if (it == frames_.end() || it->second.waiting_on != from) return std::nullopt;  // stale or duplicated
  it->second.found = ids::Canonical(std::move(found));
  if (it->second.skip_checked) it->second.checked = ids::Canonical(std::move(checked));
  it->second.waiting_on = messages::kNoRobot;
  return Advance(key);
}

std::optional<WalkMessage> ExchangeWalk::Advance(std::int64_t key) {
  Frame& frame = frames_.at(key);
  while (frame.next < frame.order.size()) {
    const std::int32_t k = frame.order[frame.next++];
    // "skipping any robots already added", and with skip_checked those already turned down.
    if (k == self_ || ids::Contains(frame.found, k) || ids::Contains(frame.checked, k)) continue;
    frame.waiting_on = k;
    return WalkMessage{.visit = true, .to = k, .found = frame.found, .region = frame.walk_region, .checked = frame.checked};
  }
  std::optional<WalkMessage> out;
  if (frame.parent == messages::kNoRobot) {
    results_[key] = std::move(frame.found);
  } else {
    out = WalkMessage{.visit = false, .to = frame.parent, .found = std::move(frame.found), .region = {}, .checked = std::move(frame.checked)};
  }
  frames_.erase(key);
  return out;
}

std::optional<std::vector<std::int32_t>> ExchangeWalk::result(std::int64_t key) const {
  const auto it = results_.find(key);
  if (it == results_.end()) return std::nullopt;
  return it->second;
}

void ExchangeWalk::ForgetResultsBefore(std::int64_t key) { results_.erase(results_.begin(), results_.lower_bound(key)); }

std::size_t ExchangeWalk::AbandonBefore(std::int64_t key) {
  const auto end = frames_.lower_bound(key);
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
