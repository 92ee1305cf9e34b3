// The sampling clock of a sensor: readings are due at first + k * period, and one is taken
// at the end of the first physics step reaching each due time.
#pragma once

#include <cstdint>

#include "engine/core/time.h"

namespace formica::sim {

class Periodic {
 public:
  Periodic() = default;
  /// period <= 0 means never.
  Periodic(Time period, Time first) : period_(period), next_(period > 0 ? first : kNever) {}

  bool due(Time now) const { return now >= next_; }
  /// Moves past `now`; due times skipped by a step longer than the period are dropped, so
  /// a sensor never takes two readings of one state.
  void advance(Time now) {
    if (period_ <= 0) return;
    if (now >= next_) next_ += period_ * ((now - next_) / period_ + 1);
  }
  Time period() const { return period_; }
  Time next_due() const { return next_; }

 private:
  static constexpr Time kNever = INT64_MAX;
  Time period_ = 0;
  Time next_ = kNever;
};

}  // namespace formica::sim
