#pragma once
/// @file
/// A map keyed by robot id in one sorted vector: what a robot learns per epoch about its peers
/// (beacons, cells), a few dozen entries, mostly arriving in ascending id order. Iteration is
/// ascending by id, as std::map's, so whatever is built or encoded from it is the same; a
/// look-up is a binary search over contiguous memory, and an entry is no heap node.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cuvtrack::robot::internal {

/// Sorted (id, value) pairs with the part of std::map's interface a robot uses. `Key` is an
/// integer key (a robot id; a walk key for the walks passing through).
template <class V, class Key = std::int32_t>
class IdMap {
 public:
  using value_type = std::pair<Key, V>;
  using iterator = typename std::vector<value_type>::iterator;
  using const_iterator = typename std::vector<value_type>::const_iterator;

  [[nodiscard]] iterator begin() { return entries_.begin(); }
  [[nodiscard]] iterator end() { return entries_.end(); }
  [[nodiscard]] const_iterator begin() const { return entries_.begin(); }
  [[nodiscard]] const_iterator end() const { return entries_.end(); }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  void reserve(std::size_t n) { entries_.reserve(n); }

  [[nodiscard]] iterator find(Key id) {
    const iterator at = LowerBound(id);
    return at != entries_.end() && at->first == id ? at : entries_.end();
  }
  [[nodiscard]] const_iterator find(Key id) const {
    const const_iterator at = LowerBound(id);
    return at != entries_.end() && at->first == id ? at : entries_.end();
  }
  [[nodiscard]] bool contains(Key id) const { return find(id) != end(); }
  /// Throws std::out_of_range when `id` is absent.
  [[nodiscard]] const V& at(Key id) const {
    const const_iterator it = find(id);
    if (it == end()) throw std::out_of_range("IdMap::at: no entry for id " + std::to_string(id));
    return it->second;
  }
  /// Inserts (id, value) or overwrites the value of `id`; true when it inserted.
  template <class T>
  std::pair<iterator, bool> insert_or_assign(Key id, T&& value) {
    const iterator at = LowerBound(id);
    if (at != entries_.end() && at->first == id) {
      at->second = std::forward<T>(value);
      return {at, false};
    }
    return {entries_.emplace(at, id, std::forward<T>(value)), true};
  }
  /// Inserts (id, value) unless `id` is present; true when it inserted.
  template <class T>
  std::pair<iterator, bool> emplace(Key id, T&& value) {
    const iterator at = LowerBound(id);
    if (at != entries_.end() && at->first == id) return {at, false};
    return {entries_.emplace(at, id, std::forward<T>(value)), true};
  }
  /// The first entry whose id is not below `id`.
  [[nodiscard]] iterator lower_bound(Key id) { return LowerBound(id); }
  /// Removes the entries in [first, last).
  void erase(const_iterator first, const_iterator last) { entries_.erase(first, last); }
  /// Inserts every entry of `other` whose id is absent here (std::map::merge's result here).
  void InsertAbsent(const IdMap& other) {
    for (const value_type& e : other.entries_) emplace(e.first, e.second);
  }

 private:
  // The first entry with an id ≥ `id`; the end first, where ids mostly arrive.
  [[nodiscard]] iterator LowerBound(Key id) {
    if (entries_.empty() || entries_.back().first < id) return entries_.end();
    return std::lower_bound(entries_.begin(), entries_.end(), id, [](const value_type& e, Key k) { return e.first < k; });
  }
  [[nodiscard]] const_iterator LowerBound(Key id) const {
    if (entries_.empty() || entries_.back().first < id) return entries_.end();
    return std::lower_bound(entries_.begin(), entries_.end(), id, [](const value_type& e, Key k) { return e.first < k; });
  }

  std::vector<value_type> entries_;
};

}  // namespace cuvtrack::robot::internal
