// GPS and compass: rate, exactness without noise, noise and drift statistics, dropouts.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::pioneer;

struct Stats {
  double mean = 0;
  double sd = 0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}

TEST(Gps, ReadsEvery200MsAndWithoutNoiseTheTruePosition) {
  World w;
  const int r = w.add_robot(pioneer("a", {1, 2, 0.5}));
  w.robot(r).drive().set_power(0.5, 0.4);
  std::vector<Time> stamps;
  w.start();
  while (w.now() <= 1 * kSecond) {
    std::vector<SensorUpdate> u;
    w.drain_sensor_updates(u);
    for (const SensorUpdate& s : u) {
      if (s.sensor != SensorKind::Gps) continue;
      stamps.push_back(s.t);
      const auto fix = w.robot(r).gps().position();
      ASSERT_TRUE(fix);
      EXPECT_EQ(fix->first, w.robot(r).pose().x);
      EXPECT_EQ(fix->second, w.robot(r).pose().z);
    }
    w.step();
  }
  EXPECT_EQ(stamps, (std::vector<Time>{0, 200 * kMillisecond, 400 * kMillisecond,
                                       600 * kMillisecond, 800 * kMillisecond, 1 * kSecond}));
}

TEST(Gps, NoiseHasZeroMeanAndTheConfiguredSigma) {
  WorldDef wd;
  wd.seed = 42;
  World w(wd);
  RobotDef d = pioneer("a", {3, -4, 0});
  d.gps.period = 10 * kMillisecond;  // one fix per step: many samples in little time
  d.gps.noise_sigma = 0.8;
  const int r = w.add_robot(d);
  std::vector<double> ex, ez;
  while (ex.size() < 4000) {
    w.step();
    const auto fix = w.robot(r).gps().position();
    ex.push_back(fix->first - w.robot(r).pose().x);
    ez.push_back(fix->second - w.robot(r).pose().z);
  }
  for (const auto& e : {ex, ez}) {
    const Stats s = stats(e);
    EXPECT_NEAR(s.mean, 0, 3 * 0.8 / std::sqrt(4000.0));
    EXPECT_NEAR(s.sd, 0.8, 0.03 * 0.8);
  }
}

TEST(Gps, DriftIsASlowGaussMarkovProcess) {
  WorldDef wd;
  wd.seed = 9;
  World w(wd);
  RobotDef d = pioneer("a", {0, 0, 0});
  d.gps.drift_sigma = 1.5;
  d.gps.drift_tau = 30;
  const int r = w.add_robot(d);
  std::vector<double> drift;
  w.start();
  for (int k = 0; k < 3000; ++k) {
    w.step_until(w.now() + 200 * kMillisecond);
    drift.push_back(w.robot(r).gps().drift().x);
  }
  // One 200 ms step of the process: x' = a x + s n with a = exp(-0.2 / 30).
  const double a = std::exp(-0.2 / 30);
  std::vector<double> innovation;
  for (size_t k = 1; k < drift.size(); ++k) innovation.push_back(drift[k] - a * drift[k - 1]);
  const double s = 1.5 * std::sqrt(1 - a * a);
  EXPECT_NEAR(stats(innovation).sd, s, 0.05 * s);
  EXPECT_NEAR(stats(innovation).mean, 0, 3 * s / std::sqrt(3000.0));
}

TEST(Gps, DropoutHidesThePositionAndPublishesNothing) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.step_until(500 * kMillisecond);
  ASSERT_TRUE(w.robot(r).gps().position());
  w.set_gps_dropout(r, true);
  EXPECT_FALSE(w.robot(r).gps().position());
  std::vector<SensorUpdate> u;
  w.drain_sensor_updates(u);
  u.clear();
  w.step_until(1500 * kMillisecond);
  w.drain_sensor_updates(u);
  for (const SensorUpdate& s : u) EXPECT_NE(s.sensor, SensorKind::Gps);
  EXPECT_FALSE(w.robot(r).gps().position());
  w.set_gps_dropout(r, false);
  EXPECT_FALSE(w.robot(r).gps().position());  // no stale fix from before the dropout
  w.step_until(1600 * kMillisecond);
  EXPECT_TRUE(w.robot(r).gps().position());
  EXPECT_EQ(w.robot(r).gps().last_reading(), 1600 * kMillisecond);
}

TEST(Gps, EachRobotHasItsOwnNoise) {
  WorldDef wd;
  wd.seed = 5;
  World w(wd);
  RobotDef d = pioneer("a", {0, 0, 0});
  d.gps.noise_sigma = 1;
  const int a = w.add_robot(d);
  d.start = {10, 0, 0};
  const int b = w.add_robot(d);
  w.start();
  const double ea = w.robot(a).gps().position()->first - w.robot(a).pose().x;
  const double eb = w.robot(b).gps().position()->first - w.robot(b).pose().x;
  EXPECT_NE(ea, eb);
}

TEST(Compass, ReadsTheHeadingWithOptionalNoise) {
  WorldDef wd;
  wd.seed = 1;
  World w(wd);
  RobotDef d = pioneer("a", {0, 0, 2.5});
  const int a = w.add_robot(d);
  d.compass.noise_sigma = 0.05;
  d.start = {5, 0, 2.5};
  const int b = w.add_robot(d);
  w.step_until(1 * kSecond);
  EXPECT_EQ(w.robot(a).compass().heading(), w.robot(a).pose().heading);
  EXPECT_NE(w.robot(b).compass().heading(), w.robot(b).pose().heading);
  EXPECT_NEAR(w.robot(b).compass().heading(), w.robot(b).pose().heading, 0.25);
  EXPECT_EQ(w.robot(a).compass().last_reading(), 1 * kSecond);
}

}  // namespace
}  // namespace formica::sim
