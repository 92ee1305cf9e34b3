// The world's own API: definitions checked on creation, time, outboxes, clearance.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::pioneer;
using testing::wall;

TEST(World, BadDefinitionsAreRefusedWithAReason) {
  EXPECT_NE(validate(WorldDef{.step = 0}), "");
  EXPECT_THROW(World(WorldDef{.step = -1}), std::invalid_argument);
  World w;
  RobotDef r = pioneer("a", {0, 0, 0});
  r.drive.max_wheel_speed = 0;
  EXPECT_NE(validate(r), "");
  EXPECT_THROW(w.add_robot(r), std::invalid_argument);
  ObstacleDef o = wall({0, 0, 0}, 1, 1);
  o.height = -1;
  EXPECT_NE(validate(o), "");
  EXPECT_THROW(w.add_obstacle(o), std::invalid_argument);
  EXPECT_EQ(validate(pioneer("a", {0, 0, 0})), "");
  EXPECT_EQ(w.robot_count(), 0);
}

TEST(World, StepsAdvanceTimeInWholeNanoseconds) {
  World w({.step = 0.005});
  EXPECT_EQ(w.step_length(), 5 * kMillisecond);
  EXPECT_EQ(w.step_until(1 * kSecond), 200);
  EXPECT_EQ(w.now(), 1 * kSecond);
  EXPECT_EQ(w.step_count(), 200);
}

TEST(World, ARobotAtRestStaysPutOnItsWheels) {
  World w;
  const int r = w.add_robot(pioneer("a", {2, 3, 1}));
  w.step_until(2 * kSecond);
  const Pose p = w.robot(r).pose();
  EXPECT_NEAR(p.x, 2, 1e-3);
  EXPECT_NEAR(p.z, 3, 1e-3);
  EXPECT_NEAR(p.heading, 1, 1e-3);
  const Footprint f = w.robot(r).footprint();
  EXPECT_NEAR(f.y_min, 0.04, 0.005);
  EXPECT_NEAR(f.y_max, 0.237, 0.005);
}

TEST(World, SensorUpdatesComeOutByTimeThenRobotThenSensor) {
  World w;
  w.add_robot(pioneer("a", {0, 0, 0}));
  w.add_robot(pioneer("b", {3, 0, 0}));
  w.step_until(1 * kSecond);
  std::vector<SensorUpdate> u;
  w.drain_sensor_updates(u);
  ASSERT_FALSE(u.empty());
  for (size_t k = 1; k < u.size(); ++k) {
    EXPECT_LE(std::tie(u[k - 1].t, u[k - 1].robot, u[k - 1].sensor),
              std::tie(u[k].t, u[k].robot, u[k].sensor));
  }
  // At t = 0 every sensor of both robots reads once: GPS, compass, odometry, laser.
  EXPECT_EQ(std::count_if(u.begin(), u.end(), [](const SensorUpdate& s) { return s.t == 0; }), 8);
  std::vector<SensorUpdate> again;
  w.drain_sensor_updates(again);
  EXPECT_TRUE(again.empty());
}

TEST(World, ServicesExposeWhatIsFitted) {
  World w;
  RobotDef d = pioneer("a", {0, 0, 0});
  d.laser.fitted = false;
  const int r = w.add_robot(d);
  const RobotServices s = w.robot(r).services();
  EXPECT_NE(s.drive, nullptr);
  EXPECT_NE(s.gps, nullptr);
  EXPECT_NE(s.compass, nullptr);
  EXPECT_NE(s.bumpers, nullptr);
  EXPECT_EQ(s.laser, nullptr);
  EXPECT_EQ(s.radio, nullptr);
  // Through the interface, as a block would.
  EXPECT_EQ(s.drive->set_power(0.2, 0.2), DriveResult::Ok);
  EXPECT_EQ(s.bumpers->segment_count(), 5);
}

TEST(World, MinimumClearanceBetweenFootprints) {
  World w;
  // Side by side 2 m apart (centre to centre), so 2 - 0.381 m between their sides.
  const int a = w.add_robot(pioneer("a", {0, 0, 0}));
  const int b = w.add_robot(pioneer("b", {2, 0, 0}));
  const ObstacleId o = w.add_obstacle(wall({0, 3, 0}, 1, 1));
  const auto c = w.min_clearance();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[a].to_robot, 2 - 0.381, 1e-9);
  EXPECT_EQ(c[a].nearest_robot, b);
  EXPECT_EQ(c[b].nearest_robot, a);
  // Robot a's front is 0.21 m ahead of its axle; the box's near face is at z = 2.5.
  EXPECT_NEAR(c[a].to_obstacle, 2.5 - 0.21, 1e-9);
  EXPECT_EQ(c[a].nearest_obstacle, o);
  EXPECT_EQ(std::isinf(w.min_clearance(0.5)[a].to_robot), true);
}

TEST(World, EventsAreDrainedOnce) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().set_power(3, 0);
  std::vector<WorldEvent> e;
  w.drain_events(e);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(to_string(e[0].kind), "drive_fault");
  EXPECT_EQ(to_string(e[0].fault), "out_of_range");
  e.clear();
  w.drain_events(e);
  EXPECT_TRUE(e.empty());
}

}  // namespace
}  // namespace formica::sim
