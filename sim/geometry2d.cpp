#include "sim/geometry2d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace formica::sim {

namespace {

// Separating-axis test for two boxes: they overlap unless one of the four face normals
// separates their projections.
bool boxes_overlap(const Footprint& a, const Footprint& b) {
  const Vec2 d = b.center - a.center;
  const Vec2 axes[4] = {a.axis, left_of(a.axis), b.axis, left_of(b.axis)};
  for (const Vec2& n : axes) {
    const double ra =
        a.half_length * std::abs(dot(a.axis, n)) + a.half_width * std::abs(dot(left_of(a.axis), n));
    const double rb =
        b.half_length * std::abs(dot(b.axis, n)) + b.half_width * std::abs(dot(left_of(b.axis), n));
    if (std::abs(dot(d, n)) > ra + rb) return false;
  }
  return true;
}

}  // namespace

std::array<Vec2, 4> corners(const Footprint& f) {
  const Vec2 u = f.half_length * f.axis;
  const Vec2 v = f.half_width * left_of(f.axis);
  return {f.center + u + v, f.center + u - v, f.center - u - v, f.center - u + v};
}

Footprint Footprint::box(Vec2 center, double heading, double length, double width) {
  Footprint f;
  f.shape = Shape::Box;
  f.center = center;
  f.axis = direction(heading);
  f.half_length = length / 2;
  f.half_width = width / 2;
  return f;
}

Footprint Footprint::circle(Vec2 center, double radius) {
  Footprint f;
  f.shape = Shape::Circle;
  f.center = center;
  f.radius = radius;
  return f;
}

double Footprint::bounding_radius() const {
  return shape == Shape::Circle ? radius : length({half_length, half_width});
}

std::optional<double> ray_cast(const Footprint& f, Vec2 origin, Vec2 dir, double max_t) {
  const Vec2 d = origin - f.center;
  if (f.shape == Footprint::Shape::Circle) {
    // |d + t dir|^2 = r^2 with |dir| = 1: t^2 + 2 b t + c = 0.
    const double b = dot(d, dir);
    const double c = dot(d, d) - f.radius * f.radius;
    if (c <= 0) return 0.0;
    const double disc = b * b - c;
    if (b >= 0 || disc < 0) return std::nullopt;
    const double t = -b - std::sqrt(disc);
    if (t > max_t) return std::nullopt;
    return t;
  }
  // Slab test in the box's own frame.
  const Vec2 v = left_of(f.axis);
  const double o[2] = {dot(d, f.axis), dot(d, v)};
  const double r[2] = {dot(dir, f.axis), dot(dir, v)};
  const double h[2] = {f.half_length, f.half_width};
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (r[k] == 0) {
      if (std::abs(o[k]) > h[k]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / r[k];
    double t0 = (-h[k] - o[k]) * inv;
    double t1 = (h[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return std::nullopt;
  }
  if (t_exit < 0) return std::nullopt;
  const double t = std::max(t_enter, 0.0);
  if (t > max_t) return std::nullopt;
  return t;
}

double distance(const Footprint& f, Vec2 p) {
  const Vec2 d = p - f.center;
  if (f.shape == Footprint::Shape::Circle) return std::max(0.0, length(d) - f.radius);
  const double u = std::max(0.0, std::abs(dot(d, f.axis)) - f.half_length);
  const double v = std::max(0.0, std::abs(dot(d, left_of(f.axis))) - f.half_width);
  return length({u, v});
}

double distance(const Footprint& a, const Footprint& b) {
  using Shape = Footprint::Shape;
  if (a.shape == Shape::Circle && b.shape == Shape::Circle) {
    return std::max(0.0, length(b.center - a.center) - a.radius - b.radius);
  }
  if (a.shape == Shape::Circle) return std::max(0.0, distance(b, a.center) - a.radius);
  if (b.shape == Shape::Circle) return std::max(0.0, distance(a, b.center) - b.radius);
  if (boxes_overlap(a, b)) return 0.0;
  // Two disjoint convex polygons are closest at a vertex of one of them.
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& c : corners(a)) best = std::min(best, distance(b, c));
  for (const Vec2& c : corners(b)) best = std::min(best, distance(a, c));
  return best;
}

}  // namespace formica::sim
