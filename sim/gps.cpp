#include "sim/gps.h"

#include <cmath>

namespace formica::sim {

Gps::Gps(const GpsDef& def, int robot, WorldContext* context)
    : def_(def),
      robot_(robot),
      context_(context),
      clock_(def.period, context->now + def.first),
      rng_(derive_seed(context->seed, robot, ServiceId::Gps)),
      last_draw_(context->now),
      dropout_(def.start_in_dropout) {
  // Start the drift in its stationary distribution, not at zero, so that statistics do
  // not depend on how long the run has been going.
  drift_ = {rng_.normal(def.drift_sigma), rng_.normal(def.drift_sigma)};
}

std::optional<std::pair<double, double>> Gps::position() const {
  if (dropout_ || !have_fix_) return std::nullopt;
  return std::make_pair(fix_.x, fix_.z);
}

bool Gps::sample(Vec2 truth) {
  const Time now = context_->now;
  if (!clock_.due(now)) return false;
  clock_.advance(now);
  if (def_.drift_sigma > 0 && def_.drift_tau > 0) {
    // Exact discretisation of the Ornstein-Uhlenbeck process over the elapsed time, so the
    // drift's statistics do not depend on the sampling rate.
    const double a = std::exp(-to_seconds(now - last_draw_) / def_.drift_tau);
    const double s = def_.drift_sigma * std::sqrt(1 - a * a);
    drift_ = {a * drift_.x + rng_.normal(s), a * drift_.z + rng_.normal(s)};
  }
  last_draw_ = now;
  const Vec2 noise{rng_.normal(def_.noise_sigma), rng_.normal(def_.noise_sigma)};
  if (dropout_) return false;
  fix_ = truth + drift_ + noise;
  have_fix_ = true;
  stamp_ = now;
  context_->updates.push_back({now, robot_, SensorKind::Gps});
  return true;
}

}  // namespace formica::sim
