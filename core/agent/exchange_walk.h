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
#include <utility>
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

/// What a walk asks its robot to send, with the ids appended to a list of the caller's (the
/// *Into calls): the set so far (ascending), then the checked robots (ascending). The same
/// step as a WalkMessage, without building its vectors: a robot writes the ids straight into
/// its message, and the region it passes on is its own to attach.
struct WalkStep {
  bool visit = true;       ///< kExgVisit when true, kExgReturn otherwise.
  std::int32_t to = 0;     ///< Receiver.
  std::size_t found = 0;   ///< How many of the appended ids are the set so far.
};

/// Appends the sorted, duplicate-free copy of `values` to `out`: the canonical set
/// (ids::Canonical) without a vector of its own.
void AppendCanonical(std::span<const std::int32_t> values, std::vector<std::int32_t>* out);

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

  /// Start with a decided region, the step's ids appended to `ids` (WalkStep).
  [[nodiscard]] std::optional<WalkStep> StartInto(std::int64_t key, DecidedRegion region, const WalkGeometry& geometry,
                                                  std::span<const std::int32_t> seeds, std::vector<std::int32_t>* ids);
  /// OnVisit with a decided region, the step's ids appended to `ids` (WalkStep).
  [[nodiscard]] WalkStep OnVisitInto(std::int64_t key, std::int32_t from, std::span<const std::int32_t> found,
                                     DecidedRegion region, const WalkGeometry& geometry,
                                     std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids);
  /// OnReturn, the step's ids appended to `ids` (WalkStep).
  [[nodiscard]] std::optional<WalkStep> OnReturnInto(std::int64_t key, std::int32_t from, std::span<const std::int32_t> found,
                                                     std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids);

  /// E(S) of this robot's own walk of `key`, once it ended.
  [[nodiscard]] std::optional<std::vector<std::int32_t>> result(std::int64_t key) const;
  /// True when this robot's own walk of `key` ended (result(key) is set), without copying E(S).
  [[nodiscard]] bool ended(std::int64_t key) const { return results_.contains(key); }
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
  using Frames = std::vector<std::pair<std::int64_t, Frame>>;
  // Frames no walk uses, their vectors' capacity kept for the next walks: scratch, not state,
  // so a copy of the walk starts without them.
  struct Spares {
    std::vector<Frame> frames;
    Spares() = default;
    Spares(const Spares& /*other*/) {}
    Spares& operator=(const Spares& /*other*/) { return *this; }
    Spares(Spares&&) noexcept = default;
    Spares& operator=(Spares&&) noexcept = default;
    ~Spares() = default;
  };
  // The frame of `key`, or frames_.end().
  [[nodiscard]] Frames::iterator FrameOf(std::int64_t key);
  // A frame with empty vectors (a spare one when there is one).
  [[nodiscard]] Frame TakeFrame();
  // Keeps `frame`'s vectors' capacity for a frame to come.
  void KeepSpare(Frame frame);
  // Stores `frame` as the frame of `key` (replacing one there) and returns its place.
  Frames::iterator Store(std::int64_t key, Frame frame);
  // Visits the next robot of the frame at `at`, or ends the frame (its result, or the return
  // to its parent); the step's ids appended to `ids`.
  std::optional<WalkStep> Advance(Frames::iterator at, std::vector<std::int32_t>* ids);
  // OnVisit once `frame` holds the canonical found and the visit's checked, and `joins` is decided.
  WalkStep Visit(std::int64_t key, std::int32_t from, Frame frame, bool joins, const geometry::Polygon& region,
                 const WalkGeometry& geometry, std::vector<std::int32_t>* ids);
  // A frame holding the canonical `found` and `checked` as given.
  [[nodiscard]] Frame VisitFrame(std::span<const std::int32_t> found, std::span<const std::int32_t> checked);
  // The WalkMessage of a step whose ids are `ids` (a visit's region is its frame's).
  [[nodiscard]] std::optional<WalkMessage> ToMessage(std::int64_t key, const std::optional<WalkStep>& step,
                                                     const std::vector<std::int32_t>& ids) const;

  std::int32_t self_;
  Frames frames_;  // ascending by key
  std::map<std::int64_t, std::vector<std::int32_t>> results_;
  Spares spares_;
};

}  // namespace cuvtrack::agent
