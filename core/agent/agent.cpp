#include "core/agent/agent.h"

#include <algorithm>
#include <stdexcept>

namespace cuvtrack::agent {
namespace ids {

bool Contains(std::span<const std::int32_t> set, std::int32_t id) { return std::binary_search(set.begin(), set.end(), id); }

bool Insert(std::vector<std::int32_t>* set, std::int32_t id) {
  const auto it = std::lower_bound(set->begin(), set->end(), id);
  if (it != set->end() && *it == id) return false;
  if (set->capacity() == 0) {
    // A copied agent's sets come without capacity: one allocation for the usual few ids
    // instead of a doubling series from one.
    const std::size_t at = static_cast<std::size_t>(it - set->begin());
    set->reserve(8);
    set->insert(set->begin() + static_cast<std::ptrdiff_t>(at), id);
    return true;
  }
  set->insert(it, id);
  return true;
}

bool Erase(std::vector<std::int32_t>* set, std::int32_t id) {
  const auto it = std::lower_bound(set->begin(), set->end(), id);
  if (it == set->end() || *it != id) return false;
  set->erase(it);
  return true;
}

std::vector<std::int32_t> Canonical(std::vector<std::int32_t> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

}  // namespace ids

messages::Message MakeMessage(messages::Kind kind, int from, int to, int session, std::vector<std::int32_t> ids,
                              geometry::Polygon region) {
  messages::Message m;
  m.kind = kind;
  m.from = from;
  m.to = to;
  m.session = session;
  m.ids = std::move(ids);
  m.region = std::move(region);
  return m;
}

void CheckAddressedTo(const messages::Message& message, int self) {
  if (message.to != self) {
    throw std::invalid_argument("message for robot " + std::to_string(message.to) + " delivered to robot " +
                                std::to_string(self));
  }
}

}  // namespace cuvtrack::agent
