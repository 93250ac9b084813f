// Random warehouse-like layouts for tests that compare a fast search with a
// plain one: many exact ties, one-way aisles, missing aisles and long cuts.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <random>
#include <string>

namespace agvsim::testing {

// A random warehouse-like graph: nodes on a jittered grid, aisles between
// grid neighbours (some missing, some one-way) and a few long cuts, lengths
// in whole half metres so that many routes tie exactly; with speed limits,
// one aisle in five is limited to 0.5 m/s.
inline Layout random_layout(std::mt19937& rng, int width, int height, bool speed_limits = false) {
  Layout layout;
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      layout.add_node({"n" + std::to_string(x) + "_" + std::to_string(y), NodeKind::waypoint,
                       {2.0 * x + jitter(rng), 2.0 * y + jitter(rng)}, {}});
    }
  }
  std::uniform_int_distribution<int> half_metres(2, 6);
  std::bernoulli_distribution missing(0.1), one_way(0.3);
  const auto index = [&](int x, int y) { return static_cast<NodeIndex>(y * width + x); };
  const auto join = [&](NodeIndex a, NodeIndex b) {
    if (missing(rng)) return;
    const bool forward = one_way(rng);
    const bool flip = forward && std::bernoulli_distribution(0.5)(rng);
    Aisle aisle;
    aisle.from = flip ? b : a;
    aisle.to = flip ? a : b;
    aisle.length_m = 0.5 * half_metres(rng);
    aisle.direction = forward ? AisleDirection::forward : AisleDirection::both;
    if (speed_limits && std::bernoulli_distribution(0.2)(rng)) aisle.max_speed_mps = 0.5;
    layout.add_aisle(aisle);
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (x + 1 < width) join(index(x, y), index(x + 1, y));
      if (y + 1 < height) join(index(x, y), index(x, y + 1));
    }
  }
  std::uniform_int_distribution<int> any_x(0, width - 1), any_y(0, height - 1);
  for (int k = 0; k < width; ++k) {
    const NodeIndex a = index(any_x(rng), any_y(rng)), b = index(any_x(rng), any_y(rng));
    if (a != b && !layout.arc_between(a, b) && !layout.arc_between(b, a)) join(a, b);
  }
  return layout;
}

}  // namespace agvsim::testing
