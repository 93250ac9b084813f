// Small hand-made layouts and tasks for engine and policy tests.
#pragma once

#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/graph/layout.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim::testing {

class ScenarioBuilder {
 public:
  ScenarioBuilder& node(const std::string& id, double x, double y,
                        NodeKind kind = NodeKind::waypoint) {
    layout.add_node(Node{id, kind, Point{x, y}, {}});
    return *this;
  }
  ScenarioBuilder& park(const std::string& id, double x, double y) {
    return node(id, x, y, NodeKind::park);
  }
  ScenarioBuilder& edge(const std::string& a, const std::string& b, int lanes = 1,
                        AisleDirection direction = AisleDirection::both) {
    const NodeIndex na = at(a), nb = at(b);
    layout.add_aisle(Aisle{na, nb, distance_m(layout.node(na).position, layout.node(nb).position),
                           direction, kNoSpeedLimit, lanes});
    return *this;
  }
  // Task for the next AGV (task i -> AGV i, as the paper dispatches).
  ScenarioBuilder& task(const std::string& load, const std::string& unload,
                        double release_s = 0.0) {
    Task t;
    t.id = std::to_string(tasks.size() + 1);
    t.load_name = load;
    t.unload_name = unload;
    t.load_nodes = {at(load)};
    t.unload_nodes = {at(unload)};
    t.release_s = release_s;
    t.agv = tasks.size();
    tasks.push_back(t);
    return *this;
  }
  NodeIndex at(const std::string& id) const { return *layout.find(id); }

  Layout layout;
  std::vector<Task> tasks;
};

struct RunOutput {
  RunResult result;
  std::vector<TraceEvent> trace;
};

inline RunOutput run_scenario(const ScenarioBuilder& s, RoutingPolicy& policy,
                              SimulationConfig config = {}) {
  Simulation sim(s.layout, s.tasks, config, policy);
  TraceRecorder trace;
  sim.add_observer(trace);
  RunOutput out{sim.run(), std::move(trace.events)};
  const auto violations = validate(s.layout, out.trace);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  return out;
}

}  // namespace agvsim::testing
