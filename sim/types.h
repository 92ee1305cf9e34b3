// Small value types shared by the world's subsystems: 2D vectors in the ground plane,
// poses, and references to the bodies a robot can meet.
//
// Axes (DESIGN.md "World"): Y is up, the ground is the X-Z plane, and a heading is measured
// from +Z towards +X. A robot at heading h moves along (sin h, cos h) in (x, z). Seen from
// above (+Y), a growing heading is a counter-clockwise, i.e. left, turn: +X is on the left
// of a robot facing +Z.
#pragma once

#include <cmath>
#include <compare>
#include <cstdint>
#include <numbers>

namespace formica::sim {

/// A point or direction in the ground plane.
struct Vec2 {
  double x = 0;
  double z = 0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.z}; }
  friend bool operator==(Vec2, Vec2) = default;
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.z * b.z;
}
// Not std::hypot: glibc's is several times slower, and no plan length comes near overflow.
inline double length(Vec2 a) {
  return std::sqrt(a.x * a.x + a.z * a.z);
}
/// Unit vector of a heading: (sin h, cos h).
inline Vec2 heading_dir(double heading) {
  return {std::sin(heading), std::cos(heading)};
}
/// Left-hand normal of a heading direction; for heading 0 (+Z) it is +X.
inline Vec2 left_of(Vec2 dir) {
  return {dir.z, -dir.x};
}
/// Heading of a direction, in (-pi, pi].
inline double heading_of(Vec2 dir) {
  return std::atan2(dir.x, dir.z);
}

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  // remainder() yields [-pi, pi]; fold -pi onto pi so the interval is half-open.
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

inline constexpr double deg(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

/// Position in the ground plane plus heading (rad, from +Z towards +X).
struct Pose2 {
  double x = 0;
  double z = 0;
  double heading = 0;
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// Obstacles can be removed, so they are named by a handle: a slot index and the slot's
/// generation when the obstacle was made. A stale handle never names a newer obstacle.
struct ObstacleId {
  uint32_t index = UINT32_MAX;
  uint32_t generation = 0;
  bool valid() const { return index != UINT32_MAX; }
  friend auto operator<=>(const ObstacleId&, const ObstacleId&) = default;
};

/// What a robot touched or saw: another robot (by index), an obstacle, or the ground.
struct BodyRef {
  enum class Kind : uint8_t { None, Ground, Robot, Obstacle };
  Kind kind = Kind::None;
  uint32_t index = 0;       // robot index, or obstacle slot
  uint32_t generation = 0;  // obstacles only
  static BodyRef robot(int i) { return {Kind::Robot, static_cast<uint32_t>(i), 0}; }
  static BodyRef obstacle(ObstacleId id) { return {Kind::Obstacle, id.index, id.generation}; }
  friend auto operator<=>(const BodyRef&, const BodyRef&) = default;
};

}  // namespace formica::sim
