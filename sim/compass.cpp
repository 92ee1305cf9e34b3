#include "sim/compass.h"

namespace formica::sim {

Compass::Compass(const CompassDef& def, int robot, WorldContext* context)
    : def_(def),
      robot_(robot),
      context_(context),
      clock_(def.period, context->now + def.first),
      rng_(derive_seed(context->seed, robot, ServiceId::Compass)) {}

bool Compass::sample(double truth) {
  const Time now = context_->now;
  if (!clock_.due(now)) return false;
  clock_.advance(now);
  heading_ = wrap_angle(truth + rng_.normal(def_.noise_sigma));
  stamp_ = now;
  context_->updates.push_back({now, robot_, SensorKind::Compass});
  return true;
}

}  // namespace formica::sim
