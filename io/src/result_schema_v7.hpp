// Schema version 7 of the results store (docs/sql.md): batches (experiments
// and sweeps with an id and a status), undefined values as NULL, and the
// time an AGV stood broken apart from its halts. Private to the io library.
#pragma once

#include <string_view>

namespace agvsim {

// Runs of an experiment or a sweep carry its batch_id, so a batch that was
// interrupted (Ctrl-C, kill) is reported apart from a complete one instead
// of pooled with it; runs of `simulate` have none (NULL). agvs.broken_s is
// the time from a breakdown to the end of its repair, which halt_s used to
// include; runs of version 6 have NULL (not recorded). A run where no task
// finished has no makespan: NULL, where version 6 wrote 0.
inline constexpr std::string_view kSchemaV7 = R"sql(
CREATE TABLE batches (
  batch_id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('experiment', 'sweep')),
  name TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('running', 'completed', 'interrupted', 'failed')),
  planned_runs INTEGER NOT NULL,
  started_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  finished_at TEXT,
  pid INTEGER
) STRICT;
ALTER TABLE runs ADD COLUMN batch_id INTEGER REFERENCES batches(batch_id);
CREATE INDEX runs_batch ON runs(batch_id);
ALTER TABLE agvs ADD COLUMN broken_s REAL;
UPDATE runs SET makespan_s = NULL WHERE tasks_completed = 0;
)sql";

// The one constraint version 7 drops (runs.makespan_s NOT NULL). SQLite has
// no ALTER COLUMN; dropping a NOT NULL changes nothing stored, so its
// documented procedure edits the table's definition in sqlite_schema
// (https://www.sqlite.org/lang_altertable.html, "Making Other Kinds Of Table
// Schema Changes") instead of copying every run into a new table.
inline constexpr std::string_view kSchemaV7RunsDefinitionFrom = "makespan_s REAL NOT NULL,";
inline constexpr std::string_view kSchemaV7RunsDefinitionTo = "makespan_s REAL,";

}  // namespace agvsim
