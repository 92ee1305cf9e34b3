// Simulated GPS: the true position of the robot's reference point (the middle of its drive
// axle) plus white noise and a slow first-order Gauss-Markov drift, sampled at a fixed rate.
// With the defaults (no noise, 5 Hz) it reads like the MRDS simulated GPS the paper used.
#pragma once

#include <optional>
#include <utility>

#include "blocks/services.h"
#include "sim/context.h"
#include "sim/periodic.h"
#include "sim/random.h"

namespace formica::sim {

struct GpsDef {
  bool fitted = true;                // false: RobotServices::gps is null
  Time period = 200 * kMillisecond;  // MRDS: one reading every 200 ms
  Time first = 0;                    // time of the first reading (a phase offset)
  double noise_sigma = 0;            // m per axis, white; 0 = the paper
  double drift_sigma = 0;            // m per axis, stationary sigma of the drift
  double drift_tau = 60;             // s, correlation time of the drift
  bool start_in_dropout = false;
};

class Gps final : public GpsService {
 public:
  Gps(const GpsDef& def, int robot, WorldContext* context);

  /// The latest fix; nothing before the first reading and during a dropout.
  std::optional<std::pair<double, double>> position() const override;

  /// Starts or ends a dropout. During a dropout no readings are published, but the noise
  /// and drift processes still advance, so later fixes do not depend on dropouts.
  /// A fix taken before the dropout is not offered again after it.
  void set_dropout(bool on) {
    dropout_ = on;
    if (on) have_fix_ = false;
  }
  bool dropout() const { return dropout_; }
  Time last_reading() const { return stamp_; }
  const GpsDef& def() const { return def_; }
  /// Current drift (m), for tests and for plotting filter performance.
  Vec2 drift() const { return drift_; }

  /// World side: whether a reading is due at the world's current time.
  bool due() const { return clock_.due(context_->now); }
  /// World side: samples `truth` if a reading is due at `now`; returns true if it published.
  bool sample(Vec2 truth);

 private:
  GpsDef def_;
  int robot_;
  WorldContext* context_;
  Periodic clock_;
  Rng rng_;
  Vec2 drift_;
  Vec2 fix_;
  Time stamp_ = -1;
  Time last_draw_ = 0;
  bool have_fix_ = false;
  bool dropout_ = false;
};

}  // namespace formica::sim
