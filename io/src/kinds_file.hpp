// The `--kinds FILE` of the layout importers (LIF, openTCS): a CSV with a
// `kind` column and three key columns, each row naming exactly one key. A
// key listed twice, an unknown kind or a row with no key or several are
// reported at their line. Private to the io library.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"

#include <array>
#include <string>
#include <unordered_map>

namespace agvsim {

using KindsByKey = std::unordered_map<std::string, NodeKind>;

// One map per key column, in the order of `key_columns`.
std::array<KindsByKey, 3> read_kinds_file(const std::string& path, const std::array<const char*, 3>& key_columns,
                                          DiagnosticSink& sink, const CsvLimits& limits);

}  // namespace agvsim
