// sensor, actuator and comms blocks against fake services (tests/blocks/fakes.h).
// Expected values come from the fakes' settings, or are computed here by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/library.h"
#include "engine/run/harness.h"
#include "fakes.h"

namespace formica {
namespace {

using formica::testing::FakeRobot;
using json = nlohmann::ordered_json;

TEST(SensorGps, NotificationAndReadGiveThePosition) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.gps");
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.notify(kChannelGps, Value(), 0.2);
  ASSERT_TRUE(out.count("position"));
  EXPECT_EQ(out["position"], Value::vec2(1.5, -2.0));  // the fake's fix
  EXPECT_EQ(out["x"], Value(1.5));
  EXPECT_EQ(out["z"], Value(-2.0));
  robot.gps.fix = std::make_pair(3.0, 4.0);
  out = h.fire({{"read", Value(true)}});
  EXPECT_EQ(out["position"], Value::vec2(3.0, 4.0));
}

TEST(SensorGps, DropoutIsAFaultNotAStaleFix) {
  FakeRobot robot;
  robot.gps.fix.reset();
  BlockHarness h(standard_library(), "sensor.gps");
  h.set_services(&robot.hub);
  auto out = h.notify(kChannelGps, Value(), 0.2);
  EXPECT_FALSE(out.count("position"));
  EXPECT_TRUE(h.faulted("gps.no_fix"));
}

TEST(SensorGps, NoServiceIsAFault) {
  BlockHarness h(standard_library(), "sensor.gps");
  auto out = h.fire({{"read", Value(true)}});
  EXPECT_TRUE(out.empty() || !out.count("position"));
  EXPECT_TRUE(h.faulted("service.missing"));
}

TEST(SensorCompass, GivesTheHeading) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.compass");
  h.set_services(&robot.hub);
  EXPECT_EQ(h.notify(kChannelCompass, Value(), 0.1)["heading"], Value(0.25));
}

TEST(SensorOdometry, ReadGivesTheDeadReckonedPoseAndDistance) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.odometry");
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.fire({{"read", Value(true)}});
  ASSERT_TRUE(out.count("pose"));
  EXPECT_DOUBLE_EQ(out["pose"].field(0).as_number(), 0.5);
  EXPECT_DOUBLE_EQ(out["pose"].field(1).as_number(), 2.0);
  EXPECT_DOUBLE_EQ(out["pose"].field(2).as_number(), 0.1);
  EXPECT_EQ(out["distance"], Value(2.1));
  robot.odometry.value.x = -1.0;
  EXPECT_DOUBLE_EQ(h.fire({{"read", Value(true)}})["pose"].field(0).as_number(), -1.0);
}

TEST(SensorOdometry, NoServiceIsAFault) {
  BlockHarness h(standard_library(), "sensor.odometry");
  h.fire({{"read", Value(true)}});
  EXPECT_TRUE(h.faulted("service.missing"));
}

LaserScan scan_with(std::vector<double> ranges) {
  LaserScan s;
  s.first_angle = -M_PI / 2;
  s.angle_step = M_PI / static_cast<double>(ranges.size() - 1);
  s.max_range = 8;
  s.ranges = std::move(ranges);
  return s;
}

TEST(SensorLaser, ScanRecordAndRanges) {
  FakeRobot robot;
  robot.laser.latest = scan_with({8, 8, 2.5, 8, 8});
  BlockHarness h(standard_library(), "sensor.laser");
  h.set_services(&robot.hub);
  auto out = h.notify(kChannelLaser, Value(), 0.25);
  ASSERT_TRUE(out.count("scan"));
  const Value& scan = out["scan"];
  EXPECT_EQ(scan.field(0).as_list().size(), 5u);
  EXPECT_DOUBLE_EQ(scan.field(1).as_number(), -M_PI / 2);
  EXPECT_DOUBLE_EQ(scan.field(2).as_number(), M_PI / 4);  // 180 degrees over 4 gaps
  EXPECT_EQ(out["ranges"].as_list()[2], Value(2.5));
}

TEST(SensorLaser, EmptyScanIsAFault) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.laser");
  h.set_services(&robot.hub);
  h.notify(kChannelLaser, Value(), 0.25);
  EXPECT_TRUE(h.faulted("laser.no_scan"));
}

Value scan_value(const LaserScan& s) {
  ValueList r(s.ranges.begin(), s.ranges.end());
  static const Type t = Type::record("scan", {{"ranges", Type::list(Type::number())},
                                              {"first_angle", Type::number()},
                                              {"angle_step", Type::number()},
                                              {"max_range", Type::number()}});
  return Value::record(t, {Value::list(r), s.first_angle, s.angle_step, s.max_range});
}

TEST(SensorLaserSector, ClosestWithinTheSectorOnly) {
  // Rays at -90, -45, 0, 45, 90 degrees. The closest overall (1.0 at -90) lies outside
  // the sector [-50, 50] degrees, so the answer is 3.0 at +45 degrees.
  LaserScan s = scan_with({1.0, 4.0, 5.0, 3.0, 8.0});
  BlockHarness h(standard_library(), "sensor.laser_sector",
                 json{{"from", -50 * M_PI / 180}, {"to", 50 * M_PI / 180}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  auto out = h.fire({{"scan", scan_value(s)}});
  EXPECT_EQ(out["range"], Value(3.0));
  EXPECT_NEAR(out["angle"].as_number(), M_PI / 4, 1e-12);
}

TEST(SensorLaserSector, ToBeforeFromIsALoadError) {
  BlockHarness h(standard_library(), "sensor.laser_sector", json{{"from", 0.5}, {"to", -0.5}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E032"));
}

TEST(SensorLaserClosest, ClosestRayOfTheScan) {
  LaserScan s = scan_with({1.0, 4.0, 0.5, 3.0, 8.0});
  BlockHarness h(standard_library(), "sensor.laser_closest");
  auto out = h.fire({{"scan", scan_value(s)}});
  EXPECT_EQ(out["range"], Value(0.5));
  EXPECT_NEAR(out["angle"].as_number(), 0.0, 1e-12);  // ray 2 of 5 is straight ahead
  EXPECT_EQ(out["index"], Value(int64_t{2}));
}

TEST(SensorBumpers, PressAndReleaseNotifications) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.bumpers");
  h.set_services(&robot.hub);
  static const Type event =
      Type::record("bumper_event", {{"segment", Type::integer()}, {"pressed", Type::boolean()}});
  robot.bumpers.state[2] = true;
  auto out = h.notify(kChannelBumper, Value::record(event, {Value(int64_t{2}), Value(true)}), 1.0);
  EXPECT_EQ(out["any"], Value(true));
  EXPECT_EQ(out["press"], Value(int64_t{2}));
  EXPECT_FALSE(out.count("release"));
  EXPECT_EQ(out["pressed"].as_list()[2], Value(true));
  robot.bumpers.state[2] = false;
  out = h.notify(kChannelBumper, Value::record(event, {Value(int64_t{2}), Value(false)}), 2.0);
  EXPECT_EQ(out["any"], Value(false));
  EXPECT_EQ(out["release"], Value(int64_t{2}));
  EXPECT_EQ(out["mask"], Value(int64_t{0}));
}

// The mask has bit i for segment i: what parts/bumper_jam masks a jammed segment out of.
TEST(SensorBumpers, MaskHasABitASegment) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "sensor.bumpers");
  h.set_services(&robot.hub);
  robot.bumpers.state[0] = true;  // +54 deg
  robot.bumpers.state[3] = true;  // -27 deg
  auto out = h.fire({{"read", Value(true)}});
  EXPECT_EQ(out["mask"], Value(int64_t{1 + 8}));
  EXPECT_EQ(out["any"], Value(true));
  robot.bumpers.state = std::vector<bool>(5, false);
  EXPECT_EQ(h.fire({{"read", Value(true)}})["mask"], Value(int64_t{0}));
}

TEST(SensorOperator, AxesAndButtonsByName) {
  FakeRobot robot;
  robot.op.axes["forward"] = 0.75;
  robot.op.buttons["line"] = true;
  BlockHarness h(standard_library(), "sensor.operator",
                 json{{"axes", {"forward", "turn"}}, {"buttons", {"line"}}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  auto out = h.notify(kChannelOperator, Value(), 0.5);
  EXPECT_EQ(out["forward"], Value(0.75));
  EXPECT_EQ(out["turn"], Value(0.0));  // an axis the operator never moved reads 0
  EXPECT_EQ(out["line"], Value(true));
}

TEST(ActuatorSetPower, AcceptedCommandReachesTheDrive) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.set_power");
  h.set_services(&robot.hub);
  auto out = h.fire({{"left", Value(0.5)}, {"right", Value(-0.25)}});
  EXPECT_EQ(out["done"], Value(true));
  EXPECT_EQ(robot.drive.left, 0.5);
  EXPECT_EQ(robot.drive.right, -0.25);
}

TEST(ActuatorSetPower, OutOfRangeIsAFaultAndTheDriveHoldsStill) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.set_power");
  h.set_services(&robot.hub);
  h.fire({{"left", Value(0.5)}, {"right", Value(0.5)}});
  auto out = h.fire({{"left", Value(1.5)}, {"right", Value(0.5)}});
  EXPECT_FALSE(out.count("done"));
  EXPECT_TRUE(h.faulted("drive.out_of_range"));
  EXPECT_EQ(robot.drive.left, 0.0);
  EXPECT_EQ(robot.drive.right, 0.0);
}

// One wheel changes, the other keeps the power it was last given (a LEGO NXT motor).
TEST(ActuatorSetWheelPower, OneWheelChangesAndTheOtherKeepsItsPower) {
  FakeRobot robot;
  robot.drive.set_power(0.3, -0.2);
  BlockHarness left(standard_library(), "actuator.set_wheel_power", json{{"wheel", "left"}});
  ASSERT_TRUE(left.ok()) << format_diagnostics(left.diagnostics());
  left.set_services(&robot.hub);
  EXPECT_EQ(left.fire({{"power", Value(0.6)}})["done"], Value(true));
  EXPECT_EQ(robot.drive.left, 0.6);
  EXPECT_EQ(robot.drive.right, -0.2);
  BlockHarness right(standard_library(), "actuator.set_wheel_power", json{{"wheel", "right"}});
  right.set_services(&robot.hub);
  EXPECT_EQ(right.fire({{"power", Value(-1.0)}})["done"], Value(true));
  EXPECT_EQ(robot.drive.left, 0.6);
  EXPECT_EQ(robot.drive.right, -1.0);
}

TEST(ActuatorSetWheelPower, RefusedAsSetPowerAndAWheelNotNamedIsE031) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "actuator.set_wheel_power", json{{"wheel", "right"}});
  h.set_services(&robot.hub);
  auto out = h.fire({{"power", Value(1.5)}});
  EXPECT_FALSE(out.count("done"));
  EXPECT_TRUE(h.faulted("drive.out_of_range"));
  robot.drive.set_enabled(false);
  h.fire({{"power", Value(0.5)}});
  EXPECT_TRUE(h.faulted("drive.disabled"));
  BlockHarness wrong(standard_library(), "actuator.set_wheel_power", json{{"wheel", "middle"}});
  EXPECT_FALSE(wrong.ok());
  ASSERT_FALSE(wrong.diagnostics().items().empty());
  EXPECT_EQ(wrong.diagnostics().items().front().code, "E031");
}

TEST(ActuatorSetPower, DisabledDriveIsAFault) {
  FakeRobot robot;
  robot.drive.set_enabled(false);
  BlockHarness h(standard_library(), "actuator.set_power");
  h.set_services(&robot.hub);
  h.fire({{"left", Value(0.5)}, {"right", Value(0.5)}});
  EXPECT_TRUE(h.faulted("drive.disabled"));
}

TEST(ActuatorStopAndEnable, AllStopThenEnable) {
  FakeRobot robot;
  BlockHarness stop(standard_library(), "actuator.stop");
  stop.set_services(&robot.hub);
  EXPECT_EQ(stop.fire({{"in", Value(true)}})["done"], Value(true));
  EXPECT_FALSE(robot.drive.enabled());
  EXPECT_EQ(robot.drive.stops, 1);
  BlockHarness enable(standard_library(), "actuator.enable");
  enable.set_services(&robot.hub);
  EXPECT_EQ(enable.fire({{"enable", Value(true)}})["done"], Value(true));
  EXPECT_TRUE(robot.drive.enabled());
}

TEST(CommsPublish, SendsOnTheTopic) {
  FakeRobot robot;
  BlockHarness h(standard_library(), "comms.publish", json{{"topic", "pose/leader"}},
                 {{"in", "pose"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  h.set_services(&robot.hub);
  h.fire({{"in", Value::pose(1, 2, 0.5)}});
  ASSERT_EQ(robot.radio.sent.size(), 1u);
  EXPECT_EQ(robot.radio.sent[0].first, "pose/leader");
  EXPECT_EQ(robot.radio.sent[0].second, Value::pose(1, 2, 0.5));
}

TEST(CommsReceive, EmitsWhatArrivesOnItsTopicOnly) {
  BlockHarness h(standard_library(), "comms.receive",
                 json{{"topic", "pose/leader"}, {"type", "pose"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_EQ(h.notify(radio_channel("pose/leader"), Value::pose(3, 4, 0), 0.1)["out"],
            Value::pose(3, 4, 0));
  EXPECT_TRUE(h.notify(radio_channel("pose/other"), Value::pose(9, 9, 0), 0.2).empty());
}

TEST(CommsReceive, UnknownTypeIsALoadError) {
  BlockHarness h(standard_library(), "comms.receive", json{{"topic", "x"}, {"type", "poze"}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E037"));
}

}  // namespace
}  // namespace formica
