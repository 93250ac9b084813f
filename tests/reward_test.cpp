// The paper's Eq. 4 reward, term by term, on hand-made transitions.
#include "agvsim/policies/reward.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace agvsim {
namespace {

// Goal at (10, 0); the AGV drives from (2, 0) to (4, 0) along the route.
struct Step {
  EnergyModel energy{};
  RewardContext context;
  Transition transition;

  Step() {
    context.from_position = Point{2.0, 0.0};
    context.to_position = Point{4.0, 0.0};
    context.goal_position = Point{10.0, 0.0};
    context.route_from_m = 8.0;
    context.route_to_m = 6.0;
    context.route_speed_mps = 1.0;
    context.energy = &energy;
    transition.speed_mps = 1.0;
    transition.duration_s = 2.0;
    transition.distance_m = 2.0;
    transition.energy_j = 200.0;  // paper preset: 100 W for 2 s
  }
};

TEST(Reward, PositionTermIsPositiveWhenCloserToTheGoal) {
  Step s;
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.d_position_m, 2.0);
  EXPECT_DOUBLE_EQ(r.position, 0.2 * 2.0);
}

TEST(Reward, PositionTermIsNegativeWhenFartherFromTheGoal) {
  Step s;
  std::swap(s.context.from_position, s.context.to_position);
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.d_position_m, -2.0);
  EXPECT_LT(r.position, 0.0);
}

TEST(Reward, PositionUsesEuclideanDistanceInMetres) {
  Step s;
  s.context.from_position = Point{10.0, 4.0};  // 4 m away
  s.context.to_position = Point{13.0, 0.0};    // 3 m away
  EXPECT_DOUBLE_EQ(compute_reward(RewardConfig{}, s.transition, s.context).d_position_m, 1.0);
}

TEST(Reward, VelocityTermRewardsForwardAndPenalisesReversing) {
  Step s;
  const RewardConfig config;
  const double forward = compute_reward(config, s.transition, s.context).velocity;
  EXPECT_DOUBLE_EQ(forward, 0.1 * 1.0 * 1.0);
  s.transition.speed_mps = -1.0;
  EXPECT_DOUBLE_EQ(compute_reward(config, s.transition, s.context).velocity, -forward);
}

TEST(Reward, VelocityTermShrinksWithTheTurnRate) {
  Step s;
  s.transition.turn_rad = std::numbers::pi / 2.0;
  s.transition.duration_s = std::numbers::pi / 2.0 + 2.0;
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  const double omega = (std::numbers::pi / 2.0) / (std::numbers::pi / 2.0 + 2.0);
  EXPECT_DOUBLE_EQ(r.omega_radps, omega);
  EXPECT_DOUBLE_EQ(r.velocity, 0.1 * std::cos(omega));
  s.transition.turn_rad = -s.transition.turn_rad;  // cos is even: left and right alike
  EXPECT_DOUBLE_EQ(compute_reward(RewardConfig{}, s.transition, s.context).velocity, r.velocity);
}

TEST(Reward, HaltHasNoVelocityTerm) {
  Step s;
  s.transition.action = Action::halt;
  s.transition.speed_mps = 0.0;
  EXPECT_DOUBLE_EQ(compute_reward(RewardConfig{}, s.transition, s.context).velocity, 0.0);
}

TEST(Reward, TargetEnergyIsTheRouteEnergyOfTheProgressMade) {
  Step s;
  // 2 m of route progress at 1 m/s under the paper preset: 100 W * 2 s.
  EXPECT_DOUBLE_EQ(target_energy_j(s.context), 200.0);
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.e_target_j, 200.0);
  EXPECT_DOUBLE_EQ(r.e_agv_j, 200.0);
  EXPECT_DOUBLE_EQ(r.energy, 0.0);  // driving the route spends exactly its energy
}

TEST(Reward, EnergyTermPenalisesEnergyTheRouteWouldNotSpend) {
  Step s;
  s.context.route_to_m = 10.0;  // drove away from the goal: no progress
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.e_target_j, 0.0);
  EXPECT_DOUBLE_EQ(r.energy, 0.5 * 0.01 * (0.0 - 200.0));
}

TEST(Reward, HaltingCostsItsStationaryEnergy) {
  Step s;
  s.context.to_position = s.context.from_position;
  s.context.route_to_m = s.context.route_from_m;
  s.transition.speed_mps = 0.0;
  s.transition.duration_s = 1.0;
  s.transition.energy_j = s.energy.stationary_j(1.0);  // 30 J
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.energy, 0.5 * 0.01 * -30.0);
  EXPECT_DOUBLE_EQ(r.position, 0.0);
}

TEST(Reward, UnreachableGoalGivesNoTargetEnergy) {
  Step s;
  s.context.route_from_m = std::numeric_limits<double>::infinity();
  s.context.route_to_m = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(target_energy_j(s.context), 0.0);
}

TEST(Reward, CollisionTermsAreMinusFiftyOnACollisionAndFiftyOtherwise) {
  Step s;
  RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.c_agv, 50.0);
  EXPECT_DOUBLE_EQ(r.c_obstacles, 50.0);
  s.transition.refused = true;
  r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.c_agv, -50.0);
  EXPECT_DOUBLE_EQ(r.agv_collision, 0.1 * -50.0);
  EXPECT_DOUBLE_EQ(r.c_obstacles, 50.0);
  s.transition.refused = false;
  s.transition.invalid = true;
  r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.c_agv, 50.0);
  EXPECT_DOUBLE_EQ(r.c_obstacles, -50.0);
  EXPECT_DOUBLE_EQ(r.obstacle_collision, 0.1 * -50.0);
}

TEST(Reward, TotalIsTheSumOfTheWeightedTerms) {
  Step s;
  s.transition.energy_j = 260.0;
  s.transition.refused = true;
  const RewardTerms r = compute_reward(RewardConfig{}, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.total,
                   r.position + r.velocity + r.energy + r.agv_collision + r.obstacle_collision);
  EXPECT_DOUBLE_EQ(r.total, 0.4 + 0.1 + 0.5 * 0.01 * -60.0 - 5.0 + 5.0);
}

TEST(Reward, EveryWeightAndCoefficientIsApplied) {
  Step s;
  s.transition.energy_j = 300.0;
  RewardConfig config;
  config.k_position = 1.0;
  config.k_velocity = 2.0;
  config.k_energy = 3.0;
  config.k_agv_collision = 4.0;
  config.k_obstacle_collision = 5.0;
  config.velocity_coefficient_s_per_m = 0.5;
  config.energy_coefficient_per_j = 0.1;
  config.collision_value = -7.0;
  config.no_collision_value = 1.0;
  s.transition.invalid = true;
  const RewardTerms r = compute_reward(config, s.transition, s.context);
  EXPECT_DOUBLE_EQ(r.position, 2.0);
  EXPECT_DOUBLE_EQ(r.velocity, 2.0 * 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(r.energy, 3.0 * 0.1 * (200.0 - 300.0));
  EXPECT_DOUBLE_EQ(r.agv_collision, 4.0);
  EXPECT_DOUBLE_EQ(r.obstacle_collision, 5.0 * -7.0);
}

TEST(Reward, TargetEnergyFollowsThePhysicalPresetWithPayload) {
  Step s;
  EnergyConfig physical;
  physical.preset = EnergyPreset::physical;
  const EnergyModel model(physical);
  s.context.energy = &model;
  s.context.payload_kg = 100.0;
  EXPECT_DOUBLE_EQ(target_energy_j(s.context), model.drive_j(2.0, 1.0, 100.0, false));
  s.context.payload_kg = 0.0;
  EXPECT_LT(target_energy_j(s.context), model.drive_j(2.0, 1.0, 100.0, false));
}

}  // namespace
}  // namespace agvsim
