// What the world reports to the scenario runner between steps: discrete events (bumpers,
// collisions, drive faults) and sensor updates (a new reading is ready to be notified).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "blocks/services.h"
#include "engine/core/time.h"
#include "sim/types.h"

namespace formica::sim {

enum class WorldEventKind : uint8_t {
  BumperPressed,    // `segment` of `robot` went down
  BumperReleased,   // `segment` of `robot` came up
  CollisionBegan,   // `robot` started touching `other` (a robot or an obstacle)
  CollisionEnded,   // that contact episode is over
  DriveFault,       // `robot`'s drive refused a command; `fault` says why
  RobotKilled,      // `robot` was stopped dead by World::kill_robot
  MotionCompleted,  // `robot`'s drive_distance or rotate_degrees `motion` got there
  MotionCancelled,  // another drive command replaced it
};

std::string_view to_string(WorldEventKind kind);
std::string_view to_string(DriveResult result);

struct WorldEvent {
  Time t = 0;  // end of the step that detected it; the call time for drive faults
  WorldEventKind kind = WorldEventKind::DriveFault;
  int robot = -1;
  BodyRef other;     // collisions: the other body (for two robots, the higher index)
  int segment = -1;  // bumpers
  DriveResult fault = DriveResult::Ok;
  Vec2 position;        // collisions and bumpers: a contact point
  uint64_t motion = 0;  // motions: the id drive_distance or rotate_degrees returned
  double amount = 0;    // motions: how far it got, m or degrees, signed as asked
  friend bool operator==(const WorldEvent&, const WorldEvent&) = default;
};

enum class SensorKind : uint8_t { Gps, Compass, Odometry, Laser };

/// A sensor of `robot` took a new reading at time `t`; the runner posts the matching
/// notification (kChannelGps, kChannelLaser...). Ordered by robot, then sensor kind.
struct SensorUpdate {
  Time t = 0;
  int robot = 0;
  SensorKind sensor = SensorKind::Gps;
  friend bool operator==(const SensorUpdate&, const SensorUpdate&) = default;
};

}  // namespace formica::sim
