#include "core/agent/exchange_walk.h"

#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/agent/exchange_set.h"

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

// A robot that decides C_i ∩ S ≠ ∅ itself and keeps S in another form sends what the walk
// over S itself sends, and its state encodes the kept form.
TEST(ExchangeWalk, ADecidedRegionWalksAsTheRegionItselfAndEncodesTheKeptForm) {
  constexpr std::int64_t kKey = 3;
  const std::vector<Polygon> cells = {Box(0, 1), Box(1, 2), Box(5, 6)};
  const std::vector<std::vector<std::int32_t>> neighbors = {{1, 2}, {0, 2}, {0, 1}};
  const Polygon region = {Vec2(0.1, 0), Vec2(1.5, 0), Vec2(1.5, 1), Vec2(0.1, 1)};
  const Polygon kept = {Vec2(9, 9), Vec2(10, 9), Vec2(9, 10)};  // stands for S
  const auto geometry = [&](std::size_t k) {
    return WalkGeometry{.cell = &cells[k], .neighbors = neighbors[k], .walk_own_cell = false, .skip_checked = true};
  };
  const auto decided = [&](std::size_t k) { return DecidedRegion{.kept = &kept, .meets = RegionMeetsCell(region, cells[k])}; };
  const auto same = [](const WalkMessage& a, const WalkMessage& b) {
    EXPECT_EQ(a.visit, b.visit);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.found, b.found);
    EXPECT_EQ(a.checked, b.checked);
  };
  std::vector<ExchangeWalk> plain = {ExchangeWalk(0), ExchangeWalk(1), ExchangeWalk(2)};
  std::vector<ExchangeWalk> mapped = plain;
  const std::optional<WalkMessage> p0 = plain[0].Start(kKey, region, geometry(0));
  const std::optional<WalkMessage> m0 = mapped[0].Start(kKey, decided(0), geometry(0), {});
  ASSERT_TRUE(p0 && m0);
  same(*p0, *m0);
  {
    const Polygon other_form = {Vec2(9, 9), Vec2(11, 9), Vec2(9, 10)};
    ExchangeWalk other(0);
    (void)other.Start(kKey, DecidedRegion{.kept = &other_form, .meets = decided(0).meets}, geometry(0), {});
    ExchangeWalk same_form(0);
    (void)same_form.Start(kKey, decided(0), geometry(0), {});
    std::string a, b, c;
    mapped[0].AppendState(&a);
    other.AppendState(&b);
    same_form.AppendState(&c);
    EXPECT_NE(a, b);
    EXPECT_EQ(a, c);
  }
  ASSERT_EQ(p0->to, 1);
  const WalkMessage p1 = plain[1].OnVisit(kKey, 0, p0->found, region, geometry(1), p0->checked);
  const WalkMessage m1 = mapped[1].OnVisit(kKey, 0, m0->found, decided(1), geometry(1), m0->checked);
  same(p1, m1);
  ASSERT_TRUE(p1.visit);  // robot 1 joined and walks on to robot 2, which turns it down
  const WalkMessage p2 = plain[2].OnVisit(kKey, 1, p1.found, region, geometry(2), p1.checked);
  const WalkMessage m2 = mapped[2].OnVisit(kKey, 1, m1.found, decided(2), geometry(2), m1.checked);
  same(p2, m2);
  EXPECT_EQ(m2.checked, (std::vector<std::int32_t>{2}));
  WalkGeometry own = geometry(1);
  own.walk_own_cell = true;
  EXPECT_THROW((void)ExchangeWalk(1).OnVisit(kKey, 0, {0}, decided(1), own), std::invalid_argument);
}

TEST(ExchangeWalk, AppendCanonicalAppendsTheSortedDistinctIds) {
  std::vector<std::int32_t> out = {9, 7};
  AppendCanonical(std::vector<std::int32_t>{5, 2, 5, 3}, &out);
  EXPECT_EQ(out, (std::vector<std::int32_t>{9, 7, 2, 3, 5}));
  AppendCanonical(std::vector<std::int32_t>{1, 4}, &out);
  EXPECT_EQ(out, (std::vector<std::int32_t>{9, 7, 2, 3, 5, 1, 4}));
  AppendCanonical(std::vector<std::int32_t>{}, &out);
  EXPECT_EQ(out.size(), 7u);
}

// The steps a robot writes into its message's ids (the *Into calls) are the WalkMessages'
// steps, and the states match after every step, also when frames of earlier walks are reused
// (walk after walk on the same robots) and the sets arrive out of order.
// Robots 0..n−1 with cells [k, k+1] × [0, 1], each listing all the others, highest first.
struct Row {
  std::vector<Polygon> cells;
  std::vector<std::vector<std::int32_t>> neighbors;
  explicit Row(int n) : neighbors(static_cast<std::size_t>(n)) {
    for (std::int32_t k = 0; k < n; ++k) {
      cells.push_back(Box(k, k + 1));
      for (std::int32_t j = n - 1; j >= 0; --j) {
        if (j != k) neighbors[static_cast<std::size_t>(k)].push_back(j);
      }
    }
  }
  [[nodiscard]] WalkGeometry geometry(std::int32_t k) const {
    const auto i = static_cast<std::size_t>(k);
    return WalkGeometry{.cell = &cells[i], .neighbors = neighbors[i], .walk_own_cell = false, .skip_checked = true};
  }
};

TEST(ExchangeWalk, StepsWrittenIntoIdsAreTheMessagesSteps) {
  constexpr int kRobots = 5;
  const Row row(kRobots);
  const auto& cells = row.cells;
  const auto geometry = [&](std::int32_t k) { return row.geometry(k); };
  std::vector<ExchangeWalk> reused;
  for (std::int32_t k = 0; k < kRobots; ++k) reused.emplace_back(k);
  const std::vector<Polygon> regions = {{Vec2(0.1, 0), Vec2(2.9, 0), Vec2(2.9, 1), Vec2(0.1, 1)},
                                        {Vec2(1.5, 0), Vec2(4.5, 0), Vec2(4.5, 1), Vec2(1.5, 1)}};
  for (std::int64_t key = 0; key < 2; ++key) {
    const Polygon& region = regions[static_cast<std::size_t>(key)];
    const auto decided = [&](std::int32_t k) {
      return DecidedRegion{.kept = &region, .meets = RegionMeetsCell(region, cells[static_cast<std::size_t>(k)])};
    };
    std::vector<ExchangeWalk> fresh;
    for (std::int32_t k = 0; k < kRobots; ++k) fresh.emplace_back(k);
    std::vector<std::int32_t> ids;
    std::optional<WalkStep> step = reused[0].StartInto(key, decided(0), geometry(0), {}, &ids);
    std::optional<WalkMessage> message = fresh[0].Start(key, decided(0), geometry(0), {});
    std::int32_t from = 0;
    int steps = 0;
    while (message) {
      ASSERT_TRUE(step.has_value());
      ASSERT_EQ(step->visit, message->visit);
      ASSERT_EQ(step->to, message->to);
      const auto split = ids.begin() + static_cast<std::ptrdiff_t>(step->found);
      ASSERT_EQ(std::vector<std::int32_t>(ids.begin(), split), message->found);
      ASSERT_EQ(std::vector<std::int32_t>(split, ids.end()), message->checked);
      const std::int32_t to = message->to;
      // Sets arrive reversed: the receiver sorts them.
      std::vector<std::int32_t> found(message->found.rbegin(), message->found.rend());
      std::vector<std::int32_t> checked(message->checked.rbegin(), message->checked.rend());
      std::vector<std::int32_t> next;
      if (message->visit) {
        step = reused[static_cast<std::size_t>(to)].OnVisitInto(key, from, found, decided(to), geometry(to), checked, &next);
        message = fresh[static_cast<std::size_t>(to)].OnVisit(key, from, found, decided(to), geometry(to), checked);
      } else {
        step = reused[static_cast<std::size_t>(to)].OnReturnInto(key, from, found, checked, &next);
        message = fresh[static_cast<std::size_t>(to)].OnReturn(key, from, found, checked);
      }
      ids = std::move(next);
      from = to;
      ++steps;
      std::string a, b;
      reused[static_cast<std::size_t>(to)].AppendState(&a);
      fresh[static_cast<std::size_t>(to)].AppendState(&b);
      // Only the origin holds more than a fresh robot: the first walk's result.
      if (key == 0 || to != 0) EXPECT_EQ(a, b) << "walk " << key << " step " << steps;
    }
    EXPECT_FALSE(step.has_value());
    EXPECT_GT(steps, 2);
    EXPECT_EQ(reused[0].result(key), fresh[0].result(key));
    EXPECT_TRUE(reused[0].ended(key));
    for (const ExchangeWalk& walk : reused) EXPECT_TRUE(walk.idle());
  }
}

}  // namespace
}  // namespace cuvtrack::agent
