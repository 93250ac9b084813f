// NURBS curves of LIF edge trajectories (LIF 1.0.0 section 8.3.11): the point at
// a parameter and the length of the curve. Internal to the LIF importer.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <string>
#include <vector>

namespace agvsim::lif {

struct NurbsCurve {
  int degree = 1;
  std::vector<double> knots;    // control points + degree + 1, non-decreasing
  std::vector<Point> points;    // control points
  std::vector<double> weights;  // one per control point, > 0
};

// Why the curve cannot be evaluated (knot count, order, weights, ...), or
// empty when it is well formed.
std::string nurbs_problem(const NurbsCurve& curve);

// The curve's parameter range [knots[degree], knots[points]].
double nurbs_first_parameter(const NurbsCurve& curve);
double nurbs_last_parameter(const NurbsCurve& curve);

// The point at parameter u (clamped to the range), by de Boor's algorithm in
// homogeneous coordinates. The curve must be well formed.
Point nurbs_point(const NurbsCurve& curve, double u);

// The arc length: exact for degree 1 (a polyline); otherwise per knot span,
// chord sums over 64 and 128 samples combined by Richardson extrapolation (the
// chord sum's error falls with the square of the step), well below a
// millimetre for warehouse curves.
double nurbs_length_m(const NurbsCurve& curve);

}  // namespace agvsim::lif
