// The world's faults (docs/world.md, "Faults"): each one is what happens to the robot
// physically, checked against the same world without it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "blocks/library.h"
#include "sim/expectations.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "sim_test_util.h"

namespace formica::sim {
namespace {

using testing::distance;
using testing::events_of;
using testing::pioneer;

TEST(BumperStuck, ReadsPressedWithNothingTouchingUntilFreed) {
  World w;
  const int r = w.add_robot(pioneer("r", {0, 0, 0}));
  w.step_until(100 * kMillisecond);
  EXPECT_FALSE(w.robot(r).bumpers().pressed(2));
  w.set_bumper_stuck(r, 2, true);
  w.step();
  EXPECT_TRUE(w.robot(r).bumpers().pressed(2));
  EXPECT_FALSE(w.robot(r).bumpers().pressed(1));
  auto pressed = events_of(w, WorldEventKind::BumperPressed);
  ASSERT_EQ(pressed.size(), 1u);
  EXPECT_EQ(pressed[0].segment, 2);
  w.step_until(2 * kSecond);  // stays down: no chatter, no second press
  EXPECT_TRUE(w.robot(r).bumpers().pressed(2));
  EXPECT_TRUE(events_of(w, WorldEventKind::BumperPressed).empty());
  w.set_bumper_stuck(r, 2, false);
  w.step_until(w.now() + 100 * kMillisecond);
  EXPECT_FALSE(w.robot(r).bumpers().pressed(2));
  EXPECT_EQ(events_of(w, WorldEventKind::BumperReleased).size(), 1u);
  EXPECT_THROW(w.set_bumper_stuck(r, 5, true), std::out_of_range);
}

// Drives at half power on both wheels for `seconds`, with the left wheel gripping `grip` of
// its surface speed; returns (true path length, odometry path length).
std::pair<double, double> straight_run(double grip, double seconds) {
  World w;
  const int r = w.add_robot(pioneer("r", {0, 0, 0}));
  if (grip < 1) w.set_wheel_slip(r, 0, grip);
  w.robot(r).drive().set_power(0.5, 0.5);
  double path = 0;
  Pose before = w.robot(r).pose();
  while (w.now() < from_seconds(seconds)) {
    w.step();
    path += distance(w.robot(r).pose(), before);
    before = w.robot(r).pose();
  }
  return {path, w.robot(r).odometry().distance()};
}

TEST(WheelSlip, OdometryCountsMoreThanTheRobotTravels) {
  const auto [grip_true, grip_odo] = straight_run(1.0, 3.0);
  const auto [slip_true, slip_odo] = straight_run(0.5, 3.0);
  // Gripping, odometry and truth agree; the encoders see the same wheel turns either way.
  EXPECT_NEAR(grip_odo, grip_true, 0.02 * grip_true);
  EXPECT_NEAR(slip_odo, grip_odo, 0.05 * grip_odo);
  // Slipping, the left wheel moves the robot half as far as it turns: a quarter less in all.
  EXPECT_NEAR(slip_true, 0.75 * slip_odo, 0.05 * slip_odo);
}

TEST(WheelSlip, TheSlippingSideFallsBehind) {
  World w;
  const int r = w.add_robot(pioneer("r", {0, 0, 0}));
  w.set_wheel_slip(r, 1, 0.5);  // the right wheel slips: the robot turns right
  w.robot(r).drive().set_power(0.5, 0.5);
  w.step_until(2 * kSecond);
  EXPECT_LT(w.robot(r).pose().heading, -0.1);
  EXPECT_NEAR(w.robot(r).odometry().pose().heading, 0.0, 0.01);  // the encoders turn alike
  EXPECT_THROW(w.set_wheel_slip(r, 2, 0.5), std::invalid_argument);
  EXPECT_THROW(w.set_wheel_slip(r, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(w.set_wheel_slip(r, 0, 1.5), std::invalid_argument);
}

TEST(DriveHang, RefusesCommandsAndCoastsToAStop) {
  World w;
  const int r = w.add_robot(pioneer("r", {0, 0, 0}));
  Drive& d = w.robot(r).drive();
  d.set_power(0.5, 0.5);
  w.step_until(2 * kSecond);
  const double cruising = length(w.robot(r).velocity());
  EXPECT_GT(cruising, 0.5);
  events_of(w, WorldEventKind::DriveFault);
  w.set_drive_hung(r, true);
  EXPECT_EQ(d.set_power(0.5, 0.5), DriveResult::NoResponse);
  EXPECT_EQ(d.set_power(0.6, 0.6), DriveResult::NoResponse);
  const auto faults = events_of(w, WorldEventKind::DriveFault);
  ASSERT_EQ(faults.size(), 1u);  // one report per hang
  EXPECT_EQ(faults[0].fault, DriveResult::NoResponse);
  // Unpowered, it rolls on, slowing against the gearbox drag, and stands within seconds.
  w.step_until(w.now() + 300 * kMillisecond);
  const double coasting = length(w.robot(r).velocity());
  EXPECT_GT(coasting, 0.1);
  EXPECT_LT(coasting, cruising);
  w.step_until(w.now() + 3 * kSecond);
  EXPECT_LT(length(w.robot(r).velocity()), 0.01);
  w.set_drive_hung(r, false);
  EXPECT_EQ(d.set_power(0.5, 0.5), DriveResult::Ok);
  w.step_until(w.now() + 2 * kSecond);
  EXPECT_GT(length(w.robot(r).velocity()), 0.5);
}

TEST(DriveHang, CancelsAMotionUnderWay) {
  World w;
  const int r = w.add_robot(pioneer("r", {0, 0, 0}));
  ASSERT_EQ(w.robot(r).drive().drive_distance(2.0, 0.5).result, DriveResult::Ok);
  w.step_until(500 * kMillisecond);
  w.set_drive_hung(r, true);
  EXPECT_EQ(events_of(w, WorldEventKind::MotionCancelled).size(), 1u);
  EXPECT_EQ(w.robot(r).drive().drive_distance(1.0, 0.5).result, DriveResult::NoResponse);
}

ScenarioSpec load(const std::string& text, Diagnostics& diags) {
  auto spec = load_scenario_text(text, "faults.scenario.json", diags);
  EXPECT_TRUE(spec) << format_diagnostics(diags);
  return spec ? *spec : ScenarioSpec{};
}

std::string three_robots(const std::string& events) {
  return R"({"format": "formica-scenario/1", "name": "radio", "duration": 2,
    "robots": [{"name": "a", "start": {"x": 0, "z": 0}}, {"name": "b", "start": {"x": 2, "z": 0}},
               {"name": "c", "start": {"x": 4, "z": 0}}],
    "events": )" +
         events + "}";
}

TEST(RadioLoss, ALinkOrAWholeRadioGoesSilentAndComesBack) {
  Diagnostics diags;
  ScenarioSpec spec = load(three_robots(R"([
      {"at": 0.5, "do": "radio_loss", "robot": "a", "with": "b"},
      {"at": 1.0, "do": "radio_loss", "robot": "c"},
      {"at": 1.5, "do": "radio_restore", "robot": "b", "with": "a"},
      {"at": 1.8, "do": "radio_restore", "robot": "c"}])"),
                           diags);
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.run(400 * kMillisecond);
  EXPECT_TRUE(runner.radio_link_up(0, 1));
  runner.run(600 * kMillisecond);
  EXPECT_FALSE(runner.radio_link_up(0, 1));
  EXPECT_FALSE(runner.radio_link_up(1, 0));  // both ways
  EXPECT_TRUE(runner.radio_link_up(0, 2));
  runner.run(1100 * kMillisecond);
  EXPECT_FALSE(runner.radio_link_up(0, 2));
  EXPECT_FALSE(runner.radio_link_up(2, 1));
  runner.run(1600 * kMillisecond);
  EXPECT_TRUE(runner.radio_link_up(0, 1));  // restored from either end
  EXPECT_FALSE(runner.radio_link_up(1, 2));
  runner.run();
  EXPECT_TRUE(runner.radio_link_up(1, 2));
  EXPECT_THROW((void)runner.radio_link_up(0, 3), std::out_of_range);
}

TEST(FaultEvents, EachLogsAWorldLineWithItsDetails) {
  Diagnostics diags;
  ScenarioSpec spec = load(three_robots(R"([
      {"at": 0.2, "do": "radio_loss", "robot": "a", "with": "b"},
      {"at": 0.3, "do": "bumper_stuck", "robot": "b", "segment": 4},
      {"at": 0.4, "do": "wheel_slip", "robot": "c", "wheel": "right", "factor": 0.25},
      {"at": 0.5, "do": "drive_hang", "robot": "a"},
      {"at": 0.6, "do": "drive_resume", "robot": "a"},
      {"at": 0.7, "do": "bumper_release", "robot": "b"}])"),
                           diags);
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  MemorySink memory;
  runner.add_sink(memory);
  runner.run();
  runner.finish();
  std::vector<nlohmann::ordered_json> world;
  for (const auto& e : memory.events) {
    if (e.kind() == "world") world.push_back(e.json);
  }
  ASSERT_EQ(world.size(), 6u);
  EXPECT_EQ(world[0]["event"], "radio_loss");
  EXPECT_EQ(world[0]["with"], "b");
  EXPECT_EQ(world[1]["segment"], 4);
  EXPECT_EQ(world[2]["wheel"], "right");
  EXPECT_EQ(world[2]["factor"], 0.25);
  EXPECT_EQ(world[3]["event"], "drive_hang");
  EXPECT_EQ(world[4]["event"], "drive_resume");
  EXPECT_EQ(world[5]["segment"], 2);  // the front, when none is named
  EXPECT_DOUBLE_EQ(runner.world().robot(2).wheel_slip(1), 0.25);
  EXPECT_FALSE(runner.world().robot(0).drive().hung());
  EXPECT_TRUE(runner.world().robot(1).bumpers().stuck(4));
}

TEST(FaultEvents, TheLoaderChecksTheirDetails) {
  struct Case {
    const char* event;
    const char* code;
  };
  const Case cases[] = {
      {R"({"at": 1, "do": "wheel_slip", "robot": "a", "wheel": "left", "factor": 2})", "E104"},
      {R"({"at": 1, "do": "wheel_slip", "robot": "a", "wheel": "middle", "factor": 0.5})", "E104"},
      {R"({"at": 1, "do": "wheel_slip", "robot": "a", "factor": 0.5})", "E008"},
      {R"({"at": 1, "do": "radio_loss", "robot": "a", "with": "z"})", "E106"},
      {R"({"at": 1, "do": "radio_loss", "robot": "a", "with": "a"})", "E104"},
      {R"({"at": 1, "do": "bumper_stuck", "robot": "a", "segment": 5})", "E104"},
      {R"({"at": 1, "do": "drive_hang", "robot": "a", "factor": 0.5})", "E008"},
      {R"({"at": 1, "do": "wheel_spin", "robot": "a"})", "E105"},
  };
  for (const Case& c : cases) {
    Diagnostics diags;
    auto spec = load_scenario_text(three_robots(std::string("[") + c.event + "]"),
                                   "faults.scenario.json", diags);
    EXPECT_TRUE(diags.contains(c.code)) << c.event << "\n" << format_diagnostics(diags);
  }
}

TEST(DuringExpectation, TheLoaderChecksItsWindow) {
  struct Case {
    const char* during;
    const char* code;
  };
  const Case cases[] = {
      {R"({"after": 1, "max_speed": 0.1})", "E008"},
      {R"({"after": 2, "by": 1, "max_speed": 0.1})", "E104"},
      {R"({"after": 1, "by": 2, "robots": ["z"], "max_speed": 0.1})", "E106"},
      {R"({"after": 1, "by": 2, "max_speeds": 0.1})", "E009"},
  };
  for (const Case& c : cases) {
    Diagnostics diags;
    const std::string text = three_robots("[]");
    load_scenario_text(
        text.substr(0, text.size() - 1) + R"(, "expect": {"during": [)" + c.during + "]}}",
        "during.scenario.json", diags);
    EXPECT_TRUE(diags.contains(c.code)) << c.during << "\n" << format_diagnostics(diags);
  }
  Diagnostics diags;
  const std::string text = three_robots("[]");
  auto spec = load_scenario_text(
      text.substr(0, text.size() - 1) +
          R"(, "expect": {"during": [{"after": 1, "by": 2, "robots": ["b"], "min_travel": 3}]}})",
      "during.scenario.json", diags);
  ASSERT_TRUE(spec) << format_diagnostics(diags);
  ASSERT_EQ(spec->expect.during.size(), 1u);
  EXPECT_EQ(spec->expect.during[0].robots, std::vector<std::string>{"b"});
  EXPECT_EQ(spec->expect.during[0].min_travel, 3.0);
  EXPECT_FALSE(spec->expect.during[0].max_speed);
}

// Robots standing still for the whole run: every "during" bound on them is measured from
// their rows, so a window that wants travel fails and one that wants them still passes.
TEST(DuringExpectation, MeasuresTheRowsOfItsWindow) {
  Diagnostics diags;
  const std::string text = three_robots("[]");
  auto spec = load_scenario_text(text.substr(0, text.size() - 1) + R"(, "expect": {"during": [
      {"after": 0.5, "by": 1.5, "max_speed": 0.01},
      {"after": 0.5, "by": 1.5, "robots": ["a"], "min_travel": 0.1}]}})",
                                 "during.scenario.json", diags);
  ASSERT_TRUE(spec) << format_diagnostics(diags);
  ScenarioRunner runner(*spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  ExpectationSink measure(runner.spec());
  runner.add_sink(measure);
  runner.run();
  runner.finish();
  std::map<std::string, bool> passed;
  for (const auto& r : check_expectations(runner.spec().expect, measure.measures())) {
    passed[r.name] = r.passed;
  }
  EXPECT_TRUE(passed.at("during 0.5-1.5 s max_speed"));
  EXPECT_FALSE(passed.at("during 0.5-1.5 s min_travel of a"));
}

}  // namespace
}  // namespace formica::sim
