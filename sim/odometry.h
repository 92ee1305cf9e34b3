// Wheel odometry: dead reckoning from the wheel joint angles, integrated at every physics
// step (so it sees wheel slip as a real encoder would) and published at a fixed rate.
#pragma once

#include "blocks/services.h"
#include "sim/context.h"
#include "sim/periodic.h"

namespace formica::sim {

struct OdometryDef {
  Time period = 100 * kMillisecond;
  Time first = 0;
};

class Odometry final : public OdometryService {
 public:
  Odometry(const OdometryDef& def, int robot, Pose start, double wheel_separation,
           WorldContext* context);

  /// Dead-reckoned pose as of the latest reading; starts at the robot's start pose.
  Pose pose() const { return published_; }
  /// Path length of the reference point as of the latest reading (m).
  double distance() const { return published_distance_; }
  OdometryReading reading() const override {
    return {published_.x, published_.z, published_.heading, published_distance_};
  }
  Time last_reading() const { return stamp_; }

  /// World side: adds one step's wheel travel (m, positive forward) by the midpoint rule.
  void integrate(double left, double right);
  /// World side: publishes the integrated pose if a reading is due.
  bool sample();

 private:
  int robot_;
  double separation_;
  WorldContext* context_;
  Periodic clock_;
  Pose pose_;
  Pose published_;
  double distance_ = 0;
  double published_distance_ = 0;
  Time stamp_ = -1;
};

}  // namespace formica::sim
