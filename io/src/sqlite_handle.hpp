// RAII ownership of sqlite3* and sqlite3_stmt*, private to the io library.
// Every failure becomes a StoreError naming the database file and SQLite's
// own message, so callers never look at result codes.
#pragma once

#include "agvsim/io/result_store.hpp"

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace agvsim::sqlite {

struct ConnectionCloser {
  void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* statement) const noexcept { sqlite3_finalize(statement); }
};

enum class Access {
  read_write,  // creates the file when missing; needs a writable folder (WAL)
  read_only,   // never writes, never creates: for commands that only read
};

class Database {
 public:
  explicit Database(std::string path, Access access = Access::read_write);

  sqlite3* get() const { return db_.get(); }
  const std::string& path() const { return path_; }

  // Throws StoreError("<path>: <what>: <SQLite's message>").
  [[noreturn]] void fail(std::string_view what) const;
  // Runs SQL that returns no rows the caller wants (may hold several statements).
  void execute(std::string_view sql, std::string_view what) const;

 private:
  std::string path_;
  std::unique_ptr<sqlite3, ConnectionCloser> db_;
};

class Statement {
 public:
  // Compiles exactly one statement; trailing SQL after it is an error.
  Statement(const Database& db, std::string_view sql);

  // Indexes are 1-based, as SQLite counts parameters.
  void bind_integer(int index, std::int64_t value);
  void bind_real(int index, double value);
  void bind_text(int index, std::string_view value);
  void bind_null(int index);
  int parameter_count() const;

  // True when a row is ready to read, false when the statement is done.
  // `what` names the operation in the error message.
  bool step(std::string_view what);
  // Ready for the next row: bindings cleared.
  void reset();

  int column_count() const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  std::int64_t column_integer(int column) const;
  double column_real(int column) const;
  std::string column_text(int column) const;
  bool is_read_only() const;

 private:
  const Database* db_;  // not owned: the connection outlives its statements
  std::unique_ptr<sqlite3_stmt, StatementFinalizer> statement_;
};

// Commits only when commit() is called; rolls back otherwise, so a run is in
// the database whole or not at all even when an exception leaves early.
class ImmediateTransaction {
 public:
  explicit ImmediateTransaction(const Database& db);
  ImmediateTransaction(const ImmediateTransaction&) = delete;
  ImmediateTransaction& operator=(const ImmediateTransaction&) = delete;
  ~ImmediateTransaction();
  void commit();

 private:
  const Database* db_;
  bool open_ = true;
};

}  // namespace agvsim::sqlite
