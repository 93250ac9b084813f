// The report's tables, read from the store's views (docs/sql.md) for the
// runs a ReportFilter selects: policies compared over seeds, paired
// differences on equal seeds, shift KPIs and training summaries. Energies
// are shown in kJ; cells hold rounded numbers, "" where the view has NULL.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"
#include "agvsim/reports/table.hpp"

#include <string>

namespace agvsim {

// A scenario as the reports name it: its name and the first 8 digits of its
// fingerprint, so two scenarios of one name read apart (runs of stores
// before schema version 6 have no fingerprint: the name alone), and for the
// runs of a batch that did not complete, that batch: "paper/tasks
// [f15db8c2] (interrupted batch 3)". Empty batch_id: pooled runs.
std::string scenario_label(const std::string& name, const std::string& key, const std::string& batch_id = {},
                           const std::string& batch_status = {});

// A batch's status as the reports label its runs: as stored, except a
// `running` batch whose process is gone (killed: nobody left to set its
// status), "running (process 123 on host gone)" (io/process_owner.hpp).
std::string shown_batch_status(const ResultStore& store, const std::string& batch_id, const std::string& status);

// One row per scenario, dispatcher and policy (view policy_comparison over
// the selected runs): means, sample standard deviations and 95% CI
// half-widths over the runs. Runs that did not finish are counted in the
// means and in the columns unfinished, gridlocked, gridlocks (mean episodes
// per run) and gridlock_s (mean time gridlocked per run). When a shift
// scenario is among the rows, the shift KPIs follow (orders per hour, lead
// time p50 and p95, kJ per order, utilisation and blocked share in %: mean,
// sd, CI; empty for scenarios without a shift). An interval over runs with
// one distinct outcome reads "1 outcome".
Table policy_comparison_table(const ResultStore& store, const ReportFilter& filter);

// One row per pair of policies a < b (by name) in a scenario and dispatcher
// that ran on equal seeds (view paired_comparison): mean a - b over the
// seeds, its sd and 95% CI half-width. A CI that excludes 0 is a difference
// the seeds support. With a shift scenario among the rows, the differences
// of kJ per order and orders per hour follow.
Table paired_comparison_table(const ResultStore& store, const ReportFilter& filter);

// One row per selected run that had a shift length (view shift_kpis).
Table shift_kpis_table(const ResultStore& store, const ReportFilter& filter);

// One row per training run (view training_curves): its policy must be among
// the filter's policies, and with a run filter it must be the training of a
// selected evaluation run (run_params key training_run).
Table training_summary_table(const ResultStore& store, const ReportFilter& filter);

}  // namespace agvsim
