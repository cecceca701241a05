#pragma once
/// @file
/// Generated permutations for RapidCheck properties that claim order does not matter.

#include <cstddef>
#include <utility>
#include <vector>

#include <rapidcheck.h>

namespace cuvtrack::test_support {

/// A random permutation of `values`, by Fisher–Yates with generated indices, so that a failing
/// case shrinks towards the identity. Call inside a property only.
template <class T>
[[nodiscard]] std::vector<T> Shuffled(std::vector<T> values) {
  for (std::size_t k = values.size(); k > 1; --k) {
    const auto j = static_cast<std::size_t>(*rc::gen::inRange<std::size_t>(0, k));
    std::swap(values[k - 1], values[j]);
  }
  return values;
}

}  // namespace cuvtrack::test_support
