// Same definitions and seed give bit-identical runs, on any thread, with worlds stepped in
// parallel (docs/world.md, "Determinism and threads"; docs/semantics.md, rule 9).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::pioneer;
using testing::wall;

struct RunResult {
  uint64_t hash = 0;
  uint64_t gps_hash = 0;
  size_t events = 0;
  friend bool operator==(const RunResult&, const RunResult&) = default;
};

// Twelve robots on a circle driving inwards past obstacles, so they bump into each other,
// the obstacles and the movable box, with noisy sensors.
RunResult run(uint64_t seed) {
  WorldDef wd;
  wd.seed = seed;
  World w(wd);
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * std::numbers::pi * i / 12;
    RobotDef d = pioneer("r", {3 * std::sin(a), 3 * std::cos(a), a + std::numbers::pi});
    d.gps.noise_sigma = 0.5;
    d.gps.drift_sigma = 1.0;
    d.laser.noise_sigma = 0.01;
    w.add_robot(d);
  }
  w.add_obstacle(wall({1, 0.5, 0.3}, 0.6, 0.6));
  ObstacleDef box = wall({-1, -0.5, 0}, 0.4, 0.4, 0.4);
  box.movable = true;
  box.mass = 2;
  w.add_obstacle(box);
  std::vector<WorldEvent> events;
  uint64_t gps_hash = 0;
  while (w.now() < 4 * kSecond) {
    // Even robots drive blindly at the others; odd ones avoid what they see.
    for (int i = 0; i < w.robot_count(); i += 2) w.robot(i).drive().set_power(0.6, 0.55);
    for (int i = 1; i < w.robot_count(); i += 2) testing::wander(w, i);
    w.step();
    for (int i = 0; i < w.robot_count(); ++i) {
      if (const auto fix = w.robot(i).gps().position()) {
        gps_hash = gps_hash * 31 + std::hash<double>{}(fix->first + 1e3 * fix->second);
      }
    }
  }
  w.drain_events(events);
  return {w.state_hash(), gps_hash, events.size()};
}

TEST(Determinism, SameSeedGivesBitIdenticalRuns) {
  const RunResult a = run(17);
  const RunResult b = run(17);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.events, 0u);
}

TEST(Determinism, ARunOnAnotherThreadGivesTheSameHash) {
  const RunResult here = run(17);
  RunResult there;
  std::thread t([&] { there = run(17); });
  t.join();
  EXPECT_EQ(here, there);
}

TEST(Determinism, WorldsSteppedInParallelGiveTheSameHash) {
  const RunResult serial = run(23);
  RunResult a, b;
  std::thread ta([&] { a = run(23); });
  std::thread tb([&] { b = run(23); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(Determinism, AnotherSeedGivesOtherNoise) {
  EXPECT_NE(run(17).gps_hash, run(18).gps_hash);
}

}  // namespace
}  // namespace formica::sim
