// Simulated compass: the robot's true heading plus optional Gaussian noise, at a fixed rate.
#pragma once

#include "blocks/services.h"
#include "sim/context.h"
#include "sim/periodic.h"
#include "sim/random.h"

namespace formica::sim {

struct CompassDef {
  bool fitted = true;                // false: RobotServices::compass is null
  Time period = 100 * kMillisecond;  // the paper's control period
  Time first = 0;
  double noise_sigma = 0;  // rad
};

class Compass final : public CompassService {
 public:
  Compass(const CompassDef& def, int robot, WorldContext* context);

  /// Heading of the latest reading, wrapped to (-pi, pi].
  double heading() const override { return heading_; }
  Time last_reading() const { return stamp_; }

  /// World side: whether a reading is due at the world's current time.
  bool due() const { return clock_.due(context_->now); }
  /// World side: samples `truth` if a reading is due; returns true if it published.
  bool sample(double truth);

 private:
  CompassDef def_;
  int robot_;
  WorldContext* context_;
  Periodic clock_;
  Rng rng_;
  double heading_ = 0;
  Time stamp_ = -1;
};

}  // namespace formica::sim
