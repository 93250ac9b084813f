#include "agvsim/reports/replay_page.hpp"

#include "agvsim/reports/layout_map.hpp"
#include "agvsim/reports/svg.hpp"
#include "replay_assets.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

constexpr std::string_view kDataOpen = "<script type=\"application/json\" id=\"replay-data\">";
constexpr std::string_view kScriptClose = "</script>";

// A JSON string that cannot end the <script> block it sits in: '<', '>' and
// '&' are written as \u escapes (so "</script>" and "<!--" never appear), as
// are control characters and the two line separators old JS parsers choke on.
std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"') {
      out += "\\\"";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    } else if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
               (static_cast<unsigned char>(text[i + 2]) == 0xA8 ||
                static_cast<unsigned char>(text[i + 2]) == 0xA9)) {
      out += static_cast<unsigned char>(text[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

// Shortest text that reads back exactly; JSON has no NaN or infinity.
std::string json_number(double value) { return std::isfinite(value) ? fmt::format("{}", value) : "null"; }
std::string json_number(std::optional<double> value) { return value ? json_number(*value) : "null"; }

// The inlined map and where its nodes landed, in its pixels: the positions
// come from the map's own placement (its overlay hook), so AGVs drawn at
// them sit exactly on the node circles.
struct ReplayMap {
  std::string svg;
  std::vector<SvgPoint> node_px;  // by node index
  double agv_radius_px = 0.0;
};

class NodeLookup {
 public:
  explicit NodeLookup(const Layout& layout) : layout_(layout) {}
  // Index of the node as a JSON number, -1 for "no node".
  std::string operator()(const std::string& id) const {
    if (id.empty()) return "-1";
    const auto n = layout_.find(id);
    if (!n) {
      throw std::runtime_error(fmt::format(
          "the run names node '{}', which the layout does not have: it was stored with another layout; "
          "pass that one with --layout PATH",
          id));
    }
    return std::to_string(*n);
  }

 private:
  const Layout& layout_;
};

void append_nodes(std::string& json, const Layout& layout, const ReplayMap& map) {
  json += "\"nodes\":[";
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const Node& node = layout.node(n);
    const SvgPoint p = map.node_px.at(n);
    json += fmt::format("{}{{\"id\":{},\"kind\":{},\"x_px\":{},\"y_px\":{}}}", n ? "," : "",
                        json_string(node.id), json_string(to_string(node.kind)), json_number(p.x_px),
                        json_number(p.y_px));
  }
  json += "]";
}

void append_events(std::string& json, const ReplayRun& run, const NodeLookup& node_index) {
  // Kinds as small numbers: a shift's trace has hundreds of thousands of events.
  std::map<std::string, std::size_t> kind_index;
  std::string kinds, events;
  for (const ReplayEvent& e : run.events) {
    auto [it, added] = kind_index.emplace(e.kind, kind_index.size());
    if (added) kinds += (kinds.empty() ? "" : ",") + json_string(e.kind);
    events += fmt::format("{}[{},{},{},{},{},{}]", events.empty() ? "" : ",\n", json_number(e.time_s),
                          it->second, e.agv, node_index(e.node), node_index(e.to_node), json_number(e.value));
  }
  json += ",\"kinds\":[" + kinds + "],\"events\":[" + events + "]";
}

void append_totals(std::string& json, const ReplayRun& run) {
  json += ",\"agvs\":[";
  for (std::size_t i = 0; i < run.agvs.size(); ++i) {
    const ReplayAgv& a = run.agvs[i];
    json += fmt::format("{}{{\"agv\":{},\"home\":{},\"energy_j\":{},\"finished_s\":{}}}", i ? "," : "", a.agv,
                        json_string(a.home_node), json_number(a.energy_j), json_number(a.finished_s));
  }
  json += "],\"tasks\":[";
  for (std::size_t i = 0; i < run.tasks.size(); ++i) {
    const ReplayTask& t = run.tasks[i];
    json += fmt::format("{}{{\"id\":{},\"agv\":{},\"start_s\":{},\"complete_s\":{}}}", i ? "," : "",
                        json_string(t.id), t.agv ? std::to_string(*t.agv) : "null", json_number(t.start_s),
                        json_number(t.complete_s));
  }
  json += "],\"energy_spans\":[";
  const auto spans = prorated_energy(run);
  for (std::size_t i = 0; i < spans.size(); ++i) {
    json += fmt::format("{}[{},{},{}]", i ? "," : "", json_number(spans[i].from_s), json_number(spans[i].to_s),
                        json_number(spans[i].joules));
  }
  json += "]";
}

void append_conflicts(std::string& json, const ReplayRun& run, const NodeLookup& node_index) {
  json += ",\"conflicts\":[";
  for (std::size_t i = 0; i < run.conflicts.size(); ++i) {
    const ReplayConflict& c = run.conflicts[i];
    json += fmt::format("{}{{\"time_s\":{},\"kind\":{},\"agv\":{},\"blocker\":{},\"node\":{},\"duration_s\":{}}}",
                        i ? "," : "", json_number(c.time_s), json_string(c.kind), c.agv, c.blocker,
                        node_index(c.node), json_number(c.duration_s));
  }
  json += "]";
}

// Gridlock episodes with their AGVs and node indexes, for the page's banner
// and the rings it puts on the stuck AGVs.
void append_gridlocks(std::string& json, const ReplayRun& run, const NodeLookup& node_index) {
  json += ",\"gridlocks\":[";
  for (std::size_t i = 0; i < run.gridlocks.size(); ++i) {
    const ReplayGridlock& g = run.gridlocks[i];
    std::string agvs, nodes;
    for (std::size_t k = 0; k < g.agvs.size(); ++k) {
      agvs += fmt::format("{}{}", k ? "," : "", g.agvs[k]);
      nodes += (k ? "," : "") + node_index(k < g.nodes.size() ? g.nodes[k] : std::string());
    }
    json += fmt::format("{}{{\"time_s\":{},\"since_s\":{},\"freed_s\":{},\"orders_affected\":{},\"agvs\":[{}],"
                        "\"nodes\":[{}]}}",
                        i ? "," : "", json_number(g.time_s), json_number(g.since_s), json_number(g.freed_s),
                        g.orders_affected, agvs, nodes);
  }
  json += "]";
}

std::string replay_json(const ReplayRun& run, const Layout& layout, const ReplayMap& map) {
  const NodeLookup node_index(layout);
  std::string json = "{\"format\":1,";
  json += fmt::format(
      "\"run\":{{\"run_id\":{},\"policy\":{},\"status\":{},\"layout\":{},\"end_s\":{},\"makespan_s\":{},"
      "\"total_energy_j\":{}}},",
      run.run_id, json_string(run.policy), json_string(run.status), json_string(run.layout),
      json_number(run.end_s), json_number(run.makespan_s), json_number(run.total_energy_j));
  json += fmt::format("\"agv_radius_px\":{},", json_number(map.agv_radius_px));
  append_nodes(json, layout, map);
  append_events(json, run, node_index);
  append_totals(json, run);
  append_conflicts(json, run, node_index);
  append_gridlocks(json, run, node_index);
  return json + "}";
}

// The map without its XML declaration (meaningless inside HTML), with an
// empty layer on top of everything for the player to draw AGVs and conflicts into.
ReplayMap inline_map(const Layout& layout, const LayoutMapOptions& options) {
  ReplayMap map;
  map.agv_radius_px = 0.6 * options.px_per_m;
  LayoutMapOverlay positions;
  positions.draw = [&](SvgDocument&, const std::function<SvgPoint(Point)>& at, SvgPoint) {
    for (const Node& node : layout.nodes()) map.node_px.push_back(at(node.position));
  };
  map.svg = render_layout_svg(layout, {}, options, positions);
  if (map.svg.starts_with("<?xml")) map.svg.erase(0, map.svg.find('\n') + 1);
  const auto close = map.svg.rfind("</svg>");
  map.svg.insert(close, "<g id=\"replay-overlay\"><g id=\"replay-conflicts\"></g><g id=\"replay-agvs\"></g></g>\n");
  return map;
}

// Fills the template's <!--agvsim:NAME--> slots in one pass, so text put in
// one slot is never searched for another.
std::string fill_template(std::string_view page, const std::map<std::string, std::string, std::less<>>& slots) {
  constexpr std::string_view kOpen = "<!--agvsim:", kClose = "-->";
  std::string out;
  std::size_t at = 0;
  for (auto slot = page.find(kOpen); slot != std::string_view::npos; slot = page.find(kOpen, at)) {
    const auto name_begin = slot + kOpen.size();
    const auto name_end = page.find(kClose, name_begin);
    const auto value = slots.find(page.substr(name_begin, name_end - name_begin));
    if (name_end == std::string_view::npos || value == slots.end()) {
      throw std::logic_error("replay.html: unknown template slot at byte " + std::to_string(slot));
    }
    out.append(page.substr(at, slot - at)).append(value->second);
    at = name_end + kClose.size();
  }
  return out.append(page.substr(at));
}

}  // namespace

std::string render_replay_page(const ReplayRun& run, const Layout& layout) {
  LayoutMapOptions options;
  options.title = fmt::format("Run {} ({}), {}", run.run_id, run.policy, run.status);
  const ReplayMap map = inline_map(layout, options);
  const std::string title = fmt::format("agvsim replay: run {} ({})", run.run_id, run.policy);
  return fill_template(replay_assets::page_html(),
                       {{"title", xml_escape(title)},
                        {"css", std::string(replay_assets::player_css())},
                        {"map", map.svg},
                        {"data", replay_json(run, layout, map)},
                        {"js", std::string(replay_assets::player_js())}});
}

std::string replay_page_data_json(const std::string& page) {
  const auto open = page.find(kDataOpen);
  if (open == std::string::npos) return {};
  const auto begin = open + kDataOpen.size();
  const auto end = page.find(kScriptClose, begin);
  return end == std::string::npos ? std::string() : page.substr(begin, end - begin);
}

}  // namespace agvsim
