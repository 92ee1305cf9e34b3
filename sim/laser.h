// Simulated laser rangefinder, like the SICK LMS200 that MRDS puts on the Pioneer 3-DX:
// 361 rays over 180 degrees, 8 m, one scan every 250 ms, a miss reads exactly max range.
//
// Rays are cast in 2D, at the mounting height, against the footprints of obstacles and
// other robots (never the scanning robot's own). A footprint whose height band does not
// contain the mounting height is invisible. Each candidate footprint found in the spatial
// grid is tested only against the rays inside the angle its bounding circle subtends, so a
// scan costs about (footprints in range) x (rays each covers), not 361 x bodies.
//
// Ray order follows MRDS's SickLRF contract: ranges[0] is the rightmost ray (-90 deg,
// towards -X for a robot facing +Z), ranges[360] the leftmost (+90 deg). LaserScan's
// first_angle and angle_step say the same in numbers.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "blocks/services.h"
#include "sim/context.h"
#include "sim/geometry2d.h"
#include "sim/periodic.h"
#include "sim/random.h"
#include "sim/spatial_grid.h"

namespace formica::sim {

struct LaserDef {
  bool fitted = true;  // false: the robot has no laser (RobotServices::laser is null)
  Time period = 250 * kMillisecond;
  Time first = 0;
  int rays = 361;
  double field_of_view = deg(180);
  double max_range = 8.0;  // m
  double noise_sigma = 0;  // m, Gaussian, added to hits only; a miss stays at max range
  // Mount: on the centre line, `forward` m ahead of the axle middle, `height` m above the
  // ground. 0.20 m sits inside a Pioneer's body (0.04-0.237 m), so robots see each other.
  double forward = 0.16;
  double height = 0.20;
};

class Laser final : public RangefinderService {
 public:
  Laser(const LaserDef& def, int robot, WorldContext* context);

  /// The latest complete scan; empty ranges before the first one and while failed.
  const LaserScan& scan() const override { return scan_; }

  /// A failed laser keeps publishing at its rate, but its scans have no ranges, so a
  /// diagram can tell a broken sensor from an empty world.
  void set_failed(bool failed) { failed_ = failed; }
  bool failed() const { return failed_; }
  Time last_reading() const { return scan_.stamp; }
  const LaserDef& def() const { return def_; }
  /// Smallest range of the latest scan (max range if it is empty).
  double min_range() const;

  /// World side: whether a scan is due at the world's current time.
  bool due() const { return clock_.due(context_->now); }
  /// World side: takes the scan from `pose` (the robot's reference pose), against the
  /// footprints indexed by `grid`.
  void sample(Pose pose, const SpatialGrid& grid, std::span<const Footprint> footprints);

 private:
  LaserDef def_;
  int robot_;
  WorldContext* context_;
  Periodic clock_;
  Rng rng_;
  LaserScan scan_;
  bool failed_ = false;
  std::shared_ptr<const RayTable> rays_;  // per ray, relative to the heading
  std::vector<uint8_t> hit_;              // per ray, scratch: was it hit this scan
};

}  // namespace formica::sim
