#include "harness/network/deadlock.h"

#include <algorithm>
#include <map>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/depth_first_search.hpp>

namespace cuvtrack::network {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;
using Edge = boost::graph_traits<Graph>::edge_descriptor;

// Records DFS tree parents and the first back edge (which closes a cycle).
class CycleRecorder : public boost::default_dfs_visitor {
 public:
  CycleRecorder(std::vector<Vertex>* parent, std::optional<Edge>* back) : parent_(parent), back_(back) {}
  void tree_edge(Edge e, const Graph& g) const { (*parent_)[boost::target(e, g)] = boost::source(e, g); }
  void back_edge(Edge e, const Graph&) const {
    if (!*back_) *back_ = e;
  }

 private:
  std::vector<Vertex>* parent_;
  std::optional<Edge>* back_;
};

std::vector<int> FindCycle(const Graph& graph, const std::vector<int>& ids) {
  const std::size_t n = boost::num_vertices(graph);
  std::vector<Vertex> parent(n);
  for (std::size_t v = 0; v < n; ++v) parent[v] = v;
  std::optional<Edge> back;
  std::vector<boost::default_color_type> colors(n);
  boost::depth_first_search(graph, boost::visitor(CycleRecorder(&parent, &back))
                                       .color_map(boost::make_iterator_property_map(colors.begin(), boost::get(boost::vertex_index, graph))));
  if (!back) return {};
  // The back edge u → v closes the tree path v → … → u.
  const Vertex u = boost::source(*back, graph);
  const Vertex v = boost::target(*back, graph);
  std::vector<int> cycle;
  for (Vertex w = u; w != v; w = parent[w]) cycle.push_back(ids[w]);
  cycle.push_back(ids[v]);
  std::reverse(cycle.begin(), cycle.end());
  std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
  return cycle;
}

}  // namespace

std::optional<Deadlock> FindDeadlock(const World& world) {
  if (!world.Quiescent()) return std::nullopt;
  // Checked at the end of every explored schedule, which nearly always finishes: nothing
  // is built for a team that did.
  if (std::all_of(world.agents().begin(), world.agents().end(), [](const auto& a) { return a->finished(); })) return std::nullopt;
  Deadlock deadlock;
  std::vector<int> ids;
  std::map<int, Vertex> vertex_of;
  for (const auto& a : world.agents()) {
    vertex_of[a->id()] = ids.size();
    ids.push_back(a->id());
    if (!a->finished()) deadlock.unfinished.push_back(a->id());
  }
  if (deadlock.unfinished.empty()) return std::nullopt;
  Graph graph(ids.size());
  for (const auto& a : world.agents()) {
    for (const agent::Wait& w : a->waiting_for()) {
      deadlock.waits.push_back(WaitEdge{a->id(), w});
      const auto it = vertex_of.find(w.peer);
      if (it != vertex_of.end()) boost::add_edge(vertex_of[a->id()], it->second, graph);
    }
  }
  deadlock.cycle = FindCycle(graph, ids);
  return deadlock;
}

}  // namespace cuvtrack::network
