#include "agvsim/io/scenario_identity.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>

namespace agvsim {
namespace {

// FNV-1a, 64 bits (Fowler, Noll, Vo): fast, stable, and enough to tell
// scenarios apart; this is no cryptographic use.
class Fnv1a64 {
 public:
  void add(std::string_view text) {
    for (const char ch : text) {
      hash_ ^= static_cast<std::uint8_t>(ch);
      hash_ *= kPrime;
    }
    // A separator, so ("ab", "c") and ("a", "bc") differ.
    hash_ ^= 0x1fU;
    hash_ *= kPrime;
  }
  void add(double value) { add(fmt::format("{}", value)); }
  std::uint64_t value() const { return hash_; }

 private:
  static constexpr std::uint64_t kOffset = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t hash_ = kOffset;
};

std::string stem_of(std::string_view path) {
  std::filesystem::path p{std::string(path)};
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "data/paper/"
  return p.stem().string();
}

}  // namespace

KeyValues describe_scenario_settings(const SimulationConfig& c, std::size_t fleet_size) {
  KeyValues s{
      {"agv_count", fmt::format("{}", fleet_size)},
      {"max_speed_mps", fmt::format("{}", c.motion.max_speed_mps)},
      {"max_reverse_speed_mps", fmt::format("{}", c.motion.max_reverse_speed_mps)},
      {"max_turn_rate_radps", fmt::format("{}", c.motion.max_turn_rate_radps)},
      {"acceleration_mps2", fmt::format("{}", c.motion.acceleration_mps2)},
      {"following_gap_m", fmt::format("{}", c.motion.following_gap_m)},
      {"halt_duration_s", fmt::format("{}", c.motion.halt_duration_s)},
      {"load_duration_s", fmt::format("{}", c.motion.load_duration_s)},
      {"unload_duration_s", fmt::format("{}", c.motion.unload_duration_s)},
      {"idle", std::string(to_string(c.idle))},
      {"battery_capacity_j", fmt::format("{}", c.battery.capacity_j)},
      {"initial_soc", fmt::format("{}", c.battery.initial_soc)},
      {"low_soc", fmt::format("{}", c.battery.low_soc)},
      {"target_soc", fmt::format("{}", c.battery.target_soc)},
      {"cc_until_soc", fmt::format("{}", c.battery.cc_until_soc)},
      {"charge_power_w", fmt::format("{}", c.battery.charge_power_w)},
      {"mtbf_s", fmt::format("{}", c.breakdowns.mtbf_s)},
      {"response_s", fmt::format("{}", c.breakdowns.response_s)},
      {"repair_s", fmt::format("{}", c.breakdowns.repair_s)},
      {"stock", c.stock.enabled ? "on" : "off"},
      {"stock_default_capacity", fmt::format("{}", c.stock.default_capacity)},
      {"stock_default_fill", fmt::format("{}", c.stock.default_fill)},
      {"shift_s", c.shift_s ? fmt::format("{}", *c.shift_s) : std::string("none")},
      {"bay_admission_nodes", fmt::format("{}", c.cul_de_sac_admission_max_nodes)},
      {"max_agvs_per_bay", fmt::format("{}", c.max_agvs_per_bay)},
  };
  if (c.unresolvable_deadlock_retry_s) {
    s.emplace_back("deadlock_retry_s", fmt::format("{}", *c.unresolvable_deadlock_retry_s));
  }
  return s;
}

std::string scenario_fingerprint(const Layout& layout, const std::vector<Task>& tasks,
                                 std::string_view energy_preset, const KeyValues& settings,
                                 std::string_view tasks_generator) {
  Fnv1a64 h;
  h.add(fmt::format("nodes {}", layout.node_count()));
  for (const Node& n : layout.nodes()) {
    h.add(n.id);
    h.add(to_string(n.kind));
    h.add(n.position.x_m);
    h.add(n.position.y_m);
  }
  h.add(fmt::format("aisles {}", layout.aisle_count()));
  for (const Aisle& a : layout.aisles()) {
    h.add(layout.node(a.from).id);
    h.add(layout.node(a.to).id);
    h.add(a.length_m);
    h.add(to_string(a.direction));
    h.add(static_cast<double>(a.lanes));
    h.add(a.max_speed_mps);
  }
  if (!tasks_generator.empty()) {
    h.add("generated tasks");
    h.add(tasks_generator);
  }
  h.add(fmt::format("tasks {}", tasks_generator.empty() ? tasks.size() : 0));
  for (const Task& t : tasks) {
    if (!tasks_generator.empty()) break;
    h.add(t.id);
    h.add(to_string(t.type));
    for (NodeIndex n : t.load_nodes) h.add(layout.node(n).id);
    h.add("|");
    for (NodeIndex n : t.unload_nodes) h.add(layout.node(n).id);
    h.add(t.release_s);
    h.add(t.due_s ? fmt::format("{}", *t.due_s) : std::string("-"));
    h.add(static_cast<double>(t.priority));
    h.add(t.payload_kg ? fmt::format("{}", *t.payload_kg) : std::string("-"));
    h.add(t.agv ? fmt::format("{}", *t.agv) : std::string("-"));
  }
  h.add(energy_preset);
  for (const auto& [key, value] : settings) {
    h.add(key);
    h.add(value);
  }
  return fmt::format("{:016x}", h.value());
}

std::string default_scenario_name(std::string_view layout_path, std::string_view tasks_path) {
  const std::string layout = stem_of(layout_path);
  const std::string tasks = stem_of(tasks_path);
  if (tasks.empty()) return layout;
  return layout + "/" + tasks;
}

}  // namespace agvsim
