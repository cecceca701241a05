#include "core/robot/internal/id_map.h"

#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::robot::internal {
namespace {

template <class V>
std::vector<std::pair<std::int32_t, V>> Entries(const IdMap<V>& m) {
  return {m.begin(), m.end()};
}

template <class V>
std::vector<std::pair<std::int32_t, V>> Entries(const std::map<std::int32_t, V>& m) {
  return {m.begin(), m.end()};
}

// Random insertions, overwrites and look-ups, ids mostly ascending (as beacons arrive) and
// sometimes anywhere: the same answers, and the same ascending entries, as std::map.
TEST(IdMap, BehavesAsAStdMapUnderRandomOperations) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 200; ++round) {
    IdMap<int> flat;
    std::map<std::int32_t, int> reference;
    std::int32_t next = 0;
    for (int op = 0; op < 60; ++op) {
      const std::uint64_t draw = rng();
      const auto id = static_cast<std::int32_t>(draw % 4 == 0 ? (draw >> 8) % 50 : next++);
      const int value = static_cast<int>((draw >> 16) % 1000);
      switch ((draw >> 32) % 3) {
        case 0: {
          const auto [at, inserted] = flat.insert_or_assign(id, value);
          const auto [ref_at, ref_inserted] = reference.insert_or_assign(id, value);
          EXPECT_EQ(inserted, ref_inserted);
          EXPECT_EQ(at->second, ref_at->second);
          break;
        }
        case 1: {
          const auto [at, inserted] = flat.emplace(id, value);
          const auto [ref_at, ref_inserted] = reference.emplace(id, value);
          EXPECT_EQ(inserted, ref_inserted);
          EXPECT_EQ(at->second, ref_at->second);
          break;
        }
        default:
          EXPECT_EQ(flat.contains(id), reference.contains(id));
          if (reference.contains(id)) {
            EXPECT_EQ(flat.at(id), reference.at(id));
            EXPECT_EQ(flat.find(id)->second, reference.find(id)->second);
          } else {
            EXPECT_TRUE(flat.find(id) == flat.end());
            EXPECT_THROW(static_cast<void>(flat.at(id)), std::out_of_range);
          }
      }
      ASSERT_EQ(flat.size(), reference.size());
    }
    EXPECT_EQ(Entries(flat), Entries(reference));
  }
}

// InsertAbsent is std::map::merge as seen from the target: the other's entries whose ids are
// new, the target's own values kept.
TEST(IdMap, InsertAbsentKeepsTheTargetsValues) {
  std::mt19937_64 rng(8);
  for (int round = 0; round < 100; ++round) {
    IdMap<int> a, b;
    std::map<std::int32_t, int> ra, rb;
    for (int k = 0; k < 20; ++k) {
      const auto id = static_cast<std::int32_t>(rng() % 30);
      const int value = static_cast<int>(rng() % 100);
      if (rng() % 2 == 0) {
        a.insert_or_assign(id, value);
        ra.insert_or_assign(id, value);
      } else {
        b.insert_or_assign(id, value);
        rb.insert_or_assign(id, value);
      }
    }
    a.InsertAbsent(b);
    ra.merge(rb);
    EXPECT_EQ(Entries(a), Entries(ra));
  }
}

// A walk's key is 64 bits wide: keys above 2^32 stay apart, and erasing a prefix (the walks of
// an epoch gone) keeps the later keys in ascending order.
TEST(IdMap, Int64KeysStayApartAndErasePrefixes) {
  IdMap<int, std::int64_t> flat;
  const std::int64_t high = std::int64_t{1} << 33;
  EXPECT_TRUE(flat.emplace(high + 1, 1).second);
  EXPECT_TRUE(flat.emplace(1, 2).second);
  EXPECT_TRUE(flat.emplace(high, 3).second);
  EXPECT_FALSE(flat.emplace(high, 4).second);
  EXPECT_EQ(flat.at(high), 3);
  EXPECT_EQ(flat.at(1), 2);
  flat.erase(flat.begin(), flat.lower_bound(high));
  const std::vector<std::pair<std::int64_t, int>> left(flat.begin(), flat.end());
  EXPECT_EQ(left, (std::vector<std::pair<std::int64_t, int>>{{high, 3}, {high + 1, 1}}));
  EXPECT_THROW((void)flat.at(1), std::out_of_range);
}

}  // namespace
}  // namespace cuvtrack::robot::internal
