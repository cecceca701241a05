#pragma once
/// @file
/// FindExgSet (Alg. 3) as a distributed protocol: a depth-first walk that carries the set found
/// so far from robot to robot.
///
/// A kExgVisit(session, region S, ids = set so far) asks robot i to test C_i ∩ S ≠ ∅. If it
/// does not meet S, or i is already in the set, i answers kExgReturn(set) at once. Otherwise i
/// adds itself and visits its neighbours one at a time (waiting for each kExgReturn), then
/// returns the enlarged set to whoever visited it. The robot whose id is the session starts
/// the walk and ends with the result. Walks of different sessions interleave freely.
///
/// Variants (the region carried on, and which neighbours are walked):
///  - kPaper: Alg. 3 as printed: line 8 recurses with C_i in place of S, over Voronoi
///    neighbours. Gathers robots that meet C_i but not S, and can miss robots.
///  - kPaperFixedRegion: S is carried on, but still over Voronoi neighbours only (what the
///    text of Sec. 4.1 describes). Can miss a robot whose CUV cell reaches S across
///    non-neighbours' Voronoi cells (Thm. 1 is false).
///  - kExact: S is carried on, over the overlap graph of CUV cells. Exact: for x, y ∈ S the
///    cells meeting the segment [x, y] ⊂ S cover it, so the robots meeting S are connected
///    in that graph.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/agent/agent.h"
#include "core/agent/exchange_walk.h"
#include "core/geometry/types.h"

namespace cuvtrack::agent {

/// Which version of Alg. 3 to run.
enum class ExgVariant : std::uint8_t { kExact = 0, kPaper = 1, kPaperFixedRegion = 2 };

/// What one robot knows.
struct ExchangeSetConfig {
  int id = 0;
  geometry::Polygon cell;                  ///< C_i.
  std::vector<std::int32_t> neighbors;     ///< Walked neighbours (overlap or Voronoi), any order.
  std::optional<geometry::Polygon> region; ///< S, when this robot looks for its exchange set.
  ExgVariant variant = ExgVariant::kExact;
};

/// One robot running FindExgSet.
class ExchangeSetAgent final : public Agent {
 public:
  /// Throws std::invalid_argument when the neighbours contain the robot itself.
  explicit ExchangeSetAgent(ExchangeSetConfig config);

  [[nodiscard]] int id() const override { return config_.id; }
  [[nodiscard]] Outbox OnStart() override;
  [[nodiscard]] Outbox OnMessage(const messages::Message& message) override;
  [[nodiscard]] std::vector<Wait> waiting_for() const override;
  [[nodiscard]] bool finished() const override;
  [[nodiscard]] std::unique_ptr<Agent> Clone() const override { return std::make_unique<ExchangeSetAgent>(*this); }
  void AppendState(std::string* out) const override;

  /// E_r(S) found by this robot's own walk (ascending); nullopt until the walk ends or when
  /// this robot has no region.
  [[nodiscard]] const std::optional<std::vector<std::int32_t>>& result() const { return result_; }
  /// The configuration.
  [[nodiscard]] const ExchangeSetConfig& config() const { return config_; }

 private:
  [[nodiscard]] WalkGeometry Geometry() const;
  // The walk's next message as a kExgVisit / kExgReturn of `session`.
  [[nodiscard]] Outbox Send(std::int32_t session, std::optional<WalkMessage> step) const;

  ExchangeSetConfig config_;
  bool started_ = false;
  ExchangeWalk walk_;
  std::optional<std::vector<std::int32_t>> result_;
};

}  // namespace cuvtrack::agent
