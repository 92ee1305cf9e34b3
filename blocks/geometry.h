// Plane geometry under Formica's convention: the ground is the X-Z plane, Y is up, and a
// heading h is measured from +Z towards +X, so a robot at heading h moves along
// (sin h, cos h). Since the world is right-handed, +X is on the left of a robot facing +Z:
// a growing heading is a turn to the left (counter-clockwise seen from above).
//
// Pure functions, shared by the math, drive and formation blocks and their tests.
#pragma once

#include <cmath>
#include <numbers>

namespace formica::geometry {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Vec2 {
  double x = 0;
  double z = 0;
};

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

inline double norm(Vec2 v) {
  return std::hypot(v.x, v.z);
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
