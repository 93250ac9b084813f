// Schema version 8 of the results store (docs/sql.md): the tight energy
// lower bound and the owner of a training run. Private to the io library.
#pragma once

#include <string_view>

namespace agvsim {

// runs.energy_lower_bound_tight_j is the turn-aware bound of core/
// turn_aware_lower_bound.hpp (NULL where it was not computed: runs of
// version 7). A training run records the process
// that owns it (pid, host), so a `running` row whose process is gone (a
// kill -9) is reported as interrupted; batches had the pid since version 7
// and get the host. Rows of version 7 have NULL hosts (and training runs
// NULL pids): their owner is unknown and they are shown as stored.
inline constexpr std::string_view kSchemaV8 = R"sql(
ALTER TABLE runs ADD COLUMN energy_lower_bound_tight_j REAL;
ALTER TABLE batches ADD COLUMN host TEXT;
ALTER TABLE training_runs ADD COLUMN pid INTEGER;
ALTER TABLE training_runs ADD COLUMN host TEXT;
)sql";

}  // namespace agvsim
