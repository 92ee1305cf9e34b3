#include "sim/odometry.h"

#include <cmath>

namespace formica::sim {

Odometry::Odometry(const OdometryDef& def, int robot, Pose start, double wheel_separation,
                   WorldContext* context)
    : robot_(robot),
      separation_(wheel_separation),
      context_(context),
      clock_(def.period, context->now + def.first),
      pose_(start),
      published_(start) {}

void Odometry::integrate(double left, double right) {
  const double ds = (left + right) / 2;
  // Positive heading is a left turn, so the right wheel running ahead turns it up.
  const double dh = (right - left) / separation_;
  const double mid = pose_.heading + dh / 2;
  pose_.x += ds * std::sin(mid);
  pose_.z += ds * std::cos(mid);
  pose_.heading = wrap_angle(pose_.heading + dh);
  distance_ += std::abs(ds);
}

bool Odometry::sample() {
  const Time now = context_->now;
  if (!clock_.due(now)) return false;
  clock_.advance(now);
  published_ = pose_;
  published_distance_ = distance_;
  stamp_ = now;
  context_->updates.push_back({now, robot_, SensorKind::Odometry});
  return true;
}

}  // namespace formica::sim
