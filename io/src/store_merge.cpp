// Merging stores with ATTACH and one INSERT ... SELECT per table, the ids
// shifted by an offset: SQLite copies rows without a round trip through C++,
// which is what makes merging thousands of runs take well under a second.
#include "agvsim/io/store_merge.hpp"

#include "agvsim/io/result_store.hpp"
#include "result_schema.hpp"
#include "sqlite_handle.hpp"

#include <fmt/format.h>

#include <bit>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

// sweep_jobs is not part of the versioned schema: only a sweep's output
// holds it, and stores without it stay valid stores.
constexpr std::string_view kSweepJobsTable = R"sql(
CREATE TABLE IF NOT EXISTS {}sweep_jobs (
  job TEXT NOT NULL,
  status TEXT NOT NULL,
  error TEXT NOT NULL,
  worker INTEGER NOT NULL,
  wall_s REAL NOT NULL
) STRICT;
)sql";

// The stores merged into a store, by content hash (docs/sweeps.md "Merging
// stores"): a store whose content was merged already is skipped, so merging
// one shard twice copies its runs once. Outside the versioned schema, as
// sweep_jobs: only merge reads or writes it, reports never do, and a store
// without it is a valid store (nothing merged into it yet) - a schema
// version would migrate every store for a table that only merge uses.
constexpr std::string_view kMergedStoresTable = R"sql(
CREATE TABLE IF NOT EXISTS {}merged_stores (
  content_hash TEXT NOT NULL PRIMARY KEY,
  source TEXT NOT NULL,
  merged_at TEXT NOT NULL
) STRICT;
)sql";

// Which column of each table holds an id to shift, and by which offset.
enum class IdKind { run, training_run, batch, none };
struct TableIds {
  std::string_view table;
  std::string_view column;
  IdKind kind;
};
// Parents before children, so foreign keys hold row by row.
constexpr TableIds kTables[] = {
    {"batches", "batch_id", IdKind::batch},
    {"runs", "run_id", IdKind::run},
    {"run_params", "run_id", IdKind::run},
    {"tasks", "run_id", IdKind::run},
    {"agvs", "run_id", IdKind::run},
    {"conflicts", "run_id", IdKind::run},
    {"deadlocks", "run_id", IdKind::run},
    {"events", "run_id", IdKind::run},
    {"agv_states", "run_id", IdKind::run},
    {"charges", "run_id", IdKind::run},
    {"breakdowns", "run_id", IdKind::run},
    {"flat_batteries", "run_id", IdKind::run},
    {"battery_samples", "run_id", IdKind::run},
    {"charger_queue", "run_id", IdKind::run},
    {"rack_fill", "run_id", IdKind::run},
    {"gridlocks", "run_id", IdKind::run},
    {"gridlock_agvs", "run_id", IdKind::run},  // after gridlocks: its episode is a foreign key
    {"training_runs", "id", IdKind::training_run},
    {"training_episodes", "run", IdKind::training_run},
    {"training_evaluations", "run", IdKind::training_run},
    {"sweep_jobs", "", IdKind::none},
};

std::int64_t single_integer(const sqlite::Database& db, const std::string& sql, std::string_view what) {
  sqlite::Statement statement(db, sql);
  if (!statement.step(what)) db.fail(what);
  return statement.column_integer(0);
}

std::vector<std::string> column_names(const sqlite::Database& db, std::string_view schema, std::string_view table) {
  sqlite::Statement statement(db, fmt::format("SELECT name FROM pragma_table_info('{}', '{}') ORDER BY cid",
                                              table, schema));
  std::vector<std::string> names;
  while (statement.step("cannot read the columns of a table")) names.push_back(statement.column_text(0));
  return names;
}

std::set<std::string> table_names(const sqlite::Database& db, std::string_view schema) {
  sqlite::Statement statement(
      db, fmt::format("SELECT name FROM {}.sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'", schema));
  std::set<std::string> names;
  while (statement.step("cannot list the tables")) names.insert(statement.column_text(0));
  return names;
}

// Tables every store fills for itself when opened (the report views'
// Student-t quantiles): the output has them already.
bool is_store_constant(const std::string& name) { return name == "student_t"; }

bool is_known_table(const std::string& name) {
  if (is_store_constant(name) || name == "merged_stores") return true;
  for (const TableIds& t : kTables) {
    if (t.table == name) return true;
  }
  return false;
}

// FNV-1a 64 (Fowler, Noll, Vo) over every value of every table merge copies:
// rows hashed one by one and summed, so the hash does not depend on the
// order SQLite returns them in (tables WITHOUT ROWID have no rowid order).
// The wall-clock columns (runs.created_at, wall_s) tell apart two runs of
// one job, so only a copy of the same store hashes the same.
class ContentHash {
 public:
  void bytes(std::string_view data) {
    for (const char c : data) {
      hash_ ^= static_cast<unsigned char>(c);
      hash_ *= kPrime;
    }
  }
  void u64(std::uint64_t value) {
    for (int i = 0; i < 8; ++i) bytes(std::string_view(reinterpret_cast<const char*>(&value) + i, 1));
  }
  std::uint64_t value() const { return hash_; }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t hash_ = 14695981039346656037ULL;
};

std::string content_hash(const sqlite::Database& db, const std::set<std::string>& shard_tables) {
  ContentHash total;
  for (const TableIds& t : kTables) {
    if (shard_tables.count(std::string(t.table)) == 0) continue;
    sqlite::Statement rows(db, fmt::format("SELECT * FROM shard.\"{}\"", t.table));
    std::uint64_t sum = 0, count = 0;
    while (rows.step("cannot read the shard")) {
      ContentHash row;
      for (int c = 0; c < rows.column_count(); ++c) {
        const int type = rows.column_type(c);
        row.u64(static_cast<std::uint64_t>(type));
        if (type == SQLITE_INTEGER) row.u64(static_cast<std::uint64_t>(rows.column_integer(c)));
        if (type == SQLITE_FLOAT) row.u64(std::bit_cast<std::uint64_t>(rows.column_real(c)));
        if (type == SQLITE_TEXT || type == SQLITE_BLOB) {
          const std::string text = rows.column_text(c);
          row.u64(text.size());
          row.bytes(text);
        }
      }
      sum += row.value();
      ++count;
    }
    total.bytes(t.table);
    total.u64(count);
    total.u64(sum);
  }
  return fmt::format("{:016x}", total.value());
}

struct IdOffsets {
  std::int64_t run = 0;
  std::int64_t training_run = 0;
  std::int64_t batch = 0;
  std::optional<std::int64_t> into_batch;  // every copied run joins this batch
};

std::int64_t offset_of(IdKind kind, const IdOffsets& offsets) {
  switch (kind) {
    case IdKind::run: return offsets.run;
    case IdKind::training_run: return offsets.training_run;
    case IdKind::batch: return offsets.batch;
    case IdKind::none: break;
  }
  return 0;
}

// The SELECT list of one table: its id column shifted; runs.batch_id
// shifted like batches.batch_id (or set to into_batch); in run_params the
// value of key training_run, which names a training_runs.id, shifted too.
std::string select_list(const TableIds& t, const std::vector<std::string>& columns, const IdOffsets& offsets) {
  std::string list;
  for (const std::string& c : columns) {
    std::string expression = fmt::format("\"{}\"", c);
    if (c == t.column) {
      expression = fmt::format("\"{}\" + {}", c, offset_of(t.kind, offsets));
    } else if (t.table == "runs" && c == "batch_id") {
      expression = offsets.into_batch ? fmt::format("{}", *offsets.into_batch)
                                      : fmt::format("\"batch_id\" + {}", offsets.batch);
    } else if (t.table == "run_params" && c == "value") {
      expression = fmt::format("CASE WHEN key = 'training_run' THEN CAST(CAST(value AS INTEGER) + {} AS TEXT) "
                               "ELSE value END",
                               offsets.training_run);
    }
    list += (list.empty() ? "" : ", ") + expression;
  }
  return list;
}

// One shard into the open output. The shard is only read: it must be at
// this build's schema version (`agvsim` migrates a store when it opens it).
// The output's columns per table, read once per merge: looking them up
// again for every shard of a sweep cost as much as copying a small shard.
using ColumnCache = std::map<std::string, std::vector<std::string>, std::less<>>;

MergeCounts merge_attached(const sqlite::Database& out, const std::string& shard_path, ColumnCache& cache,
                           std::optional<std::int64_t> into_batch) {
  if (!std::filesystem::is_regular_file(shard_path)) throw StoreError(shard_path, "no such store");
  {
    sqlite::Statement attach(out, "ATTACH DATABASE ?1 AS shard");
    attach.bind_text(1, shard_path);
    attach.step("cannot attach the shard " + shard_path);
  }
  // DETACH on every way out, so the next shard can attach under the same name.
  struct Detach {
    const sqlite::Database& db;
    ~Detach() { sqlite3_exec(db.get(), "DETACH DATABASE shard", nullptr, nullptr, nullptr); }
  } detach{out};
  const std::int64_t version = single_integer(out, "PRAGMA shard.user_version", "cannot read the shard");
  if (version != ResultStore::kSchemaVersion) {
    throw StoreError(shard_path, fmt::format("schema version {}, not {}: open it with this agvsim first (e.g. "
                                             "agvsim report) to migrate it, or it is not an agvsim store",
                                             version, ResultStore::kSchemaVersion));
  }
  const std::set<std::string> shard_tables = table_names(out, "shard");
  for (const std::string& name : shard_tables) {
    if (!is_known_table(name)) {
      throw StoreError(shard_path, fmt::format("holds table {}, which merge does not know how to copy", name));
    }
  }
  MergeCounts counts;
  const std::string hash = content_hash(out, shard_tables);
  {
    sqlite::ImmediateTransaction transaction(out);
    out.execute(fmt::format(kMergedStoresTable, "main."), "cannot create merged_stores");
    {
      sqlite::Statement seen(out, "SELECT source, merged_at FROM main.merged_stores WHERE content_hash = ?1");
      seen.bind_text(1, hash);
      if (seen.step("cannot read merged_stores")) {
        counts.skipped.push_back(fmt::format("{}: skipped, its content (hash {}) was merged already from {} at {}",
                                             shard_path, hash, seen.column_text(0), seen.column_text(1)));
        return counts;
      }
    }
    if (shard_tables.count("merged_stores") != 0) {
      // A merged store holding a store OUT has already: its runs are in OUT.
      sqlite::Statement overlap(out, "SELECT s.content_hash, s.source FROM shard.merged_stores s "
                                     "JOIN main.merged_stores m ON m.content_hash = s.content_hash LIMIT 1");
      if (overlap.step("cannot read merged_stores")) {
        throw StoreError(shard_path, fmt::format("holds the runs of store {} (hash {}), which were merged into {} "
                                                 "already: merging it would copy them twice",
                                                 overlap.column_text(1), overlap.column_text(0), out.path()));
      }
      out.execute("INSERT INTO main.merged_stores SELECT * FROM shard.merged_stores",
                  "cannot copy merged_stores from " + shard_path);
    }
    IdOffsets offsets;
    offsets.run = single_integer(out, "SELECT coalesce(max(run_id), 0) FROM main.runs", "cannot read the last run id");
    offsets.training_run = single_integer(out, "SELECT coalesce(max(id), 0) FROM main.training_runs",
                                          "cannot read the last training run id");
    offsets.batch = single_integer(out, "SELECT coalesce(max(batch_id), 0) FROM main.batches",
                                   "cannot read the last batch id");
    offsets.into_batch = into_batch;
    for (const TableIds& t : kTables) {
      if (shard_tables.count(std::string(t.table)) == 0) continue;
      if (t.kind == IdKind::none) out.execute(fmt::format(kSweepJobsTable, "main."), "cannot create sweep_jobs");
      auto cached = cache.find(t.table);
      if (cached == cache.end()) cached = cache.emplace(std::string(t.table), column_names(out, "main", t.table)).first;
      const std::vector<std::string>& columns = cached->second;
      std::string names;
      for (const std::string& c : columns) names += (names.empty() ? "\"" : ", \"") + c + "\"";
      out.execute(fmt::format("INSERT INTO main.\"{}\" ({}) SELECT {} FROM shard.\"{}\"", t.table, names,
                              select_list(t, columns, offsets), t.table),
                  fmt::format("cannot copy table {} from {}", t.table, shard_path));
      const auto copied = static_cast<std::size_t>(sqlite3_changes(out.get()));
      if (t.table == "runs") counts.runs = copied;
      if (t.table == "training_runs") counts.training_runs = copied;
      if (t.table == "sweep_jobs") counts.sweep_jobs = copied;
    }
    sqlite::Statement record(out, "INSERT INTO main.merged_stores (content_hash, source, merged_at) "
                                  "VALUES (?1, ?2, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))");
    record.bind_text(1, hash);
    record.bind_text(2, shard_path);
    record.step("cannot write merged_stores");
    transaction.commit();
  }
  return counts;
}

}  // namespace

MergeCounts merge_store(const std::string& out_path, const std::string& shard_path) {
  return merge_stores(out_path, {shard_path});
}

MergeCounts merge_stores(const std::string& out_path, const std::vector<std::string>& shard_paths,
                         std::optional<std::int64_t> into_batch) {
  const sqlite::Database out = open_result_store(out_path);
  // In WAL mode NORMAL skips the fsync of each shard's commit (the WAL is
  // synced at checkpoints): a power cut may lose the last shards merged but
  // never corrupts the file, and the shards are still there to merge again.
  // With FULL the fsyncs were most of the time of a sweep's merge.
  out.execute("PRAGMA synchronous = NORMAL", "cannot set synchronous = NORMAL");
  MergeCounts total;
  ColumnCache columns;
  for (const std::string& shard : shard_paths) {
    const MergeCounts c = merge_attached(out, shard, columns, into_batch);
    total.runs += c.runs;
    total.training_runs += c.training_runs;
    total.sweep_jobs += c.sweep_jobs;
    total.skipped.insert(total.skipped.end(), c.skipped.begin(), c.skipped.end());
  }
  return total;
}

void write_sweep_jobs(const std::string& out_path, const std::vector<SweepJobRecord>& jobs) {
  const sqlite::Database out = open_result_store(out_path);
  sqlite::ImmediateTransaction transaction(out);
  out.execute(fmt::format(kSweepJobsTable, ""), "cannot create sweep_jobs");
  sqlite::Statement insert(out, "INSERT INTO sweep_jobs (job, status, error, worker, wall_s) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const SweepJobRecord& j : jobs) {
    insert.bind_text(1, j.job);
    insert.bind_text(2, j.status);
    insert.bind_text(3, j.error);
    insert.bind_integer(4, j.worker);
    insert.bind_real(5, j.wall_s);
    insert.step("cannot write sweep_jobs");
    insert.reset();
  }
  transaction.commit();
}

}  // namespace agvsim
