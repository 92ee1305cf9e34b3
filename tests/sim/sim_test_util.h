// Helpers shared by the world tests.
#pragma once

#include <cmath>
#include <vector>

#include "sim/world.h"

namespace formica::sim::testing {

/// A robot with default (Pioneer 3-DX) settings at `start`.
inline RobotDef pioneer(const char* name, Pose start) {
  RobotDef d;
  d.name = name;
  d.start = start;
  return d;
}

/// A tall static box; `length` runs along `heading`.
inline ObstacleDef wall(Pose pose, double length, double width, double height = 1.0) {
  ObstacleDef d;
  d.shape = ObstacleShape::Box;
  d.pose = pose;
  d.length = length;
  d.width = width;
  d.height = height;
  return d;
}

inline std::vector<WorldEvent> events_of(World& w, WorldEventKind kind) {
  std::vector<WorldEvent> all, out;
  w.drain_events(all);
  for (const WorldEvent& e : all) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

inline double distance(Pose a, Pose b) {
  return std::hypot(a.x - b.x, a.z - b.z);
}

/// A reactive controller for multi-robot runs: drive on, turn while something is close.
inline void wander(World& w, int i) {
  Robot& r = w.robot(i);
  const double bias = 0.05 * ((i % 5) - 2);
  if (r.laser().min_range() < 1.0) {
    r.drive().set_power(-0.4, 0.4);
  } else {
    r.drive().set_power(0.7 + bias, 0.7 - bias);
  }
}

}  // namespace formica::sim::testing
