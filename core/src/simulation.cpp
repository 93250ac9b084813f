#include "agvsim/core/simulation.hpp"

#include "simulation_engine.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace agvsim {

Simulation::Simulation(const Layout& layout, std::vector<Task> tasks, SimulationConfig config,
                       RoutingPolicy& policy, std::unique_ptr<DeadlockResolver> resolver,
                       std::unique_ptr<Dispatcher> dispatcher)
    : engine_(std::make_unique<SimulationEngine>(layout, std::move(tasks), config, policy,
                                                 std::move(resolver), std::move(dispatcher))) {}

Simulation::~Simulation() = default;

void Simulation::add_observer(SimulationObserver& observer) { engine_->add_observer(observer); }

const std::vector<NodeIndex>& Simulation::home_nodes() const { return engine_->homes(); }

RunResult Simulation::run() { return engine_->run(); }

std::string_view to_string(IdleRule rule) {
  switch (rule) {
    case IdleRule::home: return "home";
    case IdleRule::nearest_park: return "nearest-park";
    case IdleRule::stay: return "stay";
  }
  return "?";
}

std::optional<IdleRule> parse_idle_rule(std::string_view text) {
  for (IdleRule r : {IdleRule::home, IdleRule::nearest_park, IdleRule::stay}) {
    if (to_string(r) == text) return r;
  }
  return std::nullopt;
}

std::vector<NodeIndex> default_home_nodes(const Layout& layout, std::size_t count) {
  auto parks = layout.nodes_of_kind(NodeKind::park);
  if (parks.size() < count) {
    throw std::invalid_argument("the fleet of " + std::to_string(count) + " AGVs needs as many park spots; the layout has " +
                                std::to_string(parks.size()));
  }
  std::sort(parks.begin(), parks.end(), [&](NodeIndex a, NodeIndex b) {
    return layout.node(a).id < layout.node(b).id;
  });
  parks.resize(count);
  return parks;
}

std::vector<NodeIndex> home_nodes_for(const Layout& layout, const std::vector<Task>& tasks, std::size_t count) {
  if (!layout.nodes_of_kind(NodeKind::park).empty()) return default_home_nodes(layout, count);
  // No park spot at all (a MovingAI map): each AGV starts where its first
  // task loads, as a MovingAI agent starts at its start cell.
  std::vector<NodeIndex> homes(count, kNoNode);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::size_t agv = tasks[t].agv.value_or(t);
    if (agv < count && homes[agv] == kNoNode && !tasks[t].load_nodes.empty()) homes[agv] = tasks[t].load_nodes.front();
  }
  std::vector<NodeIndex> seen = homes;
  std::sort(seen.begin(), seen.end());
  if (std::find(homes.begin(), homes.end(), kNoNode) != homes.end() ||
      std::adjacent_find(seen.begin(), seen.end()) != seen.end()) {
    throw std::invalid_argument("the layout has no park spots, so every AGV starts at its first task's load node; "
                                "that needs one task per AGV with distinct load nodes");
  }
  return homes;
}

std::vector<NodeIndex> home_nodes_for(const Layout& layout, const std::vector<Task>& tasks, std::size_t count,
                                      const std::vector<NodeIndex>& start_nodes) {
  if (start_nodes.empty()) return home_nodes_for(layout, tasks, count);
  if (start_nodes.size() != count) {
    throw std::invalid_argument("the fleet of " + std::to_string(count) + " AGVs was given " +
                                std::to_string(start_nodes.size()) + " start nodes");
  }
  std::vector<NodeIndex> seen = start_nodes;
  std::sort(seen.begin(), seen.end());
  if (seen.back() >= layout.node_count()) throw std::invalid_argument("a start node is not a node of the layout");
  if (const auto twice = std::adjacent_find(seen.begin(), seen.end()); twice != seen.end()) {
    throw std::invalid_argument("two AGVs would start at node '" + layout.node(*twice).id + "'");
  }
  return start_nodes;
}

std::size_t fleet_size_for(const std::vector<Task>& tasks) {
  // A file that names the AGV of every task (12 tasks on AGVs 1-6) means
  // that fleet; one that leaves some open puts task i on AGV i, so needs one
  // AGV per task, and more when a task names a higher one.
  std::size_t highest_named = 0;
  bool every_task_named = true;
  for (const Task& t : tasks) {
    if (t.agv) {
      highest_named = std::max(highest_named, *t.agv + 1);
    } else {
      every_task_named = false;
    }
  }
  return every_task_named ? highest_named : std::max(tasks.size(), highest_named);
}

}  // namespace agvsim
