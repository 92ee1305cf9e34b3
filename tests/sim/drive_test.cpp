// The differential drive: speed, turning, acceleration limit, refusals and kill.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace formica::sim {
namespace {

using testing::distance;
using testing::events_of;
using testing::pioneer;

TEST(Drive, FullPowerDrivesStraightAtMaxWheelSpeed) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  ASSERT_EQ(w.robot(r).drive().set_power(1, 1), DriveResult::Ok);
  w.step_until(1 * kSecond);  // 0.4 s of ramp, then settle
  const Pose p1 = w.robot(r).pose();
  w.step_until(3 * kSecond);
  const Pose p2 = w.robot(r).pose();
  const double expected = w.robot(r).def().drive.max_wheel_speed;
  EXPECT_NEAR(distance(p1, p2) / 2.0, expected, 0.05 * expected);
  // Straight along +Z, the heading-0 direction.
  EXPECT_NEAR(p2.x, 0, 0.02);
  EXPECT_GT(p2.z, 2.5);
  EXPECT_NEAR(p2.heading, 0, 0.01);
}

TEST(Drive, HeadingNinetyDegreesDrivesAlongPlusX) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, std::numbers::pi / 2}));
  w.robot(r).drive().set_power(0.5, 0.5);
  w.step_until(2 * kSecond);
  const Pose p = w.robot(r).pose();
  EXPECT_GT(p.x, 0.8);
  EXPECT_NEAR(p.z, 0, 0.02);
}

TEST(Drive, EqualAndOppositePowersTurnOnTheSpot) {
  for (const double power : {0.5, 1.0}) {
    SCOPED_TRACE(power);
    World w;
    const int r = w.add_robot(pioneer("a", {1, 2, 0}));
    const Pose start = w.robot(r).pose();
    // Right wheel forward: a left turn, the heading grows.
    w.robot(r).drive().set_power(-power, power);
    w.step_until(1 * kSecond);
    double turned = 0;
    double last = w.robot(r).pose().heading;
    while (w.now() < 3 * kSecond) {
      w.step();
      const double h = w.robot(r).pose().heading;
      turned += wrap_angle(h - last);
      last = h;
    }
    const RobotDef& def = w.robot(r).def();
    const double expected_rate =
        2 * power * def.drive.max_wheel_speed / def.chassis.wheel_separation;
    EXPECT_NEAR(turned / 2.0, expected_rate, 0.05 * expected_rate);
    EXPECT_LT(distance(w.robot(r).pose(), start), 0.05);
  }
}

TEST(Drive, AccelerationIsLimited) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().set_power(1, 1);
  w.step_until(100 * kMillisecond);
  const DriveDef& d = w.robot(r).def().drive;
  const double speed = length(w.robot(r).velocity());
  EXPECT_NEAR(speed, d.max_wheel_accel * 0.1, 0.05);
  EXPECT_NEAR(w.robot(r).drive().setpoints().left, d.max_wheel_accel * 0.1, 1e-9);
}

TEST(Drive, PowerOutOfRangeIsRefusedAndTheRobotStaysStill) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const Pose start = w.robot(r).pose();
  EXPECT_EQ(w.robot(r).drive().set_power(1.5, 1.5), DriveResult::OutOfRange);
  EXPECT_EQ(w.robot(r).drive().set_power(0.5, -1.01), DriveResult::OutOfRange);
  EXPECT_EQ(w.robot(r).wheel_powers(), (WheelPair{0, 0}));
  w.step_until(2 * kSecond);
  EXPECT_LT(distance(w.robot(r).pose(), start), 1e-3);
  const auto faults = events_of(w, WorldEventKind::DriveFault);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[0].fault, DriveResult::OutOfRange);
  EXPECT_EQ(faults[0].robot, r);
  EXPECT_EQ(faults[0].t, 0);
  EXPECT_EQ(w.robot(r).drive().fault_count(), 2);
}

TEST(Drive, NonFinitePowerIsRefusedAndTheRobotStaysStill) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  const Pose start = w.robot(r).pose();
  EXPECT_EQ(w.robot(r).drive().set_power(std::nan(""), 0.5), DriveResult::NotFinite);
  EXPECT_EQ(w.robot(r).drive().set_power(0.5, INFINITY), DriveResult::NotFinite);
  w.step_until(2 * kSecond);
  EXPECT_LT(distance(w.robot(r).pose(), start), 1e-3);
  const auto faults = events_of(w, WorldEventKind::DriveFault);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[1].fault, DriveResult::NotFinite);
}

TEST(Drive, RefusedCommandStopsAMovingRobot) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().set_power(1, 1);
  w.step_until(1 * kSecond);
  EXPECT_EQ(w.robot(r).drive().set_power(2, 2), DriveResult::OutOfRange);
  w.step_until(2 * kSecond);
  const Pose p = w.robot(r).pose();
  w.step_until(3 * kSecond);
  EXPECT_LT(distance(w.robot(r).pose(), p), 1e-3);
}

TEST(Drive, DisabledDriveRefusesOnceAndHolds) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  Drive& d = w.robot(r).drive();
  d.stop();
  EXPECT_FALSE(d.enabled());
  EXPECT_EQ(d.set_power(0.5, 0.5), DriveResult::Disabled);
  EXPECT_EQ(d.set_power(0.5, 0.5), DriveResult::Disabled);
  w.step_until(1 * kSecond);
  EXPECT_LT(length(w.robot(r).velocity()), 1e-3);
  // One fault event per disabled spell.
  EXPECT_EQ(events_of(w, WorldEventKind::DriveFault).size(), 1u);
  d.set_enabled(true);
  EXPECT_EQ(d.set_power(0.5, 0.5), DriveResult::Ok);
  w.step_until(2 * kSecond);
  EXPECT_GT(length(w.robot(r).velocity()), 0.5);
}

TEST(Drive, KillStopsTheRobotDeadForGood) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().set_power(1, 1);
  w.step_until(1 * kSecond);
  w.kill_robot(r);
  EXPECT_EQ(length(w.robot(r).velocity()), 0.0);
  const Pose p = w.robot(r).pose();
  w.robot(r).drive().set_enabled(true);
  EXPECT_FALSE(w.robot(r).drive().enabled());
  EXPECT_EQ(w.robot(r).drive().set_power(1, 1), DriveResult::Disabled);
  w.step_until(2 * kSecond);
  EXPECT_LT(distance(w.robot(r).pose(), p), 0.01);
  EXPECT_TRUE(w.robot(r).killed());
  EXPECT_EQ(events_of(w, WorldEventKind::RobotKilled).size(), 1u);
}

TEST(Drive, OdometryFollowsTheTruePose) {
  World w;
  const int r = w.add_robot(pioneer("a", {0.5, -1, 0.3}));
  w.robot(r).drive().set_power(0.6, 0.4);
  w.step_until(3 * kSecond);
  const Pose truth = w.robot(r).pose();
  const Pose odo = w.robot(r).odometry().pose();
  EXPECT_EQ(w.robot(r).odometry().last_reading(), 3 * kSecond);
  EXPECT_LT(distance(truth, odo), 0.03);
  EXPECT_NEAR(wrap_angle(truth.heading - odo.heading), 0, 0.02);
  // The right wheel is slower: a right turn, heading shrinks.
  EXPECT_LT(truth.heading, 0.3);
}

TEST(Drive, WheelSpeedsMatchSetpointsOnceSettled) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().set_power(0.5, -0.25);
  w.step_until(1 * kSecond);
  const WheelPair s = w.robot(r).wheel_speeds();
  EXPECT_NEAR(s.left, 0.6, 0.01);
  EXPECT_NEAR(s.right, -0.3, 0.01);
  EXPECT_EQ(w.robot(r).wheel_powers(), (WheelPair{0.5, -0.25}));
}

}  // namespace
}  // namespace formica::sim
