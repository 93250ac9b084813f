// Opening a results store: connection settings, schema creation and
// migration by PRAGMA user_version. Private to the io library.
#pragma once

#include "sqlite_handle.hpp"

#include <cstdint>
#include <string>

namespace agvsim {

// Opens or creates the file with busy_timeout, WAL journal and foreign keys,
// brings an older schema to ResultStore::kSchemaVersion, and refuses a newer
// one or another program's database without changing the file.
// StoreAccess::read_only opens without writing (ResultStore's constructor says how
// an older file is handled).
sqlite::Database open_result_store(const std::string& path, StoreAccess access = StoreAccess::read_write);

std::int64_t read_schema_version(const sqlite::Database& db);

}  // namespace agvsim
