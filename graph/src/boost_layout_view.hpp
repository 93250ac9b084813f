// The layout's arc table seen as a Boost.Graph bidirectional graph (the
// IncidenceGraph, BidirectionalGraph and VertexListGraph concepts of Siek, Lee
// and Lumsdaine, "The Boost Graph Library", 2002), so graph/'s searches run
// Boost's algorithms on it directly. Private to graph/'s sources: the public
// layout.hpp stays free of Boost.
//
// Vertices are node indices; an edge is named by its tail, head and aisle
// (an aisle is driven at most once each way, so the three name one arc).
// Out- and in-edges come in the layout's arc order, the order Boost's
// adjacency_list used to give, so every search breaks ties as before.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <span>
#include <utility>

namespace agvsim {

struct LayoutArcRef {
  NodeIndex tail = kNoNode;
  NodeIndex head = kNoNode;
  AisleIndex aisle = kNoAisle;
  friend bool operator==(const LayoutArcRef&, const LayoutArcRef&) = default;
};

// Walks one node's out-arcs (Incoming = false) or in-arcs (true) as edges.
template <bool Incoming>
class LayoutArcIterator
    : public boost::iterator_facade<LayoutArcIterator<Incoming>, LayoutArcRef,
                                    boost::random_access_traversal_tag, LayoutArcRef> {
 public:
  LayoutArcIterator() = default;
  LayoutArcIterator(NodeIndex node, const Arc* arc) : node_(node), arc_(arc) {}

 private:
  friend class boost::iterator_core_access;
  LayoutArcRef dereference() const {
    return Incoming ? LayoutArcRef{arc_->to, node_, arc_->aisle}
                    : LayoutArcRef{node_, arc_->to, arc_->aisle};
  }
  bool equal(const LayoutArcIterator& other) const { return arc_ == other.arc_; }
  void increment() { ++arc_; }
  void decrement() { --arc_; }
  void advance(std::ptrdiff_t n) { arc_ += n; }
  std::ptrdiff_t distance_to(const LayoutArcIterator& other) const { return other.arc_ - arc_; }

  NodeIndex node_ = kNoNode;
  const Arc* arc_ = nullptr;
};

struct BoostLayoutTraversal : boost::bidirectional_graph_tag, boost::vertex_list_graph_tag {};

// A view, not a copy: the layout must outlive it and stay unchanged.
struct BoostLayoutView {
  using vertex_descriptor = std::size_t;
  using edge_descriptor = LayoutArcRef;
  using out_edge_iterator = LayoutArcIterator<false>;
  using in_edge_iterator = LayoutArcIterator<true>;
  using vertex_iterator = boost::counting_iterator<std::size_t>;
  using adjacency_iterator = void;
  using edge_iterator = void;
  using directed_category = boost::bidirectional_tag;
  using edge_parallel_category = boost::allow_parallel_edge_tag;
  using traversal_category = BoostLayoutTraversal;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;
  static vertex_descriptor null_vertex() { return kNoNode; }

  const Layout* layout = nullptr;
};

inline std::size_t source(const LayoutArcRef& e, const BoostLayoutView&) { return e.tail; }
inline std::size_t target(const LayoutArcRef& e, const BoostLayoutView&) { return e.head; }

inline std::pair<LayoutArcIterator<false>, LayoutArcIterator<false>> out_edges(
    std::size_t v, const BoostLayoutView& g) {
  const auto node = static_cast<NodeIndex>(v);
  const std::span<const Arc> arcs = g.layout->arcs_from(node);
  return {{node, arcs.data()}, {node, arcs.data() + arcs.size()}};
}

inline std::pair<LayoutArcIterator<true>, LayoutArcIterator<true>> in_edges(
    std::size_t v, const BoostLayoutView& g) {
  const auto node = static_cast<NodeIndex>(v);
  const std::span<const Arc> arcs = g.layout->arcs_into(node);
  return {{node, arcs.data()}, {node, arcs.data() + arcs.size()}};
}

inline std::size_t out_degree(std::size_t v, const BoostLayoutView& g) {
  return g.layout->arcs_from(static_cast<NodeIndex>(v)).size();
}
inline std::size_t in_degree(std::size_t v, const BoostLayoutView& g) {
  return g.layout->arcs_into(static_cast<NodeIndex>(v)).size();
}
inline std::size_t degree(std::size_t v, const BoostLayoutView& g) {
  return out_degree(v, g) + in_degree(v, g);
}

inline std::pair<boost::counting_iterator<std::size_t>, boost::counting_iterator<std::size_t>>
vertices(const BoostLayoutView& g) {
  return {boost::counting_iterator<std::size_t>(0),
          boost::counting_iterator<std::size_t>(g.layout->node_count())};
}
inline std::size_t num_vertices(const BoostLayoutView& g) { return g.layout->node_count(); }
inline std::size_t num_edges(const BoostLayoutView& g) { return g.layout->arc_count(); }

// Vertices are their own index, as with adjacency_list<vecS, vecS>.
inline boost::typed_identity_property_map<std::size_t> get(boost::vertex_index_t,
                                                           const BoostLayoutView&) {
  return {};
}

}  // namespace agvsim

namespace boost {
template <>
struct property_map<agvsim::BoostLayoutView, vertex_index_t> {
  using type = typed_identity_property_map<std::size_t>;
  using const_type = type;
};
}  // namespace boost
