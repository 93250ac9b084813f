// The report's tables, read from the store's views (docs/sql.md) for the
// runs a ReportFilter selects: policies compared over seeds, paired
// differences on equal seeds, shift KPIs and training summaries. Energies
// are shown in kJ; cells hold rounded numbers, "" where the view has NULL.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"
#include "agvsim/reports/table.hpp"

namespace agvsim {

// One row per scenario, dispatcher and policy (view policy_comparison over
// the selected runs): means, sample standard deviations and 95% CI
// half-widths over the runs. Runs that did not finish are counted in the
// means and in the columns unfinished, gridlocked, gridlocks (mean episodes
// per run) and blocked_s (mean time gridlocked per run).
Table policy_comparison_table(const ResultStore& store, const ReportFilter& filter);

// One row per pair of policies a < b (by name) in a scenario and dispatcher
// that ran on equal seeds (view paired_comparison): mean a - b over the
// seeds, its sd and 95% CI half-width. A CI that excludes 0 is a difference
// the seeds support.
Table paired_comparison_table(const ResultStore& store, const ReportFilter& filter);

// One row per selected run that had a shift length (view shift_kpis).
Table shift_kpis_table(const ResultStore& store, const ReportFilter& filter);

// One row per training run (view training_curves): its policy must be among
// the filter's policies, and with a run filter it must be the training of a
// selected evaluation run (run_params key training_run).
Table training_summary_table(const ResultStore& store, const ReportFilter& filter);

}  // namespace agvsim
