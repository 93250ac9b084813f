#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace agvsim {
namespace {
// Tolerance for "on the border" so that nodes placed exactly at a rack face count as outside.
constexpr double kEpsilon_m = 1e-9;
}  // namespace

bool strictly_inside(Point p, const Obstacle& r) {
  return p.x_m > r.x_m + kEpsilon_m && p.x_m < r.x_m + r.width_m - kEpsilon_m &&
         p.y_m > r.y_m + kEpsilon_m && p.y_m < r.y_m + r.height_m - kEpsilon_m;
}

bool segment_crosses_interior(Point a, Point b, const Obstacle& r) {
  // Liang-Barsky clipping against the shrunken rectangle: the segment enters the
  // interior when the clipped parameter interval is non-empty.
  const double x0 = r.x_m + kEpsilon_m, x1 = r.x_m + r.width_m - kEpsilon_m;
  const double y0 = r.y_m + kEpsilon_m, y1 = r.y_m + r.height_m - kEpsilon_m;
  if (x0 >= x1 || y0 >= y1) return false;
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x_m - x0, x1 - a.x_m, a.y_m - y0, y1 - a.y_m};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] <= 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  return true;
}

bool inside_outline(Point p, Outline o) {
  return p.x_m >= o.min_x_m - kEpsilon_m && p.y_m >= o.min_y_m - kEpsilon_m &&
         p.x_m <= o.max_x_m() + kEpsilon_m && p.y_m <= o.max_y_m() + kEpsilon_m;
}

double heading_rad(Point a, Point b) { return std::atan2(b.y_m - a.y_m, b.x_m - a.x_m); }

double turn_angle_rad(double from_rad, double to_rad) {
  double d = std::remainder(to_rad - from_rad, 2.0 * std::numbers::pi);
  if (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return d;
}

}  // namespace agvsim
