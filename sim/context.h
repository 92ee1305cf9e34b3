// The world's clock, outboxes and shared tables, handed to the per-robot services that
// report into them. Owned by World; services keep a pointer.
#pragma once

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim/events.h"

namespace formica::sim {

/// Sines and cosines of a laser's ray angles relative to its heading, shared by every
/// laser of one layout: 5.8 KB per robot saved at 361 rays.
struct RayTable {
  std::vector<double> sin, cos;
};

struct WorldContext {
  Time now = 0;
  uint64_t seed = 0;
  std::vector<WorldEvent> events;
  std::vector<SensorUpdate> updates;
  std::map<std::pair<int, double>, std::shared_ptr<const RayTable>> ray_tables;  // by (rays, fov)
};

}  // namespace formica::sim
