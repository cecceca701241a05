#pragma once
/// @file
/// One robot's part of FindExgSet walks (Alg. 3), independent of how the walk's messages are
/// addressed: the exchange-set agent and the whole-robot agent both drive it.
///
/// A walk is a depth-first search that carries the set found so far from robot to robot. A
/// visit with region S asks robot i to test C_i ∩ S ≠ ∅ (RegionMeetsCell). If it does not
/// meet S, or i is already in the set, i returns the set at once. Otherwise i adds itself and
/// visits its neighbours one at a time, skipping those already in the set, waiting for each
/// return, then returns the enlarged set to whoever visited it. The origin ends with E(S).

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/agent/agent.h"
#include "core/geometry/types.h"

namespace cuvtrack::agent {

/// What a walk asks its robot to send: a visit (with the region walked) or a return.
struct WalkMessage {
  bool visit = true;                 ///< kExgVisit when true, kExgReturn otherwise.
  std::int32_t to = 0;               ///< Receiver.
  std::vector<std::int32_t> found;   ///< The set so far, ascending.
  geometry::Polygon region;          ///< The region passed on (visits only).
  /// Robots visited that did not join, ascending (WalkGeometry::skip_checked only).
  std::vector<std::int32_t> checked;
};

/// The robot's own geometry for one graph: its cell and the neighbours a walk visits.
struct WalkGeometry {
  const geometry::Polygon* cell = nullptr;     ///< C_i.
  std::span<const std::int32_t> neighbors;     ///< Ascending; never the robot itself.
  /// Alg. 3 as printed (line 8): walk on with C_i in place of S once i has joined.
  bool walk_own_cell = false;
  /// Carry the robots that were visited and did not join, and visit none of them again. A
  /// robot that misses S answers every visit the same way and walks no further, so skipping it
  /// loses nothing: E(S) is unchanged, and each robot is visited at most once per walk (Alg. 3
  /// re-visits a non-member from every member it neighbours).
  bool skip_checked = false;
};

/// S for a robot that tests C_i ∩ S ≠ ∅ itself: `meets` is that test's result, and `kept` the
/// form of S its frame keeps and AppendState encodes (any form S is a function of, such as the
/// compact form a visit carries: equal forms, equal S, so equal encodings still mean equal
/// states). Only for geometries without walk_own_cell.
struct DecidedRegion {
  const geometry::Polygon* kept = nullptr;
  bool meets = false;
};

/// The frames of the walks passing through one robot, keyed by a caller-chosen session key.
class ExchangeWalk {
 public:
  explicit ExchangeWalk(std::int32_t self) : self_(self) {}

  /// Starts this robot's own walk over `region` (the robot joins when its cell meets it).
  /// Returns the first visit, or nothing when the walk ended at once (then result() is set).
  [[nodiscard]] std::optional<WalkMessage> Start(std::int64_t key, const geometry::Polygon& region,
                                                 const WalkGeometry& geometry);
  /// Starts this robot's walk with extra first visits `seeds` (ascending) before its
  /// neighbours: robots known to meet S when the robot's own cell may not.
  [[nodiscard]] std::optional<WalkMessage> Start(std::int64_t key, const geometry::Polygon& region,
                                                 const WalkGeometry& geometry, std::span<const std::int32_t> seeds);
  /// Start with the test decided by the caller (DecidedRegion).
  [[nodiscard]] std::optional<WalkMessage> Start(std::int64_t key, DecidedRegion region, const WalkGeometry& geometry,
                                                 std::span<const std::int32_t> seeds);
  /// A visit from `from` carrying `found` and `region`.
  [[nodiscard]] WalkMessage OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found,
                                    const geometry::Polygon& region, const WalkGeometry& geometry,
                                    std::vector<std::int32_t> checked = {});
  /// A visit with the test decided by the caller (DecidedRegion; `meets` is read only when
  /// this robot is not in `found` yet).
  [[nodiscard]] WalkMessage OnVisit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found, DecidedRegion region,
                                    const WalkGeometry& geometry, std::vector<std::int32_t> checked = {});
  /// A return from `from`; nothing when it is stale or duplicated.
  [[nodiscard]] std::optional<WalkMessage> OnReturn(std::int64_t key, std::int32_t from,
                                                    std::vector<std::int32_t> found, std::vector<std::int32_t> checked = {});

  /// E(S) of this robot's own walk of `key`, once it ended.
  [[nodiscard]] std::optional<std::vector<std::int32_t>> result(std::int64_t key) const;
  /// Drops the results of walks whose key is below `key`.
  void ForgetResultsBefore(std::int64_t key);
  /// Abandons the walks in progress whose key is below `key` (their epoch ended degraded):
  /// their frames go, so a late return is stale. Returns how many were abandoned.
  std::size_t AbandonBefore(std::int64_t key);
  /// Robots this robot waits on for a return, ascending with repeats removed.
  [[nodiscard]] std::vector<std::int32_t> waiting_on() const;
  /// True when no walk is in progress here.
  [[nodiscard]] bool idle() const { return frames_.empty(); }
  /// Canonical encoding of the state.
  void AppendState(std::string* out) const;

 private:
  struct Frame {
    std::int32_t parent = messages::kNoRobot;  // who visited us (kNoRobot for the origin)
    geometry::Polygon walk_region;
    std::vector<std::int32_t> found;
    std::vector<std::int32_t> checked;  // visited, did not join (skip_checked)
    std::vector<std::int32_t> order;  // whom to visit, in order
    bool skip_checked = false;
    std::size_t next = 0;
    std::int32_t waiting_on = messages::kNoRobot;
  };
  std::optional<WalkMessage> Advance(std::int64_t key);
  // OnVisit once `found` is canonical and `joins` decided.
  WalkMessage Visit(std::int64_t key, std::int32_t from, std::vector<std::int32_t> found, bool joins, const geometry::Polygon& region,
                    const WalkGeometry& geometry, std::vector<std::int32_t> checked);

  std::int32_t self_;
  std::map<std::int64_t, Frame> frames_;
  std::map<std::int64_t, std::vector<std::int32_t>> results_;
};

}  // namespace cuvtrack::agent
