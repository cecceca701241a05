#include "core/agent/exchange_walk.h"

#include <deque>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::agent {
namespace {

using geometry::Polygon;
using geometry::Vec2;

Polygon Box(double x0, double x1) { return {Vec2(x0, 0), Vec2(x1, 0), Vec2(x1, 1), Vec2(x0, 1)}; }

// Robots 0..4 with cells [k, k+1] × [0, 1], every robot a neighbour of every other, and the
// walk region S = [0.1, 2.9] × [0, 1]: robots 0, 1 and 2 meet S, robots 3 and 4 do not, and
// each non-member neighbours all three members, so Alg. 3 as printed visits it from each.
struct WalkRun {
  std::vector<std::int32_t> result;
  std::map<std::int32_t, int> visits;  // receiver -> visits received
  int messages = 0;
};

WalkRun RunWalk(bool skip_checked) {
  constexpr int kRobots = 5;
  constexpr std::int64_t kKey = 7;
  std::vector<Polygon> cells;
  std::vector<std::vector<std::int32_t>> neighbors(kRobots);
  std::vector<ExchangeWalk> walks;
  for (std::int32_t k = 0; k < kRobots; ++k) {
    cells.push_back(Box(k, k + 1));
    walks.emplace_back(k);
    for (std::int32_t j = 0; j < kRobots; ++j) {
      if (j != k) neighbors[static_cast<std::size_t>(k)].push_back(j);
    }
  }
  auto geometry = [&](std::int32_t k) {
    const auto i = static_cast<std::size_t>(k);
    return WalkGeometry{.cell = &cells[i], .neighbors = neighbors[i], .walk_own_cell = false, .skip_checked = skip_checked};
  };
  const Polygon region = {Vec2(0.1, 0), Vec2(2.9, 0), Vec2(2.9, 1), Vec2(0.1, 1)};

  WalkRun run;
  std::deque<std::pair<std::int32_t, WalkMessage>> queue;  // (sender, message)
  std::optional<WalkMessage> first = walks[0].Start(kKey, region, geometry(0));
  if (first) queue.emplace_back(0, std::move(*first));
  while (!queue.empty()) {
    auto [from, message] = std::move(queue.front());
    queue.pop_front();
    ++run.messages;
    const std::int32_t to = message.to;
    ExchangeWalk& walk = walks[static_cast<std::size_t>(to)];
    if (message.visit) {
      ++run.visits[to];
      queue.emplace_back(to, walk.OnVisit(kKey, from, std::move(message.found), message.region, geometry(to),
                                          std::move(message.checked)));
    } else if (std::optional<WalkMessage> next = walk.OnReturn(kKey, from, std::move(message.found),
                                                                 std::move(message.checked))) {
      queue.emplace_back(to, std::move(*next));
    }
  }
  for (const ExchangeWalk& walk : walks) EXPECT_TRUE(walk.idle());
  if (const auto result = walks[0].result(kKey)) run.result = *result;
  return run;
}

TEST(ExchangeWalk, FindsTheRobotsWhoseCellsMeetTheRegion) {
  for (const bool skip_checked : {false, true}) {
    EXPECT_EQ(RunWalk(skip_checked).result, (std::vector<std::int32_t>{0, 1, 2})) << "skip_checked " << skip_checked;
  }
}

// The walk of the whole-robot agent carries the robots that turned a visit down and visits
// each robot at most once: 4 visits for 5 robots, one return each.
TEST(ExchangeWalk, SkippingCheckedRobotsVisitsEachRobotAtMostOnce) {
  const WalkRun run = RunWalk(/*skip_checked=*/true);
  for (const auto& [robot, count] : run.visits) EXPECT_EQ(count, 1) << "robot " << robot << " visited " << count << " times";
  EXPECT_EQ(run.visits.size(), 4u);
  EXPECT_EQ(run.messages, 8);
}

// Alg. 3 as printed re-visits a non-member from every member it neighbours: the case the
// option exists for, so the test above can tell the two apart.
TEST(ExchangeWalk, TheWalkAsPrintedRevisitsNonMembers) {
  const WalkRun run = RunWalk(/*skip_checked=*/false);
  EXPECT_EQ(run.visits.at(3), 3);
  EXPECT_EQ(run.visits.at(4), 3);
  EXPECT_GT(run.messages, 8);
}

}  // namespace
}  // namespace cuvtrack::agent
