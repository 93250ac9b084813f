#include "agvsim/policies/registry.hpp"

#include <stdexcept>

namespace agvsim {

std::vector<PolicyInfo> list_policies() { return {}; }

std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& /*layout*/,
                                           std::uint64_t /*seed*/) {
  throw std::invalid_argument("unknown policy '" + std::string(name) + "'");
}

}  // namespace agvsim
