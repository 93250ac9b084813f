// Cul-de-sacs: the dead ends of a layout and the chain of nodes leading to
// each, up to its mouth (the first node with a third neighbour). A node holds
// one AGV, so two AGVs never pass inside one, whatever the lanes: an AGV
// driving in while another is inside, or waiting at the mouth for one inside,
// closes the only way out (a swap nobody can back out of when the mouth lies
// on a one-way aisle with traffic queued behind). The engine therefore admits
// an AGV bound for a bay (a cul-de-sac of one node: the paper's halt pockets,
// doors, park spots, chargers) onto its mouth only while the bay is empty
// (SimulationConfig::cul_de_sac_admission_max_nodes, docs/engine.md "Bays").
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <vector>

namespace agvsim {

struct CulDeSac {
  std::vector<NodeIndex> nodes;  // the dead end first, then towards the mouth
  NodeIndex mouth = kNoNode;
};

struct CulDeSacs {
  static constexpr std::uint32_t kNone = static_cast<std::uint32_t>(-1);
  std::vector<CulDeSac> all;
  std::vector<std::uint32_t> of_node;  // index into `all`, kNone for nodes outside every one

  const CulDeSac* containing(NodeIndex n) const {
    return n < of_node.size() && of_node[n] != kNone ? &all[of_node[n]] : nullptr;
  }
};

// Every cul-de-sac an AGV can drive into and out of again. A dead end is a
// node with one neighbour, joined to it both ways; the chain runs back through
// nodes with exactly two neighbours, each joined both ways. A part of the
// layout that is a single line (no junction at either end) has no mouth and
// is left out, as are dead ends reached one way only.
CulDeSacs find_cul_de_sacs(const Layout& layout);

}  // namespace agvsim
