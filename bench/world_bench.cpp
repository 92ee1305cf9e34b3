// Real-time factor of the physics world with N Pioneer robots wandering among obstacles,
// each with its laser at 4 Hz, GPS at 5 Hz, compass and odometry at 10 Hz, on one core.
//
// Counters:
//   rtf             simulated seconds per wall-clock second
//   rtf_cpu         simulated seconds per second of this thread's CPU time (the figure
//                   to trust on a loaded machine)
//   us_robot_step   wall microseconds per robot per physics step
//   bytes_robot     heap growth (glibc mallinfo2: ODE objects, its step arena, our robots
//                   and sensors, the footprint grid) from an empty world to the running
//                   world, divided by N; obstacles (N/4) and walls are included
//   *_pct           share of World::step() time per phase (WorldDef::profile)
//
// The density is constant (one robot per 16 m^2, an obstacle per 64 m^2), so the cost per
// robot should stay flat as N grows.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "sim/random.h"
#include "sim/spatial_grid.h"
#include "sim/world.h"

namespace formica::sim {
namespace {

constexpr double kAreaPerRobot = 16.0;  // m^2

size_t heap_in_use() {
  return mallinfo2().uordblks;
}

// CPU time of this thread: on a shared machine, wall time also counts other jobs.
double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Builds the arena: robots on a jittered grid, random boxes and posts, walls around it.
std::unique_ptr<World> make_world(int n, bool profile) {
  WorldDef wd;
  wd.seed = 1;
  wd.profile = profile;
  auto w = std::make_unique<World>(wd);
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  const double side = std::sqrt(kAreaPerRobot) * cols;
  Rng rng(99);
  for (int i = 0; i < n; ++i) {
    RobotDef d;
    d.name = "r" + std::to_string(i);
    const double x = (i % cols + 0.5) * side / cols, z = (i / cols + 0.5) * side / cols;
    d.start = {x + rng.uniform() - 0.5, z + rng.uniform() - 0.5,
               2 * std::numbers::pi * rng.uniform()};
    w->add_robot(d);
  }
  for (int k = 0; k < n / 4; ++k) {
    ObstacleDef o;
    o.shape = k % 2 ? ObstacleShape::Cylinder : ObstacleShape::Box;
    o.length = 0.3 + rng.uniform();
    o.width = 0.3 + rng.uniform();
    o.radius = 0.2 + 0.3 * rng.uniform();
    o.pose = {side * rng.uniform(), side * rng.uniform(), 3 * rng.uniform()};
    o.movable = k % 4 == 1;
    o.mass = 5;
    w->add_obstacle(o);
  }
  const double c = side / 2;
  for (const Pose p :
       {Pose{c, -0.5, 0}, Pose{c, side + 0.5, 0}, Pose{-0.5, c, 0}, Pose{side + 0.5, c, 0}}) {
    ObstacleDef o;
    const bool along_x = p.z < 0 || p.z > side;
    o.length = along_x ? 1.0 : side + 2;
    o.width = along_x ? side + 2 : 1.0;
    o.pose = p;
    w->add_obstacle(o);
  }
  return w;
}

// The C++ wander: at each new scan, turn on the spot while anything is within 1 m in the
// front 60 degrees, else drive on with a per-robot curve.
void wander(World& w, std::vector<SensorUpdate>& updates) {
  updates.clear();
  w.drain_sensor_updates(updates);
  for (const SensorUpdate& u : updates) {
    if (u.sensor != SensorKind::Laser) continue;
    Robot& r = w.robot(u.robot);
    const auto& ranges = r.laser().scan().ranges;
    const double front =
        ranges.empty() ? 8.0 : *std::min_element(ranges.begin() + 120, ranges.begin() + 241);
    const double bias = 0.04 * ((u.robot % 5) - 2);
    if (front < 1.0) {
      r.drive().set_power(u.robot % 2 ? -0.5 : 0.5, u.robot % 2 ? 0.5 : -0.5);
    } else {
      r.drive().set_power(0.8 + bias, 0.8 - bias);
    }
  }
}

void BM_WorldRealTimeFactor(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const size_t heap0 = heap_in_use();
  auto w = make_world(n, true);
  std::vector<SensorUpdate> updates;
  std::vector<WorldEvent> events;
  // Warm up half a second: ODE's step arena and our buffers reach their working size.
  while (w->now() < 500 * kMillisecond) {
    wander(*w, updates);
    w->step();
  }
  const size_t heap1 = heap_in_use();
  const WorldProfile p0 = w->profile();
  const Time t0 = w->now();
  const double cpu0 = thread_cpu_seconds();
  for (auto _ : state) {
    // One simulated second per iteration.
    const Time end = w->now() + kSecond;
    while (w->now() < end) {
      wander(*w, updates);
      w->step();
    }
    events.clear();
    w->drain_events(events);
  }
  const double sim_s = to_seconds(w->now() - t0);
  const double cpu_s = thread_cpu_seconds() - cpu0;
  const WorldProfile& p = w->profile();
  const double steps = static_cast<double>(p.steps - p0.steps);
  const double total = (p.drive - p0.drive) + (p.collide - p0.collide) + (p.physics - p0.physics) +
                       (p.contacts - p0.contacts) + (p.sensors - p0.sensors) + (p.laser - p0.laser);
  state.counters["rtf"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["rtf_cpu"] = sim_s / cpu_s;
  state.counters["us_robot_step"] = total / steps / n * 1e6;
  state.counters["cpu_us_robot_step"] = cpu_s / steps / n * 1e6;
  state.counters["bytes_robot"] = static_cast<double>(heap1 - heap0) / n;
  state.counters["physics_pct"] = 100 * (p.physics - p0.physics) / total;
  state.counters["collide_pct"] = 100 * (p.collide - p0.collide) / total;
  state.counters["laser_pct"] = 100 * (p.laser - p0.laser) / total;
  state.counters["sensors_pct"] = 100 * (p.sensors - p0.sensors) / total;
  state.counters["contacts_pct"] = 100 * (p.contacts - p0.contacts) / total;
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(p.scans - p0.scans), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorldRealTimeFactor)
    ->Arg(4)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One laser scan at the arena's density: grid query, culling and ray casts.
void BM_LaserScan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto w = make_world(n, false);
  w->start();
  SpatialGrid grid;
  grid.build(w->footprints(), w->def().grid_cell);
  int i = 0;
  std::vector<SensorUpdate> updates;
  for (auto _ : state) {
    Robot& r = w->robot(i);
    r.laser().sample(r.pose(), grid, w->footprints());
    benchmark::DoNotOptimize(r.laser().scan().ranges.data());
    i = (i + 1) % n;
    if (i == 0) {
      updates.clear();
      w->drain_sensor_updates(updates);  // each scan posts an update; keep the outbox small
    }
  }
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LaserScan)->Arg(4)->Arg(1024)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace formica::sim
