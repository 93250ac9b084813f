// Minimum-cost assignment as a min-cost flow, solved by successive shortest
// paths with Dijkstra on reduced costs.
// Reference: R. K. Ahuja, T. L. Magnanti, J. B. Orlin, "Network Flows: Theory,
// Algorithms, and Applications", Prentice Hall, 1993: section 9.7
// (successive shortest paths) and chapter 12 (assignments and matchings).
//
// Network: source -> row (capacity 1, cost 0), row -> column (capacity 1,
// cost c) for every allowed pair, column -> sink (capacity 1, cost 0). Every
// augmentation carries one unit, and the flow after k augmentations is a
// least-cost flow of value k, so the final (maximum) flow is a maximum
// matching over the allowed pairs with the least total cost among those.
//
// Floating point: Boost's Dijkstra throws boost::negative_edge on any reduced
// cost below zero, and with fractional costs the reduced costs of zero-cost
// residual arcs come out as -1e-16 after rounding (with plain doubles, about
// one random matrix in four of up to 6 x 6 made it throw). So every cost is
// rounded to a multiple of a power of two small enough for the network's
// sums: all arithmetic inside the algorithm is then exact and the reduced
// costs are exactly non-negative, as in the integer algorithm. The answer is
// optimal for the rounded costs, i.e. within (pairs x quantum) of the
// optimum, the quantum being 2^-43 of the largest cost for a 10 x 10 matrix
// and 2^-38 for 500 x 500. Integer costs (int64) would avoid the rounding
// but not Boost's arithmetic on the "unreachable" distance of a vertex no
// residual path reaches: it adds that distance to the vertex's potential
// every round, which overflows (undefined behaviour) for a signed integer
// but saturates harmlessly to infinity for a double.
#include "agvsim/core/assignment.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/successive_shortest_path_nonnegative_weights.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

using FlowTraits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using FlowGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS, boost::no_property,
    boost::property<
        boost::edge_capacity_t, long,
        boost::property<boost::edge_residual_capacity_t, long,
                        boost::property<boost::edge_reverse_t, FlowTraits::edge_descriptor,
                                        boost::property<boost::edge_weight_t, double>>>>>;
using FlowVertex = FlowTraits::vertex_descriptor;
using FlowEdge = FlowTraits::edge_descriptor;

// A double holds integers up to 2^53 exactly; keep this many bits of headroom
// above the quantised largest cost besides the network-size factor, so that
// potentials (up to ~vertices x largest cost) and sums of them stay exact.
constexpr int kDoubleMantissaBits = 53;
constexpr int kSafetyBits = 4;

// Adds the arc and its residual twin (capacity 0, negated cost); returns the arc.
FlowEdge add_arc(FlowGraph& g, FlowVertex from, FlowVertex to, double cost) {
  const FlowEdge arc = boost::add_edge(from, to, g).first;
  const FlowEdge twin = boost::add_edge(to, from, g).first;
  boost::put(boost::edge_capacity, g, arc, 1L);
  boost::put(boost::edge_capacity, g, twin, 0L);
  boost::put(boost::edge_weight, g, arc, cost);
  boost::put(boost::edge_weight, g, twin, -cost);
  boost::put(boost::edge_reverse, g, arc, twin);
  boost::put(boost::edge_reverse, g, twin, arc);
  return arc;
}

// Exponent e such that rounding every cost to a multiple of 2^e keeps all
// sums the algorithm forms exactly representable.
int quantum_exponent(double largest_cost, std::size_t vertex_count) {
  int largest_exponent = 0;
  std::frexp(largest_cost, &largest_exponent);  // largest_cost < 2^largest_exponent
  int size_bits = 0;
  std::frexp(static_cast<double>(vertex_count), &size_bits);  // vertex_count < 2^size_bits
  return largest_exponent - (kDoubleMantissaBits - size_bits - kSafetyBits);
}

struct AllowedPair {
  std::size_t row = 0;
  std::size_t col = 0;
  FlowEdge arc;
};

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> min_cost_assignment(
    const std::vector<std::vector<double>>& cost, double forbidden_cost) {
  const std::size_t rows = cost.size();
  const std::size_t cols = rows == 0 ? 0 : cost.front().size();
  double largest_cost = 0.0;
  for (std::size_t r = 0; r < rows; ++r) {
    if (cost[r].size() != cols) {
      throw std::invalid_argument("min_cost_assignment: row " + std::to_string(r) + " has " +
                                  std::to_string(cost[r].size()) + " costs, row 0 has " +
                                  std::to_string(cols));
    }
    for (const double c : cost[r]) {
      if (!(c >= 0.0)) {
        throw std::invalid_argument("min_cost_assignment: costs must be >= 0 (row " +
                                    std::to_string(r) + ")");
      }
      if (c < forbidden_cost && std::isfinite(c)) largest_cost = std::max(largest_cost, c);
    }
  }
  if (rows == 0 || cols == 0) return {};

  // Vertices: rows 0..rows-1, columns rows..rows+cols-1, then source and sink.
  const std::size_t vertex_count = rows + cols + 2;
  const FlowVertex source = rows + cols;
  const FlowVertex sink = source + 1;
  FlowGraph g(vertex_count);
  const int exponent = quantum_exponent(largest_cost, vertex_count);
  std::vector<AllowedPair> allowed;
  for (std::size_t r = 0; r < rows; ++r) add_arc(g, source, r, 0.0);
  for (std::size_t c = 0; c < cols; ++c) add_arc(g, rows + c, sink, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double pair_cost = cost[r][c];
      if (pair_cost >= forbidden_cost || !std::isfinite(pair_cost)) continue;
      const double quantised = std::ldexp(std::nearbyint(std::ldexp(pair_cost, -exponent)), exponent);
      allowed.push_back({r, c, add_arc(g, r, rows + c, quantised)});
    }
  }
  if (allowed.empty()) return {};

  boost::successive_shortest_path_nonnegative_weights(g, source, sink);

  // `allowed` is in row order, and a row carries at most one unit of flow.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const AllowedPair& pair : allowed) {
    if (boost::get(boost::edge_residual_capacity, g, pair.arc) == 0) {
      assert((pairs.empty() || pairs.back().first < pair.row) && "a row is matched at most once");
      pairs.emplace_back(pair.row, pair.col);
    }
  }
  return pairs;
}

}  // namespace agvsim
