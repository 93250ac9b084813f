// The SQL of the store's report views (docs/sql.md): policy_comparison and
// paired_comparison aggregate over runs, so a report that covers only some
// runs cannot filter the view's rows afterwards; it runs the same SELECT
// over its own selection instead. Every file the store opens holds the views
// as these functions write them with the condition "1" (every run).
#pragma once

#include <string>
#include <string_view>

namespace agvsim {

// `runs_condition` is an SQL condition on the columns of `runs`, pasted into
// the query once; it must be built by code, with every value a `?`
// parameter, never from user text. "1" selects every run.

// A scenario here is runs.scenario_key plus, for runs of a batch (an
// experiment or sweep) whose status is not 'completed', that batch: such
// runs are never pooled with others, and the rows name the batch
// (batch_id, batch_status; NULL for pooled runs).

// One row per (scenario, dispatcher, policy): runs, seeds, means, sample
// standard deviations and Student-t 95% CI half-widths (the student_t table),
// for shifts also of the shift KPIs (NULL without a shift). New columns go
// at the end: readers index the columns by position.
std::string policy_comparison_sql(std::string_view runs_condition = "1");

// One row per (scenario, dispatcher, policy_a, policy_b), a != b, over the
// seeds both policies ran: the differences a - b of energy and tasks
// completed, for shifts also of energy per order and orders per hour.
std::string paired_comparison_sql(std::string_view runs_condition = "1");

// Rows of the student_t table: t(0.975, df) for df = 1..kStudentTMaxDf; the
// views use the last row for more degrees of freedom (1.972 against the
// limit 1.960: slightly wide, never narrow).
inline constexpr int kStudentTMaxDf = 200;

}  // namespace agvsim
