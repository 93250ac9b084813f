// Reachability by breadth-first search (Moore, "The shortest path through a
// maze", 1959) and strong components after Tarjan ("Depth-first search and
// linear graph algorithms", SIAM J. Computing 1972), both from Boost.Graph;
// weak components by depth-first search on the undirected view.
#include "agvsim/graph/connectivity.hpp"

#include "boost_layout_view.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/reverse_graph.hpp>

#include <algorithm>
#include <cassert>

namespace agvsim {
namespace {

// Marks each vertex the search discovers.
class ReachedRecorder : public boost::default_bfs_visitor {
 public:
  explicit ReachedRecorder(std::vector<bool>& reached) : reached_(&reached) {}
  // A template so the same recorder serves the reversed graph (reaching()).
  template <class Vertex, class Graph>
  void discover_vertex(Vertex v, const Graph&) const {
    (*reached_)[v] = true;
  }

 private:
  std::vector<bool>* reached_;  // visitors are copied by value; all copies share one result
};

}  // namespace

std::vector<bool> reachable_from(const Layout& layout, std::span<const NodeIndex> sources) {
  const BoostLayoutView graph{&layout};
  std::vector<bool> reached(layout.node_count(), false);
  if (sources.empty()) return reached;
  assert(std::all_of(sources.begin(), sources.end(),
                     [&](NodeIndex s) { return s < layout.node_count(); }));
  std::vector<boost::default_color_type> colour(layout.node_count(), boost::white_color);
  boost::queue<BoostLayoutView::vertex_descriptor> queue;
  boost::breadth_first_search(
      graph, sources.begin(), sources.end(), queue, ReachedRecorder(reached),
      boost::make_iterator_property_map(colour.begin(), get(boost::vertex_index, graph)));
  return reached;
}

std::vector<bool> reaching(const Layout& layout, std::span<const NodeIndex> targets) {
  std::vector<bool> reached(layout.node_count(), false);
  if (targets.empty()) return reached;
  assert(std::all_of(targets.begin(), targets.end(),
                     [&](NodeIndex t) { return t < layout.node_count(); }));
  // Driving the reversed arcs from the targets finds every node that drives to one.
  const BoostLayoutView graph{&layout};
  const auto reversed = boost::make_reverse_graph(graph);
  std::vector<boost::default_color_type> colour(layout.node_count(), boost::white_color);
  boost::queue<BoostLayoutView::vertex_descriptor> queue;
  boost::breadth_first_search(
      reversed, targets.begin(), targets.end(), queue, ReachedRecorder(reached),
      boost::make_iterator_property_map(colour.begin(), get(boost::vertex_index, graph)));
  return reached;
}

std::vector<std::size_t> strong_component_of(const Layout& layout) {
  const BoostLayoutView graph{&layout};
  std::vector<std::size_t> component(layout.node_count(), 0);
  if (layout.node_count() == 0) return component;
  boost::strong_components(
      graph, boost::make_iterator_property_map(component.begin(), get(boost::vertex_index, graph)));
  return component;
}

std::size_t strong_component_count(const Layout& layout) {
  const auto component = strong_component_of(layout);
  if (component.empty()) return 0;
  return *std::max_element(component.begin(), component.end()) + 1;  // numbered from 0
}

std::size_t weak_component_count(const Layout& layout) {
  using UndirectedGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  UndirectedGraph undirected(layout.node_count());
  for (const auto& aisle : layout.aisles()) boost::add_edge(aisle.from, aisle.to, undirected);
  std::vector<std::size_t> component(layout.node_count(), 0);
  return static_cast<std::size_t>(boost::connected_components(
      undirected, boost::make_iterator_property_map(component.begin(),
                                                    boost::get(boost::vertex_index, undirected))));
}

ReachabilityCache::ReachabilityCache(const Layout& layout)
    : layout_(layout), component_(strong_component_of(layout)) {}

bool ReachabilityCache::reaches(NodeIndex from, NodeIndex to) {
  assert(from < layout_.node_count() && to < layout_.node_count());
  const std::size_t source_component = component_[from];
  if (source_component == component_[to]) return true;
  auto it = reached_by_component_.find(source_component);
  if (it == reached_by_component_.end()) {
    const NodeIndex sources[] = {from};
    it = reached_by_component_.emplace(source_component, reachable_from(layout_, sources)).first;
  }
  return it->second[to];
}

}  // namespace agvsim
