// stock.csv (node,capacity,fill): the units on each rack slot at the start of
// a shift, for RackStockConfig::slots. See docs/formats.md.
#pragma once

#include "agvsim/core/rack_stock.hpp"
#include "agvsim/graph/layout.hpp"

#include <string>
#include <unordered_map>

namespace agvsim {

// One entry per listed rack node (by node id, not alias). Throws InputError
// with every problem found: a node that is not a rack node id, a capacity that
// is not a whole number >= 0, a fill outside [0, capacity], a node listed twice.
std::unordered_map<NodeIndex, SlotStock> load_rack_stock(const std::string& path, const Layout& layout);

}  // namespace agvsim
