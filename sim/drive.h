// Differential drive of a Pioneer 3-DX, with MRDS's semantics: power per wheel in [-1, 1]
// maps linearly to a wheel surface speed; anything else is refused as a fault and the
// drive holds still. The wheel-speed setpoint follows the command at a limited
// acceleration (also when stopping), as the robot's motor controller does.
#pragma once

#include <utility>

#include "blocks/services.h"
#include "sim/context.h"

namespace formica::sim {

struct DriveDef {
  // Surface speed at power 1. The Pioneer 3-DX datasheet gives 1.2 m/s; MRDS's simulated
  // Pioneer reaches about 1.6 m/s at full power (docs/world.md), set 1.6 to mimic it.
  double max_wheel_speed = 1.2;   // m/s
  double max_wheel_accel = 3.0;   // m/s^2 per wheel: full speed in 0.4 s
  double max_wheel_torque = 4.0;  // N m per wheel motor
  bool start_enabled = true;
};

struct WheelPair {
  double left = 0;
  double right = 0;
  friend bool operator==(const WheelPair&, const WheelPair&) = default;
};

class Drive final : public DriveService {
 public:
  Drive(const DriveDef& def, int robot, WorldContext* context);

  /// Acts from the next physics step. Refusals (OutOfRange, NotFinite, Disabled) set both
  /// wheels to zero and are recorded as DriveFault events; Disabled is recorded once per
  /// disabled spell, so a diagram that keeps commanding a stopped robot does not flood.
  DriveResult set_power(double left, double right) override;
  /// Disabling zeroes the command. A killed drive cannot be enabled again.
  void set_enabled(bool enabled) override;
  bool enabled() const override { return enabled_; }
  /// MRDS AllStop: zero power and disable.
  void stop() override;

  /// The last accepted command (zero after a refusal or while disabled).
  WheelPair powers() const { return power_; }
  /// Surface speed setpoints the motors are tracking (m/s).
  WheelPair setpoints() const { return setpoint_; }
  bool killed() const { return killed_; }
  /// Refused commands so far, reported or not.
  int fault_count() const { return faults_; }
  const DriveDef& def() const { return def_; }

  /// World side: disables the drive for good.
  void kill();
  /// World side: moves the setpoints towards the command over one step of `dt` seconds.
  WheelPair advance(double dt);

 private:
  void fault(DriveResult result);

  DriveDef def_;
  int robot_;
  WorldContext* context_;
  WheelPair power_;
  WheelPair setpoint_;
  bool enabled_;
  bool killed_ = false;
  bool disabled_fault_reported_ = false;
  int faults_ = 0;
};

}  // namespace formica::sim
