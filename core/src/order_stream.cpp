// Orders of a shift as a non-homogeneous Poisson process, sampled by thinning:
// P. A. W. Lewis and G. S. Shedler, "Simulation of nonhomogeneous Poisson
// processes by thinning", Naval Research Logistics Quarterly 26(3):403-413,
// 1979. Candidates arrive as a homogeneous process at the profile's highest
// rate; each is kept with probability rate(t) / highest rate.
//
// Every draw comes from one std::mt19937_64 seeded by the config, in a fixed
// order (gap, acceptance, then type and endpoints of an accepted order), so a
// seed gives the same orders with the same standard library.
#include "agvsim/core/order_stream.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace agvsim {
namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr int kWavesPerShift = 3;

bool is_finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

void check_config(const OrderStreamConfig& config) {
  if (!is_finite_positive(config.hours)) {
    throw std::invalid_argument(
        fmt::format("order stream: hours must be a positive number, got {}", config.hours));
  }
  if (!is_finite_positive(config.rate_per_hour)) {
    throw std::invalid_argument(fmt::format(
        "order stream: rate_per_hour must be a positive number, got {}", config.rate_per_hour));
  }
  double total = 0.0;
  for (std::size_t i = 0; i < config.mix.size(); ++i) {
    const double w = config.mix[i];
    if (!std::isfinite(w) || w < 0.0) {
      throw std::invalid_argument(
          fmt::format("order stream: mix weight of {} must be a finite number >= 0, got {}",
                      to_string(static_cast<TaskType>(i)), w));
    }
    total += w;
  }
  if (total <= 0.0) {
    throw std::invalid_argument(
        "order stream: the mix gives every type weight 0 (delivered:transported:relocated)");
  }
  if (!std::isfinite(config.profile_amplitude) || config.profile_amplitude < 0.0 ||
      config.profile_amplitude > 1.0) {
    throw std::invalid_argument(fmt::format(
        "order stream: profile_amplitude must be in [0, 1], got {}", config.profile_amplitude));
  }
  if (config.due_after_s && (!std::isfinite(*config.due_after_s) || *config.due_after_s < 0.0)) {
    throw std::invalid_argument(fmt::format(
        "order stream: due_after_s must be a finite number >= 0, got {}", *config.due_after_s));
  }
}

double weight_of(const OrderStreamConfig& config, TaskType type) {
  return config.mix[static_cast<std::size_t>(type)];
}

void check_nodes(const OrderStreamConfig& config, std::size_t doors, std::size_t racks) {
  const bool moves_via_door =
      weight_of(config, TaskType::delivered) > 0.0 || weight_of(config, TaskType::transported) > 0.0;
  if (moves_via_door && doors == 0) {
    throw std::invalid_argument(
        "order stream: the layout has no door node, which delivered and transported orders need "
        "(give them weight 0 in the mix)");
  }
  if (moves_via_door && racks == 0) {
    throw std::invalid_argument(
        "order stream: the layout has no rack node, which delivered and transported orders need");
  }
  if (weight_of(config, TaskType::relocated) > 0.0 && racks < 2) {
    throw std::invalid_argument(fmt::format(
        "order stream: relocated orders need two rack nodes, the layout has {} (give them weight 0 "
        "in the mix)",
        racks));
  }
}

double highest_rate_factor(ArrivalProfile profile, double amplitude) {
  return profile == ArrivalProfile::flat ? 1.0 : 1.0 + amplitude;
}

class EndpointDraw {
 public:
  EndpointDraw(const Layout& layout, std::mt19937_64& engine)
      : doors_(layout.nodes_of_kind(NodeKind::door)),
        racks_(layout.nodes_of_kind(NodeKind::rack)),
        engine_(engine) {}

  std::size_t door_count() const { return doors_.size(); }
  std::size_t rack_count() const { return racks_.size(); }

  NodeIndex door() { return doors_[index_below(doors_.size())]; }
  NodeIndex rack() { return racks_[index_below(racks_.size())]; }
  // A rack other than `other`: drawn among the remaining ones, so still uniform.
  NodeIndex rack_other_than(NodeIndex other) {
    assert(racks_.size() >= 2);
    std::size_t i = index_below(racks_.size() - 1);
    if (racks_[i] == other) i = racks_.size() - 1;
    return racks_[i];
  }

 private:
  std::size_t index_below(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(engine_);
  }

  std::vector<NodeIndex> doors_;
  std::vector<NodeIndex> racks_;
  std::mt19937_64& engine_;
};

Task make_order(std::size_t number, TaskType type, NodeIndex load, NodeIndex unload,
                double release_s, const Layout& layout, const OrderStreamConfig& config) {
  Task task;
  task.id = fmt::format("O{:05}", number);
  task.type = type;
  task.load_name = layout.node(load).id;
  task.unload_name = layout.node(unload).id;
  task.load_nodes = {load};
  task.unload_nodes = {unload};
  task.release_s = release_s;
  if (config.due_after_s) task.due_s = release_s + *config.due_after_s;
  return task;
}

}  // namespace

std::string_view to_string(ArrivalProfile profile) {
  switch (profile) {
    case ArrivalProfile::flat: return "flat";
    case ArrivalProfile::waves: return "waves";
    case ArrivalProfile::peak: return "peak";
  }
  return "?";
}

std::optional<ArrivalProfile> parse_arrival_profile(std::string_view text) {
  if (text == "flat") return ArrivalProfile::flat;
  if (text == "waves") return ArrivalProfile::waves;
  if (text == "peak") return ArrivalProfile::peak;
  return std::nullopt;
}

double arrival_rate_factor(ArrivalProfile profile, double amplitude, double shift_fraction) {
  // Both cosines integrate to zero over a whole shift, so the mean factor is 1.
  const double turn = 2.0 * std::numbers::pi * shift_fraction;
  switch (profile) {
    case ArrivalProfile::flat: return 1.0;
    case ArrivalProfile::waves: return 1.0 - amplitude * std::cos(kWavesPerShift * turn);
    case ArrivalProfile::peak: return 1.0 - amplitude * std::cos(turn);
  }
  return 1.0;
}

std::vector<Task> generate_orders(const Layout& layout, const OrderStreamConfig& config) {
  check_config(config);
  std::mt19937_64 engine(config.seed);
  EndpointDraw endpoints(layout, engine);
  check_nodes(config, endpoints.door_count(), endpoints.rack_count());

  const double shift_s = config.hours * kSecondsPerHour;
  const double highest = highest_rate_factor(config.profile, config.profile_amplitude);
  const double candidate_rate_per_s = config.rate_per_hour * highest / kSecondsPerHour;
  std::exponential_distribution<double> gap_s(candidate_rate_per_s);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::discrete_distribution<int> type_of(config.mix.begin(), config.mix.end());

  std::vector<Task> orders;
  orders.reserve(static_cast<std::size_t>(config.rate_per_hour * config.hours));
  for (double t_s = gap_s(engine); t_s < shift_s; t_s += gap_s(engine)) {
    const double factor = arrival_rate_factor(config.profile, config.profile_amplitude, t_s / shift_s);
    if (unit(engine) * highest >= factor) continue;
    const auto type = static_cast<TaskType>(type_of(engine));
    NodeIndex load = kNoNode;
    NodeIndex unload = kNoNode;
    switch (type) {
      case TaskType::delivered:
        load = endpoints.door();
        unload = endpoints.rack();
        break;
      case TaskType::transported:
        load = endpoints.rack();
        unload = endpoints.door();
        break;
      case TaskType::relocated:
        load = endpoints.rack();
        unload = endpoints.rack_other_than(load);
        break;
    }
    orders.push_back(make_order(orders.size() + 1, type, load, unload, t_s, layout, config));
  }
  return orders;
}

}  // namespace agvsim
