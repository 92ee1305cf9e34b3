// Plane geometry under Formica's convention: the ground is the X-Z plane, Y is up, and a
// heading h is measured from +Z towards +X, so a robot at heading h moves along
// (sin h, cos h). Since the world is right-handed, +X is on the left of a robot facing +Z:
// a growing heading is a turn to the left (counter-clockwise seen from above).
//
// The one home of these conventions: expressions (wrap_angle), the blocks and the world all
// use this file. Pure functions.
#pragma once

#include <cmath>
#include <numbers>

namespace formica::geometry {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Vec2 {
  double x = 0;
  double z = 0;
  friend bool operator==(Vec2, Vec2) = default;
};

/// A position in the ground plane and a heading (rad, from +Z towards +X).
struct Pose {
  double x = 0;
  double z = 0;
  double heading = 0;
  Vec2 position() const { return {x, z}; }
  friend bool operator==(const Pose&, const Pose&) = default;
};

inline constexpr double deg(double degrees) {
  return degrees * kPi / 180.0;
}

/// An angle wrapped to (-pi, pi]. std::remainder is exact, so multiples of 2 pi do not
/// accumulate rounding error; it returns [-pi, pi], and -pi is moved to +pi.
inline double wrap_angle(double a) {
  double r = std::remainder(a, kTwoPi);
  if (r <= -kPi) r += kTwoPi;
  return r;
}

/// Unit vector of a heading.
inline Vec2 direction(double heading) {
  return {std::sin(heading), std::cos(heading)};
}

/// The heading of a vector: atan2(x, z), because the heading is measured from +Z. The caller
/// must exclude the zero vector, whose heading is undefined.
inline double heading_of(Vec2 v) {
  return std::atan2(v.x, v.z);
}

/// Rotates a vector by `angle` in the heading sense: a vector at heading h ends up at
/// heading h + angle.
inline Vec2 rotate(Vec2 v, double angle) {
  double c = std::cos(angle);
  double s = std::sin(angle);
  return {v.x * c + v.z * s, v.z * c - v.x * s};
}

/// Length of a vector without overflow (std::hypot): for values that come from users.
inline double norm(Vec2 v) {
  return std::hypot(v.x, v.z);
}
/// Length by sqrt(x^2 + z^2): several times faster than glibc's hypot, for the world's own
/// geometry, where no length comes near overflow.
inline double length(Vec2 v) {
  return std::sqrt(v.x * v.x + v.z * v.z);
}
/// Left-hand normal of a direction; for heading 0 (+Z) it is +X.
inline Vec2 left_of(Vec2 dir) {
  return {dir.z, -dir.x};
}
inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.z * b.z;
}
inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.z + b.z};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.z - b.z};
}
inline Vec2 operator*(double k, Vec2 v) {
  return {k * v.x, k * v.z};
}

}  // namespace formica::geometry
