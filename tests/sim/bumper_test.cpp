// The front bumper ring: which segment a contact presses, press and release events.
#include <gtest/gtest.h>

#include <set>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::pioneer;
using testing::wall;

std::set<int> pressed_segments(const Robot& r) {
  std::set<int> s;
  for (int i = 0; i < r.bumpers().segment_count(); ++i) {
    if (r.bumpers().pressed(i)) s.insert(i);
  }
  return s;
}

TEST(Bumpers, SegmentsAreLeftToRightAt54And27Degrees) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const Bumpers& b = w.robot(r).bumpers();
  ASSERT_EQ(b.segment_count(), 5);
  EXPECT_EQ(b.segment_at(deg(54)), 0);
  EXPECT_EQ(b.segment_at(deg(30)), 1);
  EXPECT_EQ(b.segment_at(deg(-5)), 2);
  EXPECT_EQ(b.segment_at(deg(-27)), 3);
  EXPECT_EQ(b.segment_at(deg(-60)), 4);
  EXPECT_EQ(b.segment_at(deg(80)), -1);
  EXPECT_EQ(b.segment_at(deg(180)), -1);
}

TEST(Bumpers, HeadOnIntoAWallPressesTheCentreSegmentAndBackingOffReleasesIt) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.add_obstacle(wall({0, 1.5, 0}, 0.2, 3.0));
  w.robot(r).drive().set_power(0.3, 0.3);
  w.step_until(4 * kSecond);
  EXPECT_EQ(pressed_segments(w.robot(r)), std::set<int>{2});
  std::vector<WorldEvent> events;
  w.drain_events(events);
  int presses = 0;
  for (const WorldEvent& e : events) {
    if (e.kind == WorldEventKind::BumperPressed) {
      ++presses;
      EXPECT_EQ(e.segment, 2);
      EXPECT_NEAR(e.position.z, 1.4, 0.02);
    }
  }
  EXPECT_EQ(presses, 1);

  w.robot(r).drive().set_power(-0.3, -0.3);
  w.step_until(5 * kSecond);
  EXPECT_TRUE(pressed_segments(w.robot(r)).empty());
  const auto releases = testing::events_of(w, WorldEventKind::BumperReleased);
  ASSERT_EQ(releases.size(), 1u);
  EXPECT_EQ(releases[0].segment, 2);
  EXPECT_EQ(releases[0].robot, r);
}

TEST(Bumpers, AnAngledHitPressesASideSegmentFirst) {
  // Turned 35 degrees left, the robot meets a wall ahead with its front right corner
  // (bearing -40 degrees: segment 3); turned right, with its front left corner. Pushing on,
  // it swings flush against the wall, so only the first press is checked.
  for (const double heading : {deg(35), deg(-35)}) {
    SCOPED_TRACE(heading);
    World w;
    const int r = w.add_robot(pioneer("a", {0, 0, heading}));
    w.add_obstacle(wall({0, 1.2, 0}, 0.2, 6.0));
    w.robot(r).drive().set_power(0.3, 0.3);
    w.step_until(4 * kSecond);
    const auto presses = testing::events_of(w, WorldEventKind::BumperPressed);
    ASSERT_FALSE(presses.empty());
    EXPECT_EQ(presses[0].segment, heading > 0 ? 3 : 1);
  }
}

TEST(Bumpers, BackingIntoAWallPressesNothing) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.add_obstacle(wall({0, -1.0, 0}, 0.2, 3.0));
  w.robot(r).drive().set_power(-0.3, -0.3);
  w.step_until(4 * kSecond);
  EXPECT_TRUE(pressed_segments(w.robot(r)).empty());
  EXPECT_EQ(testing::events_of(w, WorldEventKind::BumperPressed).size(), 0u);
  EXPECT_LT(w.robot(r).pose().z, -0.5);  // it did reach the wall
}

TEST(Bumpers, TwoRobotsHeadOnBothPressTheirCentreSegments) {
  World w;
  const int a = w.add_robot(pioneer("a", {0, 0, 0}));
  const int b = w.add_robot(pioneer("b", {0, 2, std::numbers::pi}));
  w.robot(a).drive().set_power(0.3, 0.3);
  w.robot(b).drive().set_power(0.3, 0.3);
  w.step_until(4 * kSecond);
  EXPECT_EQ(pressed_segments(w.robot(a)), std::set<int>{2});
  EXPECT_EQ(pressed_segments(w.robot(b)), std::set<int>{2});
}

}  // namespace
}  // namespace formica::sim
