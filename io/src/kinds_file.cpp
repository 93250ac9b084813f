#include "kinds_file.hpp"

#include "agvsim/io/csv_table.hpp"

#include <fmt/format.h>

#include <optional>

namespace agvsim {

std::array<KindsByKey, 3> read_kinds_file(const std::string& path, const std::array<const char*, 3>& key_columns,
                                          DiagnosticSink& sink, const CsvLimits& limits) {
  std::array<KindsByKey, 3> maps;
  auto table = read_csv_table(path, {{"kind"}, {key_columns[0], key_columns[1], key_columns[2]}}, sink, limits);
  if (!table || !table->header_ok()) return maps;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto kind_text = record.word("kind", Presence::required);
    std::optional<NodeKind> kind;
    if (kind_text) {
      kind = parse_node_kind(*kind_text);
      if (!kind) record.report(fmt::format("unknown node kind '{}'", *kind_text));
    }
    int given = 0;
    for (const char* column : key_columns) given += record.empty(column) ? 0 : 1;
    if (given != 1) {
      record.report(fmt::format("give exactly one of {}, {} and {}", key_columns[0], key_columns[1], key_columns[2]));
      continue;
    }
    if (!kind) continue;
    for (std::size_t c = 0; c < key_columns.size(); ++c) {
      if (record.empty(key_columns[c])) continue;
      const std::string key(record.text(key_columns[c]));
      if (!maps[c].emplace(key, *kind).second) {
        record.report(fmt::format("{} '{}' is listed twice", key_columns[c], key));
      }
    }
  }
  return maps;
}

}  // namespace agvsim
