// The paper's per-step reward (Eq. 4 of "Energy-Efficient Multi-AGV Scheduling
// and Routing with Multi-Agent Reinforcement Learning", Section 4.2; weights
// from its Table 2):
//
//   r_i = k1 D_position + k2 C_v v cos(omega) + k3 C_e (E_target - E_i)
//         + k4 C_AGV + k5 C_obstacles
//
// computed from one engine Transition. docs/learning.md gives every term with
// its units; the choices the paper leaves open (C_v, C_e, E_target) are
// documented there and at the fields below.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/graph/layout.hpp"

#include <vector>

namespace agvsim {

struct RewardConfig {
  // Table 2 weights.
  double k_position = 0.2;
  double k_velocity = 0.1;
  double k_energy = 0.5;
  double k_agv_collision = 0.1;
  double k_obstacle_collision = 0.1;
  // C_v, reward per m/s: 1 makes a full-speed step (0.1) as large as the
  // position term of 0.5 m of progress.
  double velocity_coefficient_s_per_m = 1.0;
  // C_e, reward per joule: one second of wasted motion under the paper energy
  // preset (100 J) weighs 0.5, a little more than a metre of progress (0.2).
  double energy_coefficient_per_j = 0.01;
  // C_AGV / C_obstacles: the paper's -50 on a collision, +50 otherwise.
  double collision_value = -50.0;
  double no_collision_value = 50.0;
};

// Facts about the step the Transition does not carry.
struct RewardContext {
  Point from_position;
  Point to_position;
  Point goal_position;
  // Shortest-route (D* Lite / Dijkstra) distance to the goal from the step's
  // start and end nodes; kUnreachable (infinity) when there is no route.
  double route_from_m = 0.0;
  double route_to_m = 0.0;
  double route_speed_mps = 1.0;  // cruise speed along the shortest route
  double payload_kg = 0.0;
  bool accelerate = false;  // drive rest to rest (MotionConfig::acceleration_mps2 > 0)
  const EnergyModel* energy = nullptr;  // non-owning; required
};

// The context of one transition towards `goal`, from the layout, the route
// distances to that goal (metres per node, as RoutePlanner::distances_to
// gives them), the motion limits and the energy model (which must outlive
// the returned context).
RewardContext make_reward_context(const Layout& layout, const Transition& transition,
                                  NodeIndex goal, const std::vector<double>& route_to_goal_m,
                                  const MotionConfig& motion, const EnergyModel& energy,
                                  double payload_kg);

// Raw quantities (with units) and their weighted contributions to the total.
struct RewardTerms {
  double d_position_m = 0.0;   // Euclidean distance to goal before minus after
  double speed_mps = 0.0;      // signed
  double omega_radps = 0.0;    // average angular velocity over the step
  double e_target_j = 0.0;
  double e_agv_j = 0.0;        // E_i
  double c_agv = 0.0;
  double c_obstacles = 0.0;

  double position = 0.0;       // k1 D_position
  double velocity = 0.0;       // k2 C_v v cos(omega)
  double energy = 0.0;         // k3 C_e (E_target - E_i)
  double agv_collision = 0.0;  // k4 C_AGV
  double obstacle_collision = 0.0;  // k5 C_obstacles
  double total = 0.0;
};

// E_target: the energy the shortest route spends to make the progress this
// step made, i.e. driving max(0, route_from_m - route_to_m) metres at
// route_speed_mps; 0 when the step made no progress along the route.
double target_energy_j(const RewardContext& context);

RewardTerms compute_reward(const RewardConfig& config, const Transition& transition,
                           const RewardContext& context);

}  // namespace agvsim
