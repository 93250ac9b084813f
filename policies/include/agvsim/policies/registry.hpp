// Creates routing policies by name, so the command line and sweeps can name them.
#pragma once

#include "agvsim/core/policy.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct PolicyInfo {
  std::string name;
  std::string summary;  // one line for `agvsim policies`
};

// Every policy the factory knows, in a stable order.
std::vector<PolicyInfo> list_policies();
// Throws std::invalid_argument naming the known policies when `name` is unknown.
std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& layout,
                                           std::uint64_t seed);

}  // namespace agvsim
