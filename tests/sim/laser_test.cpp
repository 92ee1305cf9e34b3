// The laser rangefinder: geometry of the ranges, ray order, misses, visibility, rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::pioneer;
using testing::wall;

constexpr double kPi = std::numbers::pi;

// Independent of the slab test in geometry2d.cpp: the nearest crossing of the ray with
// any of the rectangle's four edges.
double expected_range(Vec2 o, Vec2 dir, const std::array<Vec2, 4>& corner, double max_range) {
  double best = max_range;
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = corner[k], b = corner[(k + 1) % 4];
    const Vec2 e = b - a;
    const double den = dir.x * e.z - dir.z * e.x;
    if (std::abs(den) < 1e-12) continue;
    const Vec2 w = a - o;
    const double t = (w.x * e.z - w.z * e.x) / den;
    const double s = (w.x * dir.z - w.z * dir.x) / den;
    if (t >= 0 && s >= 0 && s <= 1) best = std::min(best, t);
  }
  return best;
}

std::array<Vec2, 4> box_corners(Vec2 c, double heading, double length, double width) {
  const Vec2 u = (length / 2) * direction(heading);
  const Vec2 v = (width / 2) * left_of(direction(heading));
  return {c + u + v, c + u - v, c - u - v, c - u + v};
}

Vec2 laser_origin(const World& w, int r) {
  const Pose p = w.robot(r).pose();
  return Vec2{p.x, p.z} + w.robot(r).laser().def().forward * direction(p.heading);
}

TEST(Laser, ScanLayoutIsThatOfTheSickLms200) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.start();
  const LaserScan& s = w.robot(r).laser().scan();
  ASSERT_EQ(s.ranges.size(), 361u);
  EXPECT_DOUBLE_EQ(s.first_angle, -kPi / 2);
  EXPECT_DOUBLE_EQ(s.angle_step, kPi / 360);
  EXPECT_EQ(s.max_range, 8.0);
  EXPECT_EQ(s.stamp, 0);
}

TEST(Laser, EmptyWorldReadsExactlyMaxRangeAndNeverItsOwnRobot) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.step_until(1 * kSecond);
  const LaserScan& s = w.robot(r).laser().scan();
  ASSERT_EQ(s.ranges.size(), 361u);
  for (double v : s.ranges) EXPECT_EQ(v, 8.0);
}

TEST(Laser, RangesToABoxMatchTheGeometry) {
  for (const double heading : {0.0, 0.4, -2.0}) {
    SCOPED_TRACE(heading);
    World w;
    const int r = w.add_robot(pioneer("a", {0.3, -0.2, heading}));
    // A 2 m x 0.5 m box, 3 m ahead of the robot and turned 20 degrees.
    const Vec2 c = Vec2{0.3, -0.2} + 3.0 * direction(heading + 0.1);
    const double box_heading = heading + deg(20);
    w.add_obstacle(wall({c.x, c.z, box_heading}, 0.5, 2.0));
    w.start();
    const LaserScan& s = w.robot(r).laser().scan();
    ASSERT_EQ(s.ranges.size(), 361u);
    const Vec2 o = laser_origin(w, r);
    const auto corners = box_corners(c, box_heading, 0.5, 2.0);
    int hits = 0, misses = 0;
    for (int i = 0; i < 361; ++i) {
      const double a = w.robot(r).pose().heading + s.first_angle + i * s.angle_step;
      const double want = expected_range(o, direction(a), corners, 8.0);
      if (want < 8.0) {
        ++hits;
        EXPECT_NEAR(s.ranges[i], want, 0.01) << "ray " << i;
      } else {
        ++misses;
        EXPECT_EQ(s.ranges[i], 8.0) << "ray " << i;
      }
    }
    EXPECT_GT(hits, 20);
    EXPECT_GT(misses, 200);
  }
}

TEST(Laser, RangesToALongWallMatchTheGeometry) {
  // A 30 m wall 1.2 m to the robot's front left: its bounding circle holds the laser, and
  // its far ends lie beyond the laser's range.
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0.3}));
  const double wall_heading = 1.2;
  const Vec2 c = Vec2{1.0, 0.8} + 8.0 * direction(wall_heading);
  w.add_obstacle(wall({c.x, c.z, wall_heading}, 30, 0.3));
  w.start();
  const LaserScan& s = w.robot(r).laser().scan();
  const Vec2 o = laser_origin(w, r);
  const auto corners = box_corners(c, wall_heading, 30, 0.3);
  int hits = 0;
  for (int i = 0; i < 361; ++i) {
    const double a = w.robot(r).pose().heading + s.first_angle + i * s.angle_step;
    const double want = expected_range(o, direction(a), corners, 8.0);
    hits += want < 8.0;
    if (want < 8.0) {
      EXPECT_NEAR(s.ranges[i], want, 0.01) << "ray " << i;
    } else {
      EXPECT_EQ(s.ranges[i], 8.0) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Laser, RaysRunFromRightToLeft) {
  World w;
  // Heading 0 faces +Z, so +X is on the robot's left.
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.add_obstacle(wall({2, 0, 0}, 1.0, 0.2));
  w.start();
  const LaserScan& s = w.robot(r).laser().scan();
  for (int i = 0; i <= 180; ++i) EXPECT_EQ(s.ranges[i], 8.0) << i;
  // The leftmost ray (+90 degrees, towards +X) hits the box's near face at x = 1.9.
  EXPECT_NEAR(s.ranges[360], 1.9, 0.01);
}

TEST(Laser, SeesOtherRobots) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  // Crosswise 2 m ahead: its near side (width 0.381) faces the laser.
  w.add_robot(pioneer("b", {0, 2, kPi / 2}));
  w.start();
  const double want = 2 - 0.381 / 2 - w.robot(r).laser().def().forward;
  EXPECT_NEAR(w.robot(r).laser().scan().ranges[180], want, 0.01);
}

TEST(Laser, SeesCylinders) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  ObstacleDef c;
  c.shape = ObstacleShape::Cylinder;
  c.radius = 0.3;
  c.pose = {0, 4, 0};
  w.add_obstacle(c);
  w.start();
  const LaserScan& s = w.robot(r).laser().scan();
  EXPECT_NEAR(s.ranges[180], 4 - 0.3 - 0.16, 0.01);
  // Tangent rays: the cylinder subtends asin(0.3 / 3.84) = 4.48 degrees each side.
  EXPECT_LT(s.ranges[180 + 8], 8.0);
  EXPECT_EQ(s.ranges[180 + 10], 8.0);
}

TEST(Laser, ObstaclesBelowTheBeamAreInvisible) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const double below = w.robot(r).laser().def().height - 0.05;
  w.add_obstacle(wall({0, 2, 0}, 0.5, 2.0, below));
  w.start();
  for (double v : w.robot(r).laser().scan().ranges) EXPECT_EQ(v, 8.0);
}

TEST(Laser, ScansFourTimesASecond) {
  World w;
  w.add_robot(pioneer("a", {0, 0, 0}));
  w.step_until(2 * kSecond);
  std::vector<SensorUpdate> updates;
  w.drain_sensor_updates(updates);
  std::vector<Time> stamps;
  for (const SensorUpdate& u : updates) {
    if (u.sensor == SensorKind::Laser) stamps.push_back(u.t);
  }
  ASSERT_EQ(stamps.size(), 9u);
  for (size_t k = 0; k < stamps.size(); ++k) EXPECT_EQ(stamps[k], k * 250 * kMillisecond);
}

TEST(Laser, FailedLaserPublishesEmptyScans) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.start();
  w.set_laser_failed(r, true);
  w.step_until(300 * kMillisecond);
  EXPECT_TRUE(w.robot(r).laser().scan().ranges.empty());
  EXPECT_EQ(w.robot(r).laser().scan().stamp, 250 * kMillisecond);
  EXPECT_EQ(w.robot(r).laser().min_range(), 8.0);
  w.set_laser_failed(r, false);
  w.step_until(500 * kMillisecond);
  EXPECT_EQ(w.robot(r).laser().scan().ranges.size(), 361u);
}

TEST(Laser, NoiseTouchesHitsOnly) {
  World w({.seed = 3});
  RobotDef d = pioneer("a", {0, 0, 0});
  d.laser.noise_sigma = 0.02;
  const int r = w.add_robot(d);
  w.add_obstacle(wall({0, 3, 0}, 0.5, 1.0));
  w.start();
  const LaserScan& s = w.robot(r).laser().scan();
  int noisy = 0;
  for (int i = 0; i < 361; ++i) {
    if (std::abs(i - 180) > 25) {
      EXPECT_EQ(s.ranges[i], 8.0);
    } else if (std::abs(i - 180) < 5) {
      EXPECT_NEAR(s.ranges[i], 2.59, 0.1);
      noisy += std::abs(s.ranges[i] - 2.59) > 1e-6;
    }
  }
  EXPECT_GT(noisy, 5);
}

}  // namespace
}  // namespace formica::sim
