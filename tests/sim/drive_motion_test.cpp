// DriveDistance and RotateDegrees in the ODE world: the drive's own controller (sim/drive.h)
// stops on the goal, other commands cancel it, and in a scenario the blocks
// (actuator.drive_distance, actuator.rotate_degrees) hear the end in a new wave. Also the
// dialogs of a scenario (ui.prompt answered from the operator timeline).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "blocks/library.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"
#include "tests/support/paths.h"

namespace formica::sim {
namespace {

using testing::distance;
using testing::pioneer;

constexpr double kDeg = std::numbers::pi / 180;

// Steps until the robot's motion ends (at most `limit` s), then one more second for the
// robot to come to rest; the motion's end event.
std::optional<WorldEvent> finish_motion(World& w, int robot, double limit = 30) {
  std::optional<WorldEvent> end;
  std::vector<WorldEvent> events;
  while (!end && w.now() < from_seconds(limit)) {
    w.step();
    events.clear();
    w.drain_events(events);
    for (const WorldEvent& e : events) {
      if (e.robot == robot && (e.kind == WorldEventKind::MotionCompleted ||
                               e.kind == WorldEventKind::MotionCancelled)) {
        end = e;
      }
    }
  }
  w.step_until(w.now() + kSecond);
  return end;
}

TEST(DriveMotion, DistanceEndsWithinThreeCentimetresAtAnyPower) {
  for (double power : {0.2, 0.5, 1.0}) {
    World w;
    const int r = w.add_robot(pioneer("a", {0, 0, 0}));
    const MotionStart m = w.robot(r).drive().drive_distance(1.0, power);
    ASSERT_EQ(m.result, DriveResult::Ok);
    auto end = finish_motion(w, r);
    ASSERT_TRUE(end) << "power " << power;
    EXPECT_EQ(end->kind, WorldEventKind::MotionCompleted);
    EXPECT_EQ(end->motion, m.id);
    const Pose p = w.robot(r).pose();
    EXPECT_NEAR(distance(p, {0, 0, 0}), 1.0, 0.03) << "power " << power;
    EXPECT_NEAR(end->amount, 1.0, 0.01) << "odometry, power " << power;
    EXPECT_NEAR(p.heading, 0, 2 * kDeg);
    // Stopped, the drive still enabled: the next command just works.
    EXPECT_EQ(w.robot(r).wheel_powers(), (WheelPair{0, 0}));
    EXPECT_TRUE(w.robot(r).drive().enabled());
    EXPECT_LT(std::hypot(w.robot(r).velocity().x, w.robot(r).velocity().z), 0.01);
  }
}

TEST(DriveMotion, NegativeDistanceDrivesBackwards) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  w.robot(r).drive().drive_distance(-0.6, 0.5);
  auto end = finish_motion(w, r);
  ASSERT_TRUE(end);
  EXPECT_NEAR(w.robot(r).pose().z, -0.6, 0.03);
  EXPECT_NEAR(end->amount, -0.6, 0.01);
}

TEST(DriveMotion, RotationEndsWithinThreeDegreesPositiveToTheLeft) {
  for (double degrees : {90.0, -90.0, 180.0}) {
    World w;
    const int r = w.add_robot(pioneer("a", {0, 0, 0}));
    w.robot(r).drive().rotate_degrees(degrees, 0.5);
    auto end = finish_motion(w, r);
    ASSERT_TRUE(end) << degrees;
    EXPECT_EQ(end->kind, WorldEventKind::MotionCompleted);
    const Pose p = w.robot(r).pose();
    // Heading grows to the left (counter-clockwise seen from above, as in MRDS).
    EXPECT_NEAR(std::remainder(p.heading - degrees * kDeg, 2 * std::numbers::pi), 0, 3 * kDeg)
        << degrees << " deg turned to " << p.heading / kDeg;
    EXPECT_NEAR(end->amount, degrees, 1.0);
    EXPECT_LT(distance(p, {0, 0, 0}), 0.03) << "in place";
  }
}

TEST(DriveMotion, AnotherCommandCancelsItWithTheDistanceSoFar) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  Drive& drive = w.robot(r).drive();
  const MotionStart m = drive.drive_distance(5.0, 0.5);
  w.step_until(2 * kSecond);
  std::vector<WorldEvent> events;
  w.drain_events(events);
  const double so_far = w.robot(r).pose().z;
  drive.set_power(0, 0);
  events.clear();
  w.drain_events(events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, WorldEventKind::MotionCancelled);
  EXPECT_EQ(events[0].motion, m.id);
  EXPECT_NEAR(events[0].amount, so_far, 0.02);
  EXPECT_FALSE(drive.motion());
  // A new motion cancels one under way; stop and disabling do too.
  const MotionStart first = drive.rotate_degrees(90, 0.5);
  const MotionStart second = drive.drive_distance(1, 0.5);
  drive.stop();
  events.clear();
  w.drain_events(events);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].motion, first.id);
  EXPECT_EQ(events[1].motion, second.id);
  EXPECT_EQ(events[1].kind, WorldEventKind::MotionCancelled);
}

TEST(DriveMotion, RefusedLikeSetPower) {
  World w;
  const int r = w.add_robot(pioneer("a", {0, 0, 0}));
  Drive& drive = w.robot(r).drive();
  EXPECT_EQ(drive.drive_distance(1, 0).result, DriveResult::OutOfRange);
  EXPECT_EQ(drive.rotate_degrees(90, 1.5).result, DriveResult::OutOfRange);
  EXPECT_EQ(drive.drive_distance(NAN, 0.5).result, DriveResult::NotFinite);
  drive.stop();
  EXPECT_EQ(drive.drive_distance(1, 0.5).result, DriveResult::Disabled);
  EXPECT_FALSE(drive.motion());
  EXPECT_EQ(testing::events_of(w, WorldEventKind::DriveFault).size(), 4u);
}

// ---------------------------------------------------------------------------------------
// In a scenario, through the blocks.

std::string vpl_scenario(const char* name) {
  return (formica::testing::data_dir() / "vpl" / name).string();
}

struct ScenarioRun {
  MemorySink sink;
  Pose end;
};

ScenarioRun run_scenario(const char* name) {
  ScenarioRun run;
  Diagnostics diags;
  auto spec = load_scenario_file(vpl_scenario(name), diags);
  EXPECT_TRUE(spec) << format_diagnostics(diags);
  if (!spec) return run;
  ScenarioRunner runner(*spec, standard_library(), diags);
  EXPECT_TRUE(runner.ok()) << format_diagnostics(diags);
  if (!runner.ok()) return run;
  runner.add_sink(run.sink);
  runner.run();
  runner.finish();
  run.end = runner.world().robot(0).pose();
  return run;
}

std::vector<nlohmann::ordered_json> events_of_kind(const MemorySink& sink, const char* kind) {
  std::vector<nlohmann::ordered_json> out;
  for (const auto& e : sink.events) {
    if (e.kind() == kind) out.push_back(e.json);
  }
  return out;
}

TEST(DriveMotionScenario, ASquareOfFourLegsCloses) {
  ScenarioRun run = run_scenario("square.scenario.json");
  auto said = events_of_kind(run.sink, "diagram");
  ASSERT_EQ(said.size(), 1u) << "the last turn's completion reaches the end of the chain";
  EXPECT_EQ(said[0]["message"], "square closed");
  EXPECT_LT(distance(run.end, {0, 0, 0}), 0.15) << run.end.x << ", " << run.end.z;
  EXPECT_NEAR(std::remainder(run.end.heading, 2 * std::numbers::pi), 0, 3 * kDeg);
  // The corners: each leg took the robot about 1 m from the last corner.
  double farthest = 0;
  for (const auto& row : run.sink.rows) farthest = std::max(farthest, distance(row.pose, {}));
  EXPECT_NEAR(farthest, std::sqrt(2.0), 0.1);
}

TEST(DriveMotionScenario, SetPowerCancelsAPendingDrive) {
  ScenarioRun run = run_scenario("cancel.scenario.json");
  auto said = events_of_kind(run.sink, "diagram");
  ASSERT_EQ(said.size(), 1u);
  const std::string message = said[0]["message"];
  ASSERT_EQ(message.rfind("cancelled after ", 0), 0u) << message;
  const double reported = std::stod(message.substr(16));
  EXPECT_NEAR(said[0]["t"].get<double>(), 1.0, 0.011) << "the wave after the cancel";
  // About a second's drive at 0.6 m/s less the start's ramp, and the robot stopped there.
  EXPECT_GT(reported, 0.4);
  EXPECT_LT(reported, 0.7);
  EXPECT_NEAR(run.end.z, reported, 0.1);
}

TEST(DialogScenario, APromptTakesTheTimelinesAnswer) {
  ScenarioRun run = run_scenario("prompt.scenario.json");
  auto dialogs = events_of_kind(run.sink, "dialog");
  ASSERT_EQ(dialogs.size(), 3u) << run.sink.events_jsonl();
  EXPECT_EQ(dialogs[0]["dialog"], "prompt");
  EXPECT_EQ(dialogs[0]["message"], "How many?");
  EXPECT_EQ(dialogs[0]["robot"], "r1");
  EXPECT_EQ(dialogs[0]["t"], 0.0);
  EXPECT_EQ(dialogs[1]["dialog"], "answer");
  EXPECT_EQ(dialogs[1]["message"], "3");
  EXPECT_EQ(dialogs[1]["t"], 2.0);  // the answer's time in the timeline
  EXPECT_EQ(dialogs[2]["dialog"], "alert");
  EXPECT_EQ(dialogs[2]["message"], "3");
  auto speech = events_of_kind(run.sink, "speech");
  ASSERT_EQ(speech.size(), 1u);
  EXPECT_EQ(speech[0]["message"], "3");
  EXPECT_EQ(speech[0]["t"], 2.0);
}

}  // namespace
}  // namespace formica::sim
