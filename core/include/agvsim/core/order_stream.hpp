// A shift's orders arriving over time: a non-homogeneous Poisson process of
// transfer orders, its rate shaped by a daily profile, each order's type
// drawn from a mix and its endpoints from the layout's nodes as the type
// requires (delivered: a door to a rack slot; transported: a rack slot to a
// door; relocated: a rack slot to another). Reproducible from the seed.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace agvsim {

// flat: constant rate; waves: three waves per shift (arrivals bunch as
// trucks come in); peak: one peak in the middle of the shift.
// Every profile averages to the nominal rate over the shift.
enum class ArrivalProfile : std::uint8_t { flat, waves, peak };
std::string_view to_string(ArrivalProfile profile);
std::optional<ArrivalProfile> parse_arrival_profile(std::string_view text);

// The rate at a point of the shift (shift_fraction = t / shift length, in
// [0, 1)) as a multiple of the nominal rate; its mean over the shift is 1.
// flat: 1. waves: 1 - a cos(6 pi f), lowest at the start and end, highest at
// f = 1/6, 1/2, 5/6. peak: 1 - a cos(2 pi f), lowest at the start and end,
// highest at f = 1/2. The factor swings between 1 - a and 1 + a.
double arrival_rate_factor(ArrivalProfile profile, double amplitude, double shift_fraction);

struct OrderStreamConfig {
  double hours = 8.0;
  double rate_per_hour = 125.0;  // mean orders per hour over the shift
  // Relative weights of delivered, transported, relocated (the paper's
  // Table 1 has 12:12:6 of its 30 tasks).
  std::array<double, 3> mix{12.0, 12.0, 6.0};
  ArrivalProfile profile = ArrivalProfile::flat;
  // a in arrival_rate_factor, in [0, 1]: 0.8 makes the busiest moment of waves
  // and peak 9 times as busy as the quietest (1.8 / 0.2). Unused by flat.
  double profile_amplitude = 0.8;
  std::uint64_t seed = 1;
  std::optional<double> due_after_s = 3600.0;  // due_s = release_s + this; unset: no due time
};

// Orders sorted by release time (all in [0, hours * 3600) s), ids "O00001",
// ... Endpoints are node ids drawn uniformly from the layout's door and rack
// nodes (load_name/unload_name hold the id, load_nodes/unload_nodes that one
// node); a relocation's two racks differ. Throws std::invalid_argument when
// the layout lacks the nodes a type with non-zero weight needs (racks, doors,
// two racks for relocations) or a parameter is out of range (hours or rate
// not positive, a negative weight or all weights 0, amplitude outside [0, 1],
// a negative due_after_s).
std::vector<Task> generate_orders(const Layout& layout, const OrderStreamConfig& config);

}  // namespace agvsim
