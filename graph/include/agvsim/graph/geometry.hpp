// Plane geometry the importer and the renderer share: points, rectangles, segments.
#pragma once

#include "agvsim/graph/layout.hpp"

namespace agvsim {

// Strictly inside (touching the border is allowed: nodes sit at rack faces).
bool strictly_inside(Point p, const Obstacle& rect);
// True when the open segment a-b passes through the rectangle's interior.
bool segment_crosses_interior(Point a, Point b, const Obstacle& rect);
bool inside_outline(Point p, Outline outline);
// Heading of the vector a -> b in radians, in (-pi, pi].
double heading_rad(Point a, Point b);
// Smallest signed rotation from one heading to another, in (-pi, pi].
double turn_angle_rad(double from_rad, double to_rad);

}  // namespace agvsim
