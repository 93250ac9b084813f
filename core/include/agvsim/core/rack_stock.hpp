// Stock on the rack slots (rack nodes): a delivered order adds a unit to its
// drop-off slot, a transported order takes one from its pickup slot, a
// relocation moves one. An order is checked when it is released against what
// is on the shelf minus what earlier orders have already promised away (and
// the free room minus what is already on its way in); an order that cannot
// be served is refused with the reason rather than run.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace agvsim {

struct SlotStock {
  int capacity = 0;  // units the slot holds
  int fill = 0;      // units in it at the start
};

struct RackStockConfig {
  bool enabled = true;
  int default_capacity = 10;  // every rack slot not listed in `slots`
  int default_fill = 5;
  std::unordered_map<NodeIndex, SlotStock> slots;  // per-slot values (stock.csv)
};

class RackStock {
 public:
  RackStock(const Layout& layout, const RackStockConfig& config);

  bool tracks(NodeIndex node) const;  // a rack slot, with stock enabled
  int fill(NodeIndex node) const;
  int capacity(NodeIndex node) const;
  // Units that can still be promised to a pick / room still free for a drop.
  int pickable(NodeIndex node) const;
  int room(NodeIndex node) const;

  // Among candidates, the first that an order can pick from (resp. drop to);
  // an untracked node always qualifies. Unset when none does: `why` then says why.
  std::optional<NodeIndex> choose_pickup(const std::vector<NodeIndex>& candidates, const Layout& layout,
                                         std::string& why) const;
  std::optional<NodeIndex> choose_dropoff(const std::vector<NodeIndex>& candidates, const Layout& layout,
                                          std::string& why) const;

  // Promise a unit out of / room in a slot (at release), then take it out /
  // put it in (at loading / unloading). Untracked nodes are ignored.
  void promise_pick(NodeIndex node);
  void promise_drop(NodeIndex node);
  void pick(NodeIndex node);
  void drop(NodeIndex node);

 private:
  struct Slot {
    int capacity = 0;
    int fill = 0;
    int promised_out = 0;
    int promised_in = 0;
  };
  bool enabled_ = true;
  std::unordered_map<NodeIndex, Slot> slots_;
};

}  // namespace agvsim
