// NURBS evaluation for LIF trajectories (de Boor, The NURBS Book ch. 2 and 4).
#include "lif_nurbs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace agvsim::lif {
namespace {

struct Homogeneous {
  double wx = 0.0, wy = 0.0, w = 0.0;
};

// The knot span k with knots[k] <= u < knots[k + 1] among the curve's spans
// (the last non-empty span for u at the end of the range).
std::size_t knot_span(const NurbsCurve& curve, double u) {
  const auto p = static_cast<std::size_t>(curve.degree);
  const std::size_t n = curve.points.size();
  if (u >= curve.knots[n]) {
    std::size_t k = n - 1;
    while (k > p && curve.knots[k] >= curve.knots[n]) --k;
    return k;
  }
  const auto it = std::upper_bound(curve.knots.begin() + static_cast<std::ptrdiff_t>(p),
                                   curve.knots.begin() + static_cast<std::ptrdiff_t>(n), u);
  return static_cast<std::size_t>(it - curve.knots.begin()) - 1;
}

}  // namespace

std::string nurbs_problem(const NurbsCurve& curve) {
  if (curve.degree < 1) return fmt::format("degree must be at least 1, got {}", curve.degree);
  const auto p = static_cast<std::size_t>(curve.degree);
  if (curve.points.size() < p + 1) {
    return fmt::format("a curve of degree {} needs at least {} control points, got {}", p, p + 1, curve.points.size());
  }
  if (curve.knots.size() != curve.points.size() + p + 1) {
    return fmt::format("knotVector has {} values, expected {} (control points + degree + 1)", curve.knots.size(),
                       curve.points.size() + p + 1);
  }
  if (!std::is_sorted(curve.knots.begin(), curve.knots.end())) return "knotVector is not non-decreasing";
  if (!(nurbs_first_parameter(curve) < nurbs_last_parameter(curve))) {
    return "knotVector leaves the curve no parameter range";
  }
  if (curve.weights.size() != curve.points.size()) return "one weight per control point expected";
  for (const double w : curve.weights) {
    if (!(w > 0.0)) return fmt::format("weights must be positive, got {}", w);
  }
  return {};
}

double nurbs_first_parameter(const NurbsCurve& curve) { return curve.knots[static_cast<std::size_t>(curve.degree)]; }

double nurbs_last_parameter(const NurbsCurve& curve) { return curve.knots[curve.points.size()]; }

Point nurbs_point(const NurbsCurve& curve, double u) {
  u = std::clamp(u, nurbs_first_parameter(curve), nurbs_last_parameter(curve));
  const auto p = static_cast<std::size_t>(curve.degree);
  const std::size_t k = knot_span(curve, u);
  std::vector<Homogeneous> d(p + 1);
  for (std::size_t j = 0; j <= p; ++j) {
    const std::size_t i = j + k - p;
    const double w = curve.weights[i];
    d[j] = {curve.points[i].x_m * w, curve.points[i].y_m * w, w};
  }
  for (std::size_t r = 1; r <= p; ++r) {
    for (std::size_t j = p; j >= r; --j) {
      const std::size_t i = j + k - p;
      const double left = curve.knots[i];
      const double right = curve.knots[i + p + 1 - r];
      const double alpha = right > left ? (u - left) / (right - left) : 0.0;
      d[j] = {(1.0 - alpha) * d[j - 1].wx + alpha * d[j].wx, (1.0 - alpha) * d[j - 1].wy + alpha * d[j].wy,
              (1.0 - alpha) * d[j - 1].w + alpha * d[j].w};
    }
  }
  return {d[p].wx / d[p].w, d[p].wy / d[p].w};
}

double nurbs_length_m(const NurbsCurve& curve) {
  const auto chord_sum = [&](double from, double to, int samples) {
    double length = 0.0;
    Point previous = nurbs_point(curve, from);
    for (int s = 1; s <= samples; ++s) {
      const double u = s == samples ? to : from + (to - from) * s / samples;
      const Point next = nurbs_point(curve, u);
      length += distance_m(previous, next);
      previous = next;
    }
    return length;
  };
  double total_m = 0.0;
  const auto p = static_cast<std::size_t>(curve.degree);
  if (p == 1) {
    // Degree 1 is the polyline through the control points whatever the
    // weights (they only move the parameter along each segment): exact. The
    // segment from point i-1 to i is traced over [knots[i], knots[i+1]]; a
    // doubled knot makes the curve jump there instead.
    for (std::size_t i = 1; i < curve.points.size(); ++i) {
      if (curve.knots[i] < curve.knots[i + 1]) total_m += distance_m(curve.points[i - 1], curve.points[i]);
    }
    return total_m;
  }
  for (std::size_t k = p; k < curve.points.size(); ++k) {
    const double from = curve.knots[k];
    const double to = curve.knots[k + 1];
    if (!(to > from)) continue;
    // Each span is a smooth rational polynomial, so the chord sums converge
    // as h^2 and one Richardson step removes that term.
    const double coarse = chord_sum(from, to, 64);
    const double fine = chord_sum(from, to, 128);
    total_m += fine + (fine - coarse) / 3.0;
  }
  return total_m;
}

}  // namespace agvsim::lif
