// The report views and their student_t table, private to the io library.
#pragma once

#include "sqlite_handle.hpp"

namespace agvsim {

// Creates or replaces the views policy_comparison, paired_comparison,
// task_results and training_curves and fills student_t, unless the file
// already holds them as this build writes them (so opening a current file
// to read it takes no write lock).
void create_report_views(const sqlite::Database& db);

}  // namespace agvsim
