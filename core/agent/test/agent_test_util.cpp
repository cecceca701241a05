#include "core/agent/test/agent_test_util.h"

#include <deque>
#include <stdexcept>

namespace cuvtrack::agent::testing {

int RunFifo(std::vector<std::unique_ptr<Agent>>& agents, int max_deliveries) {
  std::deque<messages::Message> queue;
  auto find = [&agents](int id) -> Agent& {
    for (auto& a : agents) {
      if (a->id() == id) return *a;
    }
    throw std::invalid_argument("no robot " + std::to_string(id));
  };
  for (auto& a : agents) {
    for (auto& m : a->OnStart()) queue.push_back(std::move(m));
  }
  int delivered = 0;
  while (!queue.empty() && delivered < max_deliveries) {
    const messages::Message m = std::move(queue.front());
    queue.pop_front();
    ++delivered;
    for (auto& out : find(m.to).OnMessage(m)) queue.push_back(std::move(out));
  }
  return delivered;
}

}  // namespace cuvtrack::agent::testing
