// Schema version 9 of the results store (docs/sql.md): the capacity-aware
// energy bound. Private to the io library.
#pragma once

#include <string_view>

namespace agvsim {

// runs.energy_lower_bound_capacity_j is the bound of core/
// capacity_lower_bound.hpp: the tight bound plus the standing that shared
// service nodes (the paper's doors) force. NULL where it was not computed:
// runs of dynamic dispatch, and runs of version 8.
inline constexpr std::string_view kSchemaV9 = R"sql(
ALTER TABLE runs ADD COLUMN energy_lower_bound_capacity_j REAL;
)sql";

}  // namespace agvsim
