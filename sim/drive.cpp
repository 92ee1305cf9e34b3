#include "sim/drive.h"

#include <algorithm>
#include <cmath>

namespace formica::sim {

Drive::Drive(const DriveDef& def, int robot, WorldContext* context)
    : def_(def), robot_(robot), context_(context), enabled_(def.start_enabled) {}

DriveResult Drive::set_power(double left, double right) {
  DriveResult result = DriveResult::Ok;
  if (!std::isfinite(left) || !std::isfinite(right)) {
    result = DriveResult::NotFinite;
  } else if (std::abs(left) > 1 || std::abs(right) > 1) {
    result = DriveResult::OutOfRange;
  } else if (!enabled_) {
    result = DriveResult::Disabled;
  }
  if (result != DriveResult::Ok) {
    power_ = {};
    fault(result);
    return result;
  }
  power_ = {left, right};
  return result;
}

void Drive::set_enabled(bool enabled) {
  if (killed_) return;
  if (enabled && !enabled_) disabled_fault_reported_ = false;
  enabled_ = enabled;
  if (!enabled) power_ = {};
}

void Drive::stop() {
  set_enabled(false);
}

void Drive::kill() {
  enabled_ = false;
  killed_ = true;
  power_ = {};
  setpoint_ = {};
}

WheelPair Drive::advance(double dt) {
  const double max_change = def_.max_wheel_accel * dt;
  const auto ramp = [max_change](double current, double target) {
    return current + std::clamp(target - current, -max_change, max_change);
  };
  setpoint_.left = ramp(setpoint_.left, power_.left * def_.max_wheel_speed);
  setpoint_.right = ramp(setpoint_.right, power_.right * def_.max_wheel_speed);
  return setpoint_;
}

void Drive::fault(DriveResult result) {
  ++faults_;
  if (result == DriveResult::Disabled) {
    if (disabled_fault_reported_) return;
    disabled_fault_reported_ = true;
  }
  WorldEvent e{.t = context_->now, .kind = WorldEventKind::DriveFault, .robot = robot_};
  e.fault = result;
  context_->events.push_back(e);
}

}  // namespace formica::sim
