// A Gantt chart of a run: one row per AGV, its states over time as coloured
// spans. A traced run's spans come from its events; without a trace the
// store has only each AGV's seconds per state (agv_states), which the chart
// lays end to end and says so.
#include "figure_parts.hpp"

#include "agvsim/core/records.hpp"
#include "agvsim/reports/chart_scale.hpp"
#include "agvsim/reports/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

namespace agvsim::figures {
namespace {

struct GanttLook {
  double plot_width_px = 620.0;
  double margin_left_px = 70.0;  // the "AGV 12" labels
  double margin_right_px = 24.0;
  double header_px = 58.0;
  double footer_px = 50.0;  // time ticks and the axis label
  double row_px = 16.0;
  double row_gap_px = 4.0;
  double legend_gap_px = 24.0;  // between the plot and the legend column
  double title_font_px = 17.0;
  double subtitle_font_px = 12.0;
  double tick_font_px = 11.0;
  double label_font_px = 13.0;
};

struct StateSpan {
  double from_s = 0.0;
  double to_s = 0.0;
  AgvState state = AgvState::parked;
};

struct GanttData {
  double end_s = 0.0;
  std::map<std::int64_t, std::vector<StateSpan>> spans;  // 1-based AGV -> spans in time order
  std::array<double, kAgvStateCount> fleet_s{};           // agv_states summed over the fleet
  bool from_trace = false;
  bool totals_from_trace = false;  // agv_states had no time: fleet_s sums the spans
};

std::optional<AgvState> state_named(const std::string& name) {
  for (int s = 0; s < kAgvStateCount; ++s) {
    if (name == to_string(static_cast<AgvState>(s))) return static_cast<AgvState>(s);
  }
  return std::nullopt;
}

// One AGV's state as the trace tells it, held from each event to the next.
// The engine's own accounting (agv_states) is the reference for the totals;
// the trace gives the order. An AGV standing after an arrival with nothing
// next is idle; a park event makes it parked.
class StateTrack {
 public:
  explicit StateTrack(AgvState first) : state_(first) {}

  void on_event(double time_s, const std::string& kind, bool at_home) {
    const AgvState driving = carrying_ ? AgvState::loaded : AgvState::moving;
    if (kind == "place") {
      change(time_s, at_home ? AgvState::parked : AgvState::idle);
    } else if (kind == "depart" || kind == "turn" || kind == "wait_end" || kind == "repaired") {
      change(time_s, driving);
    } else if (kind == "arrive" || kind == "charge_end") {
      change(time_s, AgvState::idle);
    } else if (kind == "wait_begin") {
      change(time_s, AgvState::blocked);
    } else if (kind == "halt") {
      change(time_s, AgvState::halted);
    } else if (kind == "load_begin" || kind == "unload_begin") {
      change(time_s, AgvState::servicing);
    } else if (kind == "load_end") {
      carrying_ = true;
      change(time_s, AgvState::loaded);
    } else if (kind == "unload_end") {
      carrying_ = false;
      change(time_s, AgvState::idle);
    } else if (kind == "park") {
      change(time_s, AgvState::parked);
    } else if (kind == "charge_begin") {
      change(time_s, AgvState::charging);
    } else if (kind == "breakdown") {
      change(time_s, AgvState::broken);
    } else if (kind == "flat_battery") {
      change(time_s, AgvState::flat);
    }
    // task_release, dispatch, order_refused and gridlock change no state.
  }

  std::vector<StateSpan> finish(double end_s) {
    change(end_s, state_);
    close(end_s);
    return std::move(spans_);
  }

 private:
  void change(double time_s, AgvState next) {
    if (next == state_) return;
    close(time_s);
    state_ = next;
    since_s_ = std::max(since_s_, time_s);
  }
  void close(double time_s) {
    if (time_s <= since_s_) return;
    if (!spans_.empty() && spans_.back().state == state_) {
      spans_.back().to_s = time_s;
    } else {
      spans_.push_back({since_s_, time_s, state_});
    }
    since_s_ = time_s;
  }

  AgvState state_;
  double since_s_ = 0.0;
  bool carrying_ = false;
  std::vector<StateSpan> spans_;
};

GanttData read_gantt(const ResultStore& store, const std::string& run_id) {
  GanttData data;
  const QueryResult run = store.query_table("SELECT end_s FROM runs WHERE run_id = ?", {run_id});
  data.end_s = run.rows.empty() ? 0.0 : cell_number(run.rows.front()[run.column("end_s")]);
  std::map<std::int64_t, std::array<double, kAgvStateCount>> per_agv;
  const QueryResult states = store.query_table("SELECT agv, state, seconds FROM agv_states WHERE run_id = ?", {run_id});
  const std::size_t state_agv = states.column("agv"), state_name = states.column("state"),
                    state_seconds = states.column("seconds");
  for (const auto& row : states.rows) {
    const auto state = state_named(cell_text(row[state_name]));
    if (!state) continue;  // a state of a newer agvsim: its time is not drawn
    const double seconds = cell_number(row[state_seconds]);
    per_agv[cell_integer(row[state_agv])][static_cast<std::size_t>(*state)] += seconds;
    data.fleet_s[static_cast<std::size_t>(*state)] += seconds;
  }
  std::map<std::int64_t, std::string> home;
  const QueryResult agvs = store.query_table("SELECT agv, home_node FROM agvs WHERE run_id = ?", {run_id});
  const std::size_t agv_number = agvs.column("agv"), home_node = agvs.column("home_node");
  for (const auto& row : agvs.rows) home[cell_integer(row[agv_number])] = cell_text(row[home_node]);
  std::map<std::int64_t, StateTrack> tracks;
  const QueryResult events =
      store.query_table("SELECT time_s, kind, agv, node FROM events WHERE run_id = ? ORDER BY seq", {run_id});
  const std::size_t time_s = events.column("time_s"), kind = events.column("kind"), event_agv = events.column("agv"),
                    node = events.column("node");
  for (const auto& row : events.rows) {
    // The release of a task is no AGV's doing, nor is an event without an AGV.
    if (!row[event_agv] || row[kind] == "task_release") continue;
    const std::int64_t agv = cell_integer(row[event_agv]);
    if (agv < 1) continue;
    auto it = tracks.try_emplace(agv, AgvState::parked).first;
    const auto at = home.find(agv);
    it->second.on_event(cell_number(row[time_s]), cell_text(row[kind]), at != home.end() && row[node] == at->second);
  }
  data.from_trace = !tracks.empty();
  if (data.from_trace) {
    for (auto& [agv, track] : tracks) data.spans[agv] = track.finish(data.end_s);
    // A run whose accounting recorded nothing (a hand-made store) still
    // gets a legend: the totals of its spans.
    if (std::all_of(data.fleet_s.begin(), data.fleet_s.end(), [](double s) { return s <= 0.0; })) {
      data.totals_from_trace = true;
      for (const auto& [agv, spans] : data.spans) {
        for (const auto& span : spans) data.fleet_s[static_cast<std::size_t>(span.state)] += span.to_s - span.from_s;
      }
    }
    return data;
  }
  for (const auto& [agv, seconds] : per_agv) {
    double at_s = 0.0;
    for (std::size_t s = 0; s < seconds.size(); ++s) {
      if (seconds[s] <= 0.0) continue;
      data.spans[agv].push_back({at_s, at_s + seconds[s], static_cast<AgvState>(s)});
      at_s += seconds[s];
    }
  }
  return data;
}

std::vector<LegendRow> legend_rows(const GanttData& data) {
  std::vector<LegendRow> rows;
  rows.push_back({LegendSwatch::heading, {}, "AGV state (fleet total)"});
  for (std::size_t s = 0; s < kAgvStateCount; ++s) {
    if (data.fleet_s[s] <= 0.0) continue;  // a state nobody was in would only crowd the legend
    const auto state = static_cast<AgvState>(s);
    rows.push_back({LegendSwatch::box, fill_style(agv_state_colour(state), "#555555", 0.5),
                    fmt::format("{}: {:.0f} s", to_string(state), data.fleet_s[s])});
  }
  return rows;
}

std::string render_gantt(const FigureRun& run, const GanttData& data, const FigureLimits& limits) {
  const GanttLook look;
  const std::size_t shown = std::min(data.spans.size(), limits.max_gantt_rows);
  const double plot_top_px = look.header_px;
  const double plot_height_px = static_cast<double>(shown) * (look.row_px + look.row_gap_px) + look.row_gap_px;
  const double plot_left_px = look.margin_left_px;
  const double plot_right_px = plot_left_px + look.plot_width_px;
  const auto rows = legend_rows(data);
  const double legend_x_px = plot_right_px + look.legend_gap_px;
  SvgDocument svg(legend_x_px + legend_column_width_px(rows) + look.margin_right_px,
                  plot_top_px + plot_height_px + look.footer_px);
  const std::string title = fmt::format("AGV states over time, run {} ({}, {})", run.run_id, run.policy, run.scenario);
  std::string subtitle = !data.from_trace       ? "no trace: each AGV's time per state (agv_states) end to end, not in order"
                         : data.totals_from_trace ? "spans and totals from the trace (events)"
                                                  : "spans from the trace (events); totals: agv_states";
  if (shown < data.spans.size()) subtitle += fmt::format("; the first {} of {} AGVs", shown, data.spans.size());
  svg.title(title);
  svg.background("#ffffff");
  svg.text(plot_left_px, 24.0, title, text_style(look.title_font_px, "#222222", "start", "bold"));
  svg.text(plot_left_px, 42.0, subtitle, text_style(look.subtitle_font_px, "#555555"));
  svg.grow_to(plot_left_px + look.margin_right_px +
                  std::max(estimated_text_width_px(title, look.title_font_px),
                           estimated_text_width_px(subtitle, look.subtitle_font_px)),
              0.0);

  const AxisTicks ticks = nice_ticks(0.0, std::max(data.end_s, 1.0));
  const LinearScale x{ticks.values.front(), ticks.values.back(), plot_left_px, plot_right_px};
  const double plot_bottom_px = plot_top_px + plot_height_px;
  svg.begin_group({}, "x-axis");
  const auto tick_text = text_style(look.tick_font_px, "#555555", "middle");
  for (const double value : ticks.values) {
    svg.line({x.px(value), plot_top_px}, {x.px(value), plot_bottom_px}, stroke_style("#e3e3e3", 1.0));
    svg.text(x.px(value), plot_bottom_px + look.tick_font_px + 6.0, tick_label(value, ticks.step), tick_text);
  }
  svg.line({plot_left_px, plot_bottom_px}, {plot_right_px, plot_bottom_px}, stroke_style("#444444", 1.0));
  svg.text((plot_left_px + plot_right_px) / 2.0, plot_bottom_px + look.footer_px - 10.0, "simulated time (s)",
           text_style(look.label_font_px, "#222222", "middle"));
  svg.end_group();

  svg.begin_group({}, "gantt-rows");
  std::size_t row = 0;
  for (const auto& [agv, spans] : data.spans) {
    if (row == shown) break;
    const double top_px = plot_top_px + look.row_gap_px + static_cast<double>(row) * (look.row_px + look.row_gap_px);
    svg.begin_group({}, fmt::format("agv-{}", agv));
    svg.text(plot_left_px - 6.0, top_px + look.row_px * 0.75, fmt::format("AGV {}", agv),
             text_style(look.tick_font_px, "#222222", "end"));
    for (const auto& span : spans) {
      const double left_px = x.px(span.from_s);
      svg.rect(left_px, top_px, std::max(x.px(span.to_s) - left_px, 0.0), look.row_px,
               fill_style(agv_state_colour(span.state)));
    }
    svg.end_group();
    ++row;
  }
  svg.end_group();
  draw_legend_column(svg, rows, {legend_x_px, plot_top_px + 12.0}, "legend");
  return svg.finish();
}

}  // namespace

std::vector<Figure> gantt_figures(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits) {
  std::vector<Figure> figures;
  for (const auto& run :
       figure_runs(store, filter, limits,
                   "(EXISTS (SELECT 1 FROM agv_states s WHERE s.run_id = r.run_id) "
                   "OR EXISTS (SELECT 1 FROM events ev WHERE ev.run_id = r.run_id))",
                   "Gantt charts")) {
    const GanttData data = read_gantt(store, run.run_id);
    if (data.spans.empty()) continue;
    figures.emplace_back(run_figure_name("gantt", run), render_gantt(run, data, limits));
  }
  return figures;
}

}  // namespace agvsim::figures
