#include "sim/laser.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formica::sim {

Laser::Laser(const LaserDef& def, int robot, WorldContext* context)
    : def_(def),
      robot_(robot),
      context_(context),
      clock_(def.period, context->now + def.first),
      rng_(derive_seed(context->seed, robot, ServiceId::Laser)) {
  scan_.max_range = def.max_range;
  scan_.first_angle = -def.field_of_view / 2;
  scan_.angle_step = def.rays > 1 ? def.field_of_view / (def.rays - 1) : 0;
  std::shared_ptr<const RayTable>& table = context->ray_tables[{def.rays, def.field_of_view}];
  if (!table) {
    auto t = std::make_shared<RayTable>();
    for (int i = 0; i < def.rays; ++i) {
      const double a = scan_.first_angle + i * scan_.angle_step;
      t->sin.push_back(std::sin(a));
      t->cos.push_back(std::cos(a));
    }
    table = std::move(t);
  }
  rays_ = table;
  hit_.resize(def.rays);
}

double Laser::min_range() const {
  if (scan_.ranges.empty()) return def_.max_range;
  return *std::min_element(scan_.ranges.begin(), scan_.ranges.end());
}

void Laser::sample(Pose pose, const SpatialGrid& grid, std::span<const Footprint> footprints) {
  const Time now = context_->now;
  clock_.advance(now);
  scan_.stamp = now;
  context_->updates.push_back({now, robot_, SensorKind::Laser});
  if (failed_) {
    scan_.ranges.clear();
    return;
  }
  const int n = def_.rays;
  const double range = def_.max_range;
  scan_.ranges.assign(n, range);
  std::fill(hit_.begin(), hit_.end(), 0);

  const double sh = std::sin(pose.heading), ch = std::cos(pose.heading);
  const Vec2 origin = Vec2{pose.x, pose.z} + def_.forward * Vec2{sh, ch};
  const BodyRef self = BodyRef::robot(robot_);
  const double step = scan_.angle_step;
  const double first = scan_.first_angle;

  // Rays of [i0, i1] against one footprint, keeping the nearest hit per ray.
  const double* sin_rel = rays_->sin.data();
  const double* cos_rel = rays_->cos.data();
  const auto cast = [&](const Footprint& f, int i0, int i1) {
    for (int i = i0; i <= i1; ++i) {
      const Vec2 dir{sh * cos_rel[i] + ch * sin_rel[i], ch * cos_rel[i] - sh * sin_rel[i]};
      if (const auto t = ray_cast(f, origin, dir, scan_.ranges[i])) {
        scan_.ranges[i] = *t;
        hit_[i] = 1;
      }
    }
  };

  grid.query(origin - Vec2{range, range}, origin + Vec2{range, range}, [&](uint32_t k) {
    const Footprint& f = footprints[k];
    if (f.owner == self || !f.spans_height(def_.height)) return;
    const Vec2 d = f.center - origin;
    const double dist = length(d);
    if (dist - f.bounding_radius() >= range) return;
    // The angular window the footprint covers, as offsets from the direction to its
    // centre: exact from the corners for a box (a long wall's bounding circle would cover
    // every ray), from the tangents for a circle. Inside a footprint, every ray hits.
    const double toward = heading_of(d);
    double lo_off, hi_off;
    if (f.shape == Footprint::Shape::Box) {
      const double gap = distance(f, origin);
      if (gap >= range) return;
      if (gap == 0 || step == 0) {
        cast(f, 0, n - 1);
        return;
      }
      lo_off = INFINITY;
      hi_off = -INFINITY;
      for (const Vec2& c : corners(f)) {
        const double a = wrap_angle(heading_of(c - origin) - toward);
        lo_off = std::min(lo_off, a);
        hi_off = std::max(hi_off, a);
      }
    } else {
      if (dist <= f.radius || step == 0) {
        cast(f, 0, n - 1);
        return;
      }
      hi_off = std::asin(f.radius / dist);
      lo_off = -hi_off;
    }
    const double rel = wrap_angle(toward - pose.heading);
    lo_off -= 1e-9;
    hi_off += 1e-9;
    // The arc may straddle +-pi; try it in each of the three windings.
    for (const double shift : {-2 * std::numbers::pi, 0.0, 2 * std::numbers::pi}) {
      const double lo = rel + shift + lo_off, hi = rel + shift + hi_off;
      const int i0 = std::max(0, static_cast<int>(std::ceil((lo - first) / step)));
      const int i1 = std::min(n - 1, static_cast<int>(std::floor((hi - first) / step)));
      if (i0 <= i1) cast(f, i0, i1);
    }
  });

  if (def_.noise_sigma > 0) {
    for (int i = 0; i < n; ++i) {
      if (!hit_[i]) continue;
      scan_.ranges[i] = std::clamp(scan_.ranges[i] + rng_.normal(def_.noise_sigma), 0.0, range);
    }
  }
}

}  // namespace formica::sim
