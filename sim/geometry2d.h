// Plane geometry of footprints: what the laser, the clearance metric and the spatial grid
// see of a body. A footprint is the body's outline in the X-Z plane plus the height band
// it occupies, so a ray at the laser's height can skip bodies below or above it.
#pragma once

#include <array>
#include <optional>

#include "sim/types.h"

namespace formica::sim {

struct Footprint {
  enum class Shape : uint8_t { Box, Circle };
  Shape shape = Shape::Box;
  Vec2 center;
  Vec2 axis{0, 1};         // box: unit vector of its length (local +Z)
  double half_length = 0;  // box: along axis
  double half_width = 0;   // box: along left_of(axis)
  double radius = 0;       // circle
  double y_min = 0;        // height band, m above the ground
  double y_max = 0;
  BodyRef owner;

  static Footprint box(Vec2 center, double heading, double length, double width);
  static Footprint circle(Vec2 center, double radius);

  /// Radius of the smallest circle about `center` holding the footprint.
  double bounding_radius() const;
  bool spans_height(double y) const { return y >= y_min && y <= y_max; }
};

/// Corners of a box footprint, counter-clockwise seen from above.
std::array<Vec2, 4> corners(const Footprint& box);

/// Distance along a unit-direction ray from `origin` to the footprint's outline, if the ray
/// meets it within `max_t`. An origin inside the footprint reads 0.
std::optional<double> ray_cast(const Footprint& f, Vec2 origin, Vec2 dir, double max_t);

/// Distance from a point to a footprint; 0 inside.
double distance(const Footprint& f, Vec2 p);

/// Gap between two footprints in the plane; 0 when they overlap. Heights are ignored.
double distance(const Footprint& a, const Footprint& b);

}  // namespace formica::sim
