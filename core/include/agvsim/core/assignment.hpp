// Minimum-cost assignment of rows (AGVs) to columns (orders): as many pairs
// as min(rows, cols), of least total cost among assignments of that size.
// Solved as a min-cost flow with Boost.Graph's successive shortest paths
// (source -> row -> column -> sink, unit capacities), which is the textbook
// reduction (Ahuja, Magnanti, Orlin, "Network Flows", 1993, ch. 12).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace agvsim {

// cost[r][c] >= 0; a pair with cost >= forbidden_cost is never chosen (so
// fewer pairs may come back). Returns (row, col) pairs sorted by row; optimal
// up to a rounding of about 2^-40 of the largest cost (assignment.cpp says
// why). Throws std::invalid_argument for rows of different lengths or a
// negative or NaN cost.
std::vector<std::pair<std::size_t, std::size_t>> min_cost_assignment(
    const std::vector<std::vector<double>>& cost, double forbidden_cost = 1e300);

}  // namespace agvsim
