// Misuse of the world's and the scenario runner's public API throws, with a message that
// names the function and the robot (issue 9). Each test fails if its guard is removed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "blocks/library.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(WorldGuards, ARobotIndexOutOfRangeThrows) {
  World w;
  RobotDef a;
  a.name = "a";
  w.add_robot(a);
  EXPECT_THAT([&] { (void)w.robot(1); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("World::robot"), HasSubstr("no robot 1"), HasSubstr("has 1"))));
  EXPECT_THAT(
      [&] { (void)w.robot(-1); },
      ThrowsMessage<std::out_of_range>(AllOf(HasSubstr("World::robot"), HasSubstr("no robot -1"))));
  const World& cw = w;
  EXPECT_THAT([&] { (void)cw.robot(2); },
              ThrowsMessage<std::out_of_range>(HasSubstr("World::robot: no robot 2")));
  EXPECT_EQ(w.robot(0).name(), "a");
}

TEST(WorldGuards, EditsOfARobotOutOfRangeThrow) {
  World w;
  EXPECT_THAT([&] { w.kill_robot(0); },
              ThrowsMessage<std::out_of_range>(AllOf(HasSubstr("World::kill_robot"),
                                                     HasSubstr("no robot 0"), HasSubstr("has 0"))));
  EXPECT_THAT([&] { w.set_gps_dropout(3, true); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("World::set_gps_dropout"), HasSubstr("no robot 3"))));
  EXPECT_THAT([&] { w.set_laser_failed(-2, true); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("World::set_laser_failed"), HasSubstr("no robot -2"))));
}

TEST(WorldGuards, ANegativeSearchRadiusThrows) {
  World w;
  RobotDef a;
  a.name = "a";
  w.add_robot(a);
  EXPECT_THAT([&] { (void)w.min_clearance(-1.0); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("World::min_clearance"), HasSubstr("search radius"))));
  EXPECT_THAT([&] { (void)w.min_clearance(NAN); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("World::min_clearance")));
  EXPECT_EQ(w.min_clearance(0.0).size(), 1u);
}

TEST(WorldGuards, MovingAnObstacleToANonFinitePoseThrows) {
  World w;
  ObstacleDef d;
  d.shape = ObstacleShape::Box;
  d.pose = {0, 3, 0};
  ObstacleId id = w.add_obstacle(d);
  EXPECT_THAT(
      [&] {
        w.move_obstacle(id, {NAN, 0, 0});
      },
      ThrowsMessage<std::invalid_argument>(AllOf(
          HasSubstr("World::move_obstacle"), HasSubstr("obstacle 0"), HasSubstr("not finite"))));
  EXPECT_EQ(w.obstacle(id)->pose().z, 3.0) << "the obstacle stays where it was";
}

// --- ScenarioRunner -------------------------------------------------------------------------

ScenarioSpec wander() {
  Diagnostics diags;
  auto spec = load_scenario_file(
      (formica::testing::source_dir() / "diagrams" / "scenarios" / "wander.scenario.json").string(),
      diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  return spec ? *spec : ScenarioSpec{};
}

TEST(RunnerGuards, RunningARunnerThatDidNotBuildThrows) {
  ScenarioSpec spec = wander();
  ASSERT_FALSE(spec.robots.empty());
  spec.robots[0].diagram = "no-such.diagram.json";
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_FALSE(runner.ok());
  EXPECT_THAT([&] { runner.run(); },
              ThrowsMessage<std::logic_error>(AllOf(HasSubstr("ScenarioRunner::run"),
                                                    HasSubstr("'" + spec.name + "'"),
                                                    HasSubstr("did not build"))));
}

TEST(RunnerGuards, RunningBackwardsThrows) {
  ScenarioSpec spec = wander();
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.run(from_seconds(0.2));
  EXPECT_THAT([&] { runner.run(from_seconds(0.1)); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("ScenarioRunner::run"), HasSubstr("before now"))));
  runner.run(from_seconds(0.3));  // and on again
  EXPECT_EQ(runner.world().now(), from_seconds(0.3));
}

TEST(RunnerGuards, RunningToZeroTwiceStartsOnce) {
  // The runner used to start the runtime again when nothing had happened yet.
  ScenarioSpec spec = wander();
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.run(0);
  runner.run(0);
  EXPECT_TRUE(runner.runtime().started());
}

TEST(RunnerGuards, PublishingFromARobotOutOfRangeThrows) {
  ScenarioSpec spec = wander();
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  EXPECT_THAT(
      [&] { runner.publish(99, "pose/x", Value(1.0)); },
      ThrowsMessage<std::out_of_range>(AllOf(HasSubstr("ScenarioRunner::publish"),
                                             HasSubstr("'pose/x'"), HasSubstr("robot 99"))));
}

}  // namespace
}  // namespace formica::sim
