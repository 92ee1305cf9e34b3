// The whole system at scale (issue "The ODE world", docs/performance.md): N Pioneer 3-DX
// robots, each running the shipped wander diagram (diagrams/examples/wander.diagram.json)
// with its laser at 4 Hz, in an arena that grows with N so that the density stays the same.
// One thread. Counters:
//   rtf             simulated seconds per wall second (the target: >= 300 for 4, >= 1 for 1024)
//   rtf_cpu         simulated seconds per CPU second of the stepping thread
//   bytes_per_robot heap bytes (malloc) per robot, world and diagram instance together
//   world_share, diagram_share   fraction of the time in the world (physics, collision,
//                   sensors, laser) and in the diagrams' waves
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cmath>
#include <ctime>

#include "blocks/library.h"
#include "sim/runner.h"

namespace formica::sim {
namespace {

ScenarioSpec arena(int robots) {
  ScenarioSpec spec;
  spec.name = "bench";
  spec.world.seed = 7;
  spec.duration = 1000 * kSecond;
  double spacing = 3.0;  // m between robots in the start grid
  int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots))));
  double half = spacing * side / 2.0 + 1.5;
  auto wall = [&](const char* name, double x, double z, double length, double width) {
    ObstacleSpec o;
    o.def.name = name;
    o.def.length = length;
    o.def.width = width;
    o.def.height = 0.5;
    o.def.pose = {x, z, 0};
    spec.obstacles.push_back(o);
  };
  wall("north", 0, half, 0.3, 2 * half);
  wall("south", 0, -half, 0.3, 2 * half);
  wall("east", -half, 0, 2 * half, 0.3);
  wall("west", half, 0, 2 * half, 0.3);
  // A pillar between every four robots, so that the lasers have something to see.
  for (int i = 0; i + 1 < side; i += 2) {
    for (int j = 0; j + 1 < side; j += 2) {
      ObstacleSpec o;
      o.def.name = "pillar" + std::to_string(i) + "_" + std::to_string(j);
      o.def.shape = ObstacleShape::Cylinder;
      o.def.radius = 0.3;
      o.def.height = 1.0;
      o.def.pose = {-half + 1.5 + spacing * (i + 1), -half + 1.5 + spacing * (j + 1), 0};
      spec.obstacles.push_back(o);
    }
  }
  for (int k = 0; k < robots; ++k) {
    RobotSpec r;
    r.def.name = "r" + std::to_string(k);
    r.def.start = {-half + 1.5 + spacing * (k % side) + 0.0, -half + 1.5 + spacing * (k / side) + 0.0,
                   0.7 * k};
    r.diagram = std::string(FORMICA_SOURCE_DIR) + "/diagrams/examples/wander.diagram.json";
    spec.robots.push_back(r);
  }
  return spec;
}

void BM_ScenarioRealTimeFactor(benchmark::State& state) {
  int robots = static_cast<int>(state.range(0));
  ScenarioSpec spec = arena(robots);
  size_t before = mallinfo2().uordblks;
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  if (!runner.ok()) {
    state.SkipWithError(format_diagnostics(diags).c_str());
    return;
  }
  runner.run(from_seconds(0.5));  // warm up: first scans, first waves
  size_t after = mallinfo2().uordblks;
  // Each iteration simulates one second.
  Time t = runner.world().now();
  double world0 = runner.world_seconds();
  double diagrams0 = runner.diagram_seconds();
  auto thread_cpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  double cpu0 = thread_cpu();
  for (auto _ : state) {
    t += kSecond;
    runner.run(t);
  }
  double cpu = thread_cpu() - cpu0;
  double simulated = static_cast<double>(state.iterations());
  double world = runner.world_seconds() - world0;
  double diagrams = runner.diagram_seconds() - diagrams0;
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  // Simulated seconds per second of this thread's CPU time: what a quiet core would give.
  state.counters["rtf_cpu"] = simulated / cpu;
  state.counters["bytes_per_robot"] = static_cast<double>(after - before) / robots;
  state.counters["world_share"] = world / (world + diagrams);
  state.counters["diagram_share"] = diagrams / (world + diagrams);
  state.counters["waves"] = static_cast<double>(runner.runtime().waves());
  state.counters["collisions"] = runner.summary()["collisions"].get<double>();
}
BENCHMARK(BM_ScenarioRealTimeFactor)
    ->Arg(4)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
}  // namespace formica::sim
