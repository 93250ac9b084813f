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
sqlite::Database open_result_store(const std::string& path);

std::int64_t read_schema_version(const sqlite::Database& db);

}  // namespace agvsim
