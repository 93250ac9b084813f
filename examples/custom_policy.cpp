// Plugging a routing policy of your own into the engine: a few lines that
// implement agvsim::RoutingPolicy. This one follows the shortest route; when
// the next node is taken it first halts for a second (giving way), and only
// if it is still taken does it queue for it like everyone else.
//
//   example_custom_policy [LAYOUT_DIR [TASKS_CSV]]   (defaults: the paper's warehouse)
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"

#include <fmt/format.h>

#include <exception>
#include <string>
#include <vector>

namespace {

class PoliteShortestPolicy final : public agvsim::RoutingPolicy {
 public:
  explicit PoliteShortestPolicy(const agvsim::Layout& layout) : planner_(layout) {}
  std::string_view name() const override { return "polite-shortest"; }

  agvsim::Decision decide(const agvsim::DecisionContext& ctx) override {
    const agvsim::Route route = planner_.shortest_route(ctx.node, ctx.goal);
    if (route.nodes.size() < 2) return agvsim::Decision::act(agvsim::Action::halt);
    const agvsim::NodeIndex next = route.nodes[1];
    if (gave_way_.size() <= ctx.agv) gave_way_.resize(ctx.agv + 1, false);
    // Asked again right after a refusal: queue, so the engine sees the wait
    // (and can break a deadlock); halting forever would hide it.
    if (ctx.refused_to == next) return agvsim::Decision::go_to(next);
    if (!ctx.world->can_move(ctx.agv, next) && !gave_way_[ctx.agv]) {
      gave_way_[ctx.agv] = true;
      return agvsim::Decision::act(agvsim::Action::halt);
    }
    gave_way_[ctx.agv] = false;
    return agvsim::Decision::go_to(next);
  }

 private:
  agvsim::RoutePlanner planner_;
  std::vector<bool> gave_way_;  // per AGV: halted once already for the current block
};

}  // namespace

int main(int argc, char** argv) {
  const std::string data = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
  const std::string layout_path = argc > 1 ? argv[1] : data;
  const std::string tasks_path = argc > 2 ? argv[2] : data + "/tasks.csv";
  try {
    const agvsim::Layout layout = agvsim::load_layout(layout_path);
    const auto tasks = agvsim::load_tasks(tasks_path, layout);
    PoliteShortestPolicy policy(layout);
    agvsim::Simulation sim(layout, tasks, agvsim::SimulationConfig{}, policy);
    const agvsim::RunResult r = sim.run();
    fmt::print("{}: {} of {} tasks in {:.1f} s, {:.1f} kJ ({:.2f} x lower bound), {} conflicts\n",
               policy.name(), r.tasks_completed, tasks.size(), r.makespan_s,
               r.total_energy_j / 1e3, r.total_energy_j / r.energy_lower_bound_j,
               r.conflict_count());
    return r.status == agvsim::RunStatus::completed ? 0 : 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  }
}
