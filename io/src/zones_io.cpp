// zones.csv: one row per member of a traffic zone, read and written so that
// a folder's zones come back as they were (docs/formats.md, "zones.csv").
#include "agvsim/io/zones_io.hpp"

#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/opentcs_io.hpp"

#include "id_text.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace agvsim {
namespace {

struct ZoneDraft {
  TrafficZone zone;
  std::size_t line = 0;  // its first row
  std::map<NodeIndex, std::size_t> node_line;
  std::map<AisleIndex, std::size_t> aisle_line;
};

std::optional<NodeIndex> node_named(const Layout& layout, CsvRecord& record, std::string_view column) {
  const auto id = read_id(record, column, Presence::required);
  if (!id) return std::nullopt;
  const auto node = layout.find(*id);
  if (!node) record.report(fmt::format("{} names an unknown node '{}'", column, *id));
  return node;
}

// The aisle between two nodes, driven either way (a one-way aisle written
// against its direction is still that aisle).
std::optional<AisleIndex> aisle_between(const Layout& layout, NodeIndex a, NodeIndex b) {
  if (const auto arc = layout.arc_between(a, b)) return arc->aisle;
  if (const auto arc = layout.arc_between(b, a)) return arc->aisle;
  return std::nullopt;
}

void add_member(ZoneDraft& draft, CsvRecord& record, const Layout& layout) {
  const bool has_node = !record.empty("node");
  const bool has_aisle = !record.empty("from") || !record.empty("to");
  if (has_node == has_aisle) {
    record.report(has_node ? "a row names a node or an aisle (from,to), not both"
                           : "a row names a member: a node, or an aisle by its from and to nodes");
    return;
  }
  if (has_node) {
    const auto node = node_named(layout, record, "node");
    if (!node) return;
    const auto [it, inserted] = draft.node_line.emplace(*node, record.line());
    if (!inserted) {
      record.report(fmt::format("node '{}' is in zone '{}' already (line {})", layout.node(*node).id, draft.zone.id,
                                it->second));
      return;
    }
    draft.zone.nodes.push_back(*node);
    return;
  }
  const auto from = node_named(layout, record, "from");
  const auto to = node_named(layout, record, "to");
  if (!from || !to) return;
  const auto aisle = aisle_between(layout, *from, *to);
  if (!aisle) {
    record.report(fmt::format("no aisle joins '{}' and '{}'", layout.node(*from).id, layout.node(*to).id));
    return;
  }
  const auto [it, inserted] = draft.aisle_line.emplace(*aisle, record.line());
  if (!inserted) {
    record.report(fmt::format("aisle '{}'-'{}' is in zone '{}' already (line {})", layout.node(*from).id,
                              layout.node(*to).id, draft.zone.id, it->second));
    return;
  }
  draft.zone.aisles.push_back(*aisle);
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path.string(), 0, "cannot open the file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(path.string(), 0, "write error");
}

}  // namespace

std::vector<TrafficZone> read_zones_file(const std::string& file, const Layout& layout, const CsvLimits& limits) {
  DiagnosticSink sink;
  auto table = read_csv_table(file, {{"zone", "rule"}, {"node", "from", "to"}}, sink, limits);
  std::vector<ZoneDraft> drafts;
  std::map<std::string, std::size_t, std::less<>> by_id;
  if (table && table->header_ok()) {
    for (std::size_t r = 0; r < table->size(); ++r) {
      CsvRecord record(*table, r, sink);
      const auto id = read_id(record, "zone", Presence::required);
      const auto rule_text = record.word("rule", Presence::required);
      std::optional<ZoneRule> rule;
      if (rule_text) {
        rule = parse_zone_rule(*rule_text);
        if (!rule) record.report(fmt::format("rule '{}' is neither single_vehicle nor same_direction", *rule_text));
      }
      if (!id || !rule) continue;
      auto it = by_id.find(*id);
      if (it == by_id.end()) {
        it = by_id.emplace(std::string(*id), drafts.size()).first;
        drafts.push_back({TrafficZone{std::string(*id), *rule, {}, {}}, record.line(), {}, {}});
      }
      ZoneDraft& draft = drafts[it->second];
      if (draft.zone.rule != *rule) {
        record.report(fmt::format("zone '{}' is {} (line {}), not {}", draft.zone.id, to_string(draft.zone.rule),
                                  draft.line, *rule_text));
        continue;
      }
      add_member(draft, record, layout);
    }
  }
  sink.throw_if_any();
  std::vector<TrafficZone> zones;
  for (auto& draft : drafts) zones.push_back(std::move(draft.zone));
  return zones;
}

std::string zones_csv(const Layout& layout, const std::vector<TrafficZone>& zones) {
  std::string text = "zone,rule,node,from,to\n";
  for (const TrafficZone& zone : zones) {
    const std::string id = csv_quoted(zone.id);
    for (NodeIndex n : zone.nodes) {
      fmt::format_to(std::back_inserter(text), "{},{},{},,\n", id, to_string(zone.rule), csv_quoted(layout.node(n).id));
    }
    for (AisleIndex a : zone.aisles) {
      const Aisle& aisle = layout.aisle(a);
      fmt::format_to(std::back_inserter(text), "{},{},,{},{}\n", id, to_string(zone.rule),
                     csv_quoted(layout.node(aisle.from).id), csv_quoted(layout.node(aisle.to).id));
    }
  }
  return text;
}

void write_zones_file(const Layout& layout, const std::vector<TrafficZone>& zones, const std::string& folder) {
  const auto path = std::filesystem::path(folder) / kZonesFileName;
  if (!zones.empty()) {
    write_file(path, zones_csv(layout, zones));
    return;
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  if (ec) throw InputError(path.string(), 0, "cannot remove the old zones file");
}

Layout load_layout_with_zones(const std::string& path, std::vector<TrafficZone>& zones, const LayoutLimits& limits) {
  zones.clear();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    Layout layout = load_layout_folder(path, limits);
    const auto file = (std::filesystem::path(path) / kZonesFileName).string();
    if (std::filesystem::exists(file, ec)) zones = read_zones_file(file, layout, limits.csv);
    return layout;
  }
  if (is_opentcs_path(path)) {
    OpenTcsImportOptions options;
    options.limits = limits;
    auto imported = import_opentcs_file(path, options);
    zones = std::move(imported.zones);
    return std::move(imported.layout);
  }
  return load_layout(path, limits);
}

}  // namespace agvsim
