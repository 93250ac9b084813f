// `agvsim layout import` and `agvsim layout export`: layouts to and from the
// formats other warehouse tools write (VDA LIF, layout_exchange.cpp).
#pragma once

#include "command.hpp"

namespace agvsim::cli {

// Adds `import` and `export` under the `layout` command.
void add_layout_exchange_commands(CLI::App& layout, CommandActions& actions);

}  // namespace agvsim::cli
