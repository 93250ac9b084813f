// One job of `agvsim sweep`: a row of the sweep file run into a store. What
// it writes depends only on the row (its seed included), so the worker that
// runs it never shows in the results.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/io/sweep_file.hpp"
#include "agvsim/runner/run_spec.hpp"

namespace agvsim::cli {

// The RunSpec of a row: what `agvsim simulate` would be given for it, plus
// the row's job id as the label sweep_job.
RunSpec run_spec_for(const SweepJob& job);

// Classical policies: one run. Learners: `episodes` training episodes (one
// training_runs row) then one greedy evaluation run, as `agvsim experiment`.
// Throws (InputError, StoreError, std::invalid_argument...) for a job that
// cannot run: a missing layout, an unknown policy or dispatcher.
void run_sweep_job(const SweepJob& job, ResultStore& store);

}  // namespace agvsim::cli
