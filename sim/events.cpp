#include "sim/events.h"

namespace formica::sim {

std::string_view to_string(WorldEventKind kind) {
  switch (kind) {
    case WorldEventKind::BumperPressed:
      return "bumper_pressed";
    case WorldEventKind::BumperReleased:
      return "bumper_released";
    case WorldEventKind::CollisionBegan:
      return "collision_began";
    case WorldEventKind::CollisionEnded:
      return "collision_ended";
    case WorldEventKind::DriveFault:
      return "drive_fault";
    case WorldEventKind::RobotKilled:
      return "robot_killed";
    case WorldEventKind::MotionCompleted:
      return "motion_completed";
    case WorldEventKind::MotionCancelled:
      return "motion_cancelled";
  }
  return "unknown";
}

std::string_view to_string(DriveResult result) {
  switch (result) {
    case DriveResult::Ok:
      return "ok";
    case DriveResult::OutOfRange:
      return "out_of_range";
    case DriveResult::NotFinite:
      return "not_finite";
    case DriveResult::Disabled:
      return "disabled";
    case DriveResult::NoResponse:
      return "no_response";
  }
  return "unknown";
}

}  // namespace formica::sim
