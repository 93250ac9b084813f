// The cul-de-sac finder (cul_de_sacs.hpp): walks over neighbour sets, since a
// node holds one AGV however many lanes or aisles join two nodes.
#include "agvsim/graph/cul_de_sacs.hpp"

#include <algorithm>

namespace agvsim {
namespace {

struct Neighbours {
  // Distinct neighbours of each node, and whether each is joined both ways.
  std::vector<std::vector<NodeIndex>> of;
  std::vector<std::vector<bool>> both_ways;
};

Neighbours neighbours_of(const Layout& layout) {
  Neighbours nb;
  nb.of.resize(layout.node_count());
  nb.both_ways.resize(layout.node_count());
  std::vector<std::vector<std::uint8_t>> ways(layout.node_count());  // bit 0 out, bit 1 in
  const auto add = [&](NodeIndex n, NodeIndex other, std::uint8_t bit) {
    auto& list = nb.of[n];
    const auto it = std::find(list.begin(), list.end(), other);
    if (it == list.end()) {
      list.push_back(other);
      ways[n].push_back(bit);
    } else {
      ways[n][static_cast<std::size_t>(it - list.begin())] |= bit;
    }
  };
  for (const Aisle& a : layout.aisles()) {
    if (a.from == a.to) continue;
    add(a.from, a.to, 1);
    add(a.to, a.from, 2);
    if (a.direction == AisleDirection::both) {
      add(a.to, a.from, 1);
      add(a.from, a.to, 2);
    }
  }
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    for (std::uint8_t w : ways[n]) nb.both_ways[n].push_back(w == 3);
  }
  return nb;
}

}  // namespace

CulDeSacs find_cul_de_sacs(const Layout& layout) {
  const Neighbours nb = neighbours_of(layout);
  CulDeSacs result;
  result.of_node.assign(layout.node_count(), CulDeSacs::kNone);
  for (NodeIndex end = 0; end < layout.node_count(); ++end) {
    if (nb.of[end].size() != 1 || !nb.both_ways[end][0]) continue;
    CulDeSac sac;
    sac.nodes.push_back(end);
    NodeIndex previous = end;
    NodeIndex next = nb.of[end][0];
    bool line = false;
    // Through two-neighbour nodes joined both ways; a chain from a dead end
    // never meets a node twice, so the walk ends.
    while (nb.of[next].size() <= 2) {
      if (nb.of[next].size() == 1) { line = true; break; }
      const std::size_t back = nb.of[next][0] == previous ? 0 : 1;
      if (!nb.both_ways[next][0] || !nb.both_ways[next][1]) break;  // one way on: a junction of sorts
      sac.nodes.push_back(next);
      previous = next;
      next = nb.of[next][1 - back];
    }
    if (line) continue;
    sac.mouth = next;
    const auto index = static_cast<std::uint32_t>(result.all.size());
    for (NodeIndex n : sac.nodes) result.of_node[n] = index;
    result.all.push_back(std::move(sac));
  }
  return result;
}

}  // namespace agvsim
