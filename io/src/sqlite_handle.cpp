#include "sqlite_handle.hpp"

#include <fmt/format.h>

#include <cassert>
#include <filesystem>
#include <limits>
#include <system_error>

#include <unistd.h>

namespace agvsim::sqlite {

namespace {

int to_byte_count(std::string_view text, const Database& db) {
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw StoreError(db.path(), fmt::format("a text of {} bytes is too long for SQLite", text.size()));
  }
  return static_cast<int>(text.size());
}

bool has_write_ahead_log(const std::string& path) {
  std::error_code error;
  const auto bytes = std::filesystem::file_size(path + "-wal", error);
  return !error && bytes > 0;
}

// file:PATH?immutable=1, with the characters a URI gives meaning to escaped.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

Database::Database(std::string path, Access access) : path_(std::move(path)) {
  // SQLite only says "unable to open database file"; name the real cause.
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  std::error_code error;
  if (!parent.empty() && !std::filesystem::is_directory(parent, error)) {
    throw StoreError(path_, fmt::format("cannot {} the database: directory '{}' does not exist",
                                        access == Access::read_only ? "open" : "create", parent.string()));
  }
  if (std::filesystem::is_directory(path_, error)) {
    throw StoreError(path_, "cannot open the database: the path is a directory");
  }
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  if (access == Access::read_only) {
    if (!std::filesystem::exists(path_, error)) throw StoreError(path_, "no such results store");
    if (::access(path_.c_str(), R_OK) != 0) throw StoreError(path_, "cannot read the database: permission denied");
  } else if (::access(folder.c_str(), W_OK) != 0) {
    // The WAL journal is created next to the file, so even an existing database
    // needs a writable folder; SQLite would only say "unable to open database file".
    throw StoreError(path_, fmt::format("cannot write the database: directory '{}' is not writable",
                                        folder));
  }
  int flags = access == Access::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  std::string name = path_;
  if (access == Access::read_only && ::access(folder.c_str(), W_OK) != 0) {
    // Reading a WAL store needs its -shm index, which SQLite creates next to
    // the file. Without a write-ahead log to read nothing can be missed by
    // reading the file as immutable (no writer can exist: it would need to
    // create the log in this folder). With a log, its committed runs live
    // only there: refuse rather than show a store without them.
    if (has_write_ahead_log(path_)) {
      throw StoreError(path_, fmt::format("cannot read the database: its write-ahead log {}-wal holds runs not yet "
                                          "in the file and directory '{}' is not writable (the log's index "
                                          "{}-shm cannot be made); open it once where it can be written, or "
                                          "copy the file with its -wal to a writable folder",
                                          path_, folder, path_));
    }
    name = immutable_uri(path_);
    flags |= SQLITE_OPEN_URI;
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, flags, nullptr);
  db_.reset(raw);  // owned even on failure: sqlite3_open_v2 may allocate a handle anyway
  if (rc != SQLITE_OK) {
    if (!db_) throw StoreError(path_, "cannot open the database: out of memory");
    fail("cannot open the database");
  }
  sqlite3_extended_result_codes(db_.get(), 1);
  if (access == Access::read_write && sqlite3_db_readonly(db_.get(), "main") == 1) {
    throw StoreError(path_, "cannot write the database: the file is read-only");
  }
}

void Database::fail(std::string_view what) const {
  throw StoreError(path_, fmt::format("{}: {}", what, sqlite3_errmsg(db_.get())));
}

void Database::execute(std::string_view sql, std::string_view what) const {
  const std::string text(sql);  // sqlite3_exec wants a NUL-terminated string
  if (sqlite3_exec(db_.get(), text.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail(what);
}

Statement::Statement(const Database& db, std::string_view sql) : db_(&db) {
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v3(db.get(), sql.data(), to_byte_count(sql, db), SQLITE_PREPARE_PERSISTENT, &raw,
                         &tail) != SQLITE_OK) {
    db.fail(fmt::format("cannot prepare '{}'", sql));
  }
  statement_.reset(raw);
  if (!statement_) throw StoreError(db.path(), fmt::format("'{}' holds no SQL statement", sql));
  const std::string_view rest = sql.substr(static_cast<std::size_t>(tail - sql.data()));
  if (rest.find_first_not_of(" \t\r\n;") != std::string_view::npos) {
    throw StoreError(db.path(), fmt::format("'{}' holds more than one SQL statement", sql));
  }
}

void Statement::bind_integer(int index, std::int64_t value) {
  if (sqlite3_bind_int64(statement_.get(), index, value) != SQLITE_OK) db_->fail("cannot bind a value");
}

void Statement::bind_real(int index, double value) {
  if (sqlite3_bind_double(statement_.get(), index, value) != SQLITE_OK) db_->fail("cannot bind a value");
}

void Statement::bind_text(int index, std::string_view value) {
  if (sqlite3_bind_text(statement_.get(), index, value.data(), to_byte_count(value, *db_),
                        SQLITE_TRANSIENT) != SQLITE_OK) {
    db_->fail("cannot bind a value");
  }
}

void Statement::bind_null(int index) {
  if (sqlite3_bind_null(statement_.get(), index) != SQLITE_OK) db_->fail("cannot bind a value");
}

int Statement::parameter_count() const { return sqlite3_bind_parameter_count(statement_.get()); }

bool Statement::step(std::string_view what) {
  const int rc = sqlite3_step(statement_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail(what);
}

void Statement::reset() {
  // The error of a failed step was reported by step(); reset repeats it, so its code is not news.
  sqlite3_reset(statement_.get());
  sqlite3_clear_bindings(statement_.get());
}

int Statement::column_count() const { return sqlite3_column_count(statement_.get()); }

int Statement::column_type(int column) const { return sqlite3_column_type(statement_.get(), column); }

std::int64_t Statement::column_integer(int column) const {
  return sqlite3_column_int64(statement_.get(), column);
}

double Statement::column_real(int column) const { return sqlite3_column_double(statement_.get(), column); }

std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(statement_.get(), column);
  if (text == nullptr) return {};
  const int bytes = sqlite3_column_bytes(statement_.get(), column);
  return {reinterpret_cast<const char*>(text), static_cast<std::size_t>(bytes)};
}

bool Statement::is_read_only() const { return sqlite3_stmt_readonly(statement_.get()) != 0; }

ImmediateTransaction::ImmediateTransaction(const Database& db) : db_(&db) {
  // IMMEDIATE takes the write lock now (waiting up to busy_timeout), so two
  // processes writing one file serialise instead of failing half-way.
  db.execute("BEGIN IMMEDIATE", "cannot start a transaction");
}

ImmediateTransaction::~ImmediateTransaction() {
  if (open_) sqlite3_exec(db_->get(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void ImmediateTransaction::commit() {
  assert(open_);
  db_->execute("COMMIT", "cannot commit");
  open_ = false;
}

}  // namespace agvsim::sqlite
