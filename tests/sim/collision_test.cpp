// Collision episodes, and obstacles: movable ones get pushed, static ones stay.
#include <gtest/gtest.h>

#include <numbers>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::events_of;
using testing::pioneer;
using testing::wall;

TEST(Collisions, TwoRobotsCollidingAreReportedOncePerEpisode) {
  World w;
  const int a = w.add_robot(pioneer("a", {0, 0, 0}));
  const int b = w.add_robot(pioneer("b", {0.1, 2, std::numbers::pi}));
  w.robot(a).drive().set_power(0.5, 0.5);
  w.robot(b).drive().set_power(0.5, 0.5);
  w.step_until(4 * kSecond);  // meet after about 1.7 s, then push against each other
  std::vector<WorldEvent> events;
  w.drain_events(events);
  int began = 0;
  for (const WorldEvent& e : events) {
    if (e.kind != WorldEventKind::CollisionBegan) continue;
    ++began;
    EXPECT_EQ(e.robot, a);
    EXPECT_EQ(e.other, BodyRef::robot(b));
    EXPECT_NEAR(e.position.z, 1.0, 0.1);
    EXPECT_GT(e.t, 1 * kSecond);
    EXPECT_LT(e.t, 2500 * kMillisecond);
  }
  EXPECT_EQ(began, 1);

  w.robot(a).drive().set_power(-0.5, -0.5);
  w.robot(b).drive().set_power(-0.5, -0.5);
  w.step_until(6 * kSecond);
  const auto ended = events_of(w, WorldEventKind::CollisionEnded);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].other, BodyRef::robot(b));
}

TEST(Collisions, HittingAnObstacleIsReportedWithItsHandle) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const ObstacleId o = w.add_obstacle(wall({0, 1.5, 0}, 0.2, 3.0));
  w.robot(r).drive().set_power(0.4, 0.4);
  w.step_until(4 * kSecond);
  const auto began = events_of(w, WorldEventKind::CollisionBegan);
  ASSERT_EQ(began.size(), 1u);
  EXPECT_EQ(began[0].robot, r);
  EXPECT_EQ(began[0].other, BodyRef::obstacle(o));
}

TEST(Obstacles, AStaticObstacleDoesNotMove) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  ObstacleDef d = wall({0, 1.2, 0}, 0.5, 0.5, 0.5);
  const ObstacleId o = w.add_obstacle(d);
  const Pose before = w.obstacle(o)->pose();
  w.robot(r).drive().set_power(0.8, 0.8);
  w.step_until(4 * kSecond);
  EXPECT_EQ(w.obstacle(o)->pose(), before);
  // The robot is held at the box's near face (z = 0.95), its front 0.21 m ahead of the axle.
  EXPECT_LT(w.robot(r).pose().z, 0.95 - 0.2);
}

TEST(Obstacles, AMovableObstacleIsPushed) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  ObstacleDef d = wall({0, 1.2, 0}, 0.5, 0.5, 0.5);
  d.movable = true;
  d.mass = 3;
  d.friction = 0.4;
  const ObstacleId o = w.add_obstacle(d);
  w.robot(r).drive().set_power(0.5, 0.5);
  w.step_until(4 * kSecond);
  const Pose after = w.obstacle(o)->pose();
  EXPECT_GT(after.z, 2.0);
  EXPECT_NEAR(after.x, 0, 0.3);
  EXPECT_GE(events_of(w, WorldEventKind::CollisionBegan).size(), 1u);
}

TEST(Obstacles, RemoveAndMoveEditTheWorldAndStaleHandlesFail) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const ObstacleId o = w.add_obstacle(wall({0, 3, 0}, 0.5, 1.0));
  w.start();
  EXPECT_LT(w.robot(r).laser().scan().ranges[180], 3.0);
  ASSERT_TRUE(w.move_obstacle(o, {0, 5, 0}));
  w.step_until(300 * kMillisecond);
  EXPECT_NEAR(w.robot(r).laser().scan().ranges[180], 5 - 0.25 - 0.16, 0.01);
  ASSERT_TRUE(w.remove_obstacle(o));
  EXPECT_EQ(w.obstacle(o), nullptr);
  EXPECT_FALSE(w.remove_obstacle(o));
  EXPECT_FALSE(w.move_obstacle(o, {0, 0, 0}));
  w.step_until(600 * kMillisecond);
  EXPECT_EQ(w.robot(r).laser().scan().ranges[180], 8.0);
  // The slot is reused under a new generation; the old handle still names nothing.
  const ObstacleId o2 = w.add_obstacle(wall({0, 4, 0}, 0.5, 1.0));
  EXPECT_EQ(o2.index, o.index);
  EXPECT_NE(o2.generation, o.generation);
  EXPECT_EQ(w.obstacle(o), nullptr);
  EXPECT_NE(w.obstacle(o2), nullptr);
  EXPECT_EQ(w.obstacles(), std::vector<ObstacleId>{o2});
}

TEST(Obstacles, MovableCylindersStandAndRoll) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  ObstacleDef d;
  d.shape = ObstacleShape::Cylinder;
  d.radius = 0.2;
  d.height = 0.6;
  d.pose = {0, 1.2, 0};
  d.movable = true;
  d.mass = 2;
  const ObstacleId o = w.add_obstacle(d);
  w.step_until(1 * kSecond);
  // Standing on its base after settling, not lying down.
  EXPECT_NEAR(w.obstacle(o)->footprint().y_max, 0.6, 0.01);
  w.robot(r).drive().set_power(0.5, 0.5);
  w.step_until(4 * kSecond);
  EXPECT_GT(w.obstacle(o)->pose().z, 1.5);
}

}  // namespace
}  // namespace formica::sim
