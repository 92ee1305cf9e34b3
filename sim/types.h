// Small value types shared by the world's subsystems: 2D vectors in the ground plane and
// poses (engine/core/geometry.h), and references to the bodies a robot can meet.
//
// Axes (docs/world.md): Y is up, the ground is the X-Z plane, and a heading is measured
// from +Z towards +X. A robot at heading h moves along (sin h, cos h) in (x, z). Seen from
// above (+Y), a growing heading is a counter-clockwise, i.e. left, turn: +X is on the left
// of a robot facing +Z.
#pragma once

#include <compare>
#include <cstdint>

#include "engine/core/geometry.h"

namespace formica::sim {

// The plane's vectors, poses and angles are the ones every layer uses.
using geometry::deg;
using geometry::direction;
using geometry::dot;
using geometry::heading_of;
using geometry::left_of;
using geometry::length;
using geometry::Pose;
using geometry::Vec2;
using geometry::wrap_angle;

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
