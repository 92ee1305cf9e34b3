// Live tuning (docs/runs.md, "Editing a running diagram"): a robot's diagram edited while
// the scenario runs, from the next physics step, the world going on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "blocks/library.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

using json = nlohmann::ordered_json;

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ScenarioSpec paper() {
  Diagnostics diags;
  auto spec = load_scenario_file(
      (testing::source_dir() / "diagrams" / "scenarios" / "paper.scenario.json").string(), diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  return *spec;
}

struct PaperRun {
  ScenarioSpec spec = paper();
  Diagnostics diags;
  ScenarioRunner runner{spec, standard_library(), diags};
  MemorySink sink;
  PaperRun() { runner.add_sink(sink); }

  // The robot's mean speed over [from, to] s, from its trajectory rows.
  double speed(int robot, double from, double to) const {
    const TrajectoryRow* a = nullptr;
    const TrajectoryRow* b = nullptr;
    for (const auto& row : sink.rows) {
      if (row.robot != robot) continue;
      if (!a && to_seconds(row.t) >= from - 1e-9) a = &row;
      if (to_seconds(row.t) <= to + 1e-9) b = &row;
    }
    if (!a || !b || b->t <= a->t) return NAN;
    return std::hypot(b->pose.x - a->pose.x, b->pose.z - a->pose.z) / to_seconds(b->t - a->t);
  }
  const Schedule* schedule(int robot) {
    return runner.runtime().instance(*runner.robot_instance(robot)).schedule;
  }
};

// The leader's diagram with a block halving the stick's forward axis before the leader's pace
// (its speed for its formation, then the speed limit).
std::string leader_with_half_speed(const std::string& file,
                                   const std::string& into = "pace.forward") {
  json d = json::parse(read_text(file));
  d["blocks"].push_back(
      {{"id", "slow"}, {"type", "flow.calculate"}, {"params", {{"expression", "value * 0.5"}}}});
  json wires = json::array();
  for (auto& w : d["wires"]) {
    if (w["from"] == "stick.forward" && w["to"] == "pace.forward") {
      wires.push_back({{"from", "stick.forward"}, {"to", "slow.in"}});
      wires.push_back({{"from", "slow.out"}, {"to", into}});
    } else {
      wires.push_back(w);
    }
  }
  d["wires"] = wires;
  return d.dump(2);
}

TEST(LiveEdit, TheLeadersSpeedParamChangesItsSpeedFromTheEditOnAndOnlyItsSchedule) {
  PaperRun run;
  ASSERT_TRUE(run.runner.ok()) << format_diagnostics(run.diags);
  const int leader = run.runner.find_robot("leader");
  run.runner.run(5 * kSecond);
  const Schedule* before = run.schedule(leader);
  const std::vector<const Schedule*> followers = {run.schedule(1), run.schedule(2),
                                                  run.schedule(3)};
  const Time at = run.runner.edit_param(leader, "speed", Value(0.3));
  EXPECT_EQ(at, 5 * kSecond + run.runner.world().step_length());
  ASSERT_TRUE(run.runner.last_edit() && run.runner.last_edit()->applied);
  run.runner.run(10 * kSecond);
  const double was = run.speed(leader, 3, 5);
  const double now = run.speed(leader, 7, 10);
  EXPECT_NEAR(was, 0.5, 0.05);  // the timeline's forward 0.5 under the 1 m/s limit
  EXPECT_NEAR(now, 0.3, 0.03);  // the new limit
  EXPECT_NE(run.schedule(leader), before);
  // The followers' schedules are untouched (those of robots with the same diagram and
  // parameters stay shared: ReplaceSchedule.OtherInstancesKeepTheirSharedSchedule).
  EXPECT_EQ(run.schedule(1), followers[0]);
  EXPECT_EQ(run.schedule(2), followers[1]);
  EXPECT_EQ(run.schedule(3), followers[2]);
  // Recorded as an input, and told as an event.
  ASSERT_EQ(run.sink.inputs.size(), 1u);
  EXPECT_EQ(run.sink.inputs[0].t, at);
  EXPECT_EQ(run.sink.inputs[0].json["kind"], "param");
  EXPECT_EQ(run.sink.inputs[0].json["name"], "speed");
  EXPECT_EQ(run.sink.inputs[0].json["value"], 0.3);
  bool told = false;
  for (const auto& e : run.sink.events) told = told || e.kind() == "edit";
  EXPECT_TRUE(told);
}

TEST(LiveEdit, AStructuralEditAddsABlockAndAWireAndTheWorldGoesOn) {
  PaperRun run;
  const int leader = run.runner.find_robot("leader");
  run.runner.run(5 * kSecond);
  const Pose pose = run.runner.world().robot(leader).pose();
  const std::string file = run.spec.robots[size_t(leader)].diagram;
  run.runner.edit_diagram(leader, file, leader_with_half_speed(file));
  const EditReport* report = run.runner.last_edit();
  ASSERT_TRUE(report && report->applied);
  const ScheduleReplacement& kept = report->replacement;
  EXPECT_EQ(kept.added, std::vector<std::string>{"slow"});
  EXPECT_TRUE(kept.dropped.empty());
  for (const char* block : {"tick", "known", "switch"}) {
    EXPECT_NE(std::find(kept.kept.begin(), kept.kept.end(), block), kept.kept.end()) << block;
  }
  run.runner.run(10 * kSecond);
  // The leader went on from where it was, at half the stick's speed.
  bool continuous = false;
  for (const auto& row : run.sink.rows) {
    if (row.robot == leader && row.t == 5 * kSecond + 100 * kMillisecond) {
      continuous = std::hypot(row.pose.x - pose.x, row.pose.z - pose.z) < 0.1;
    }
  }
  EXPECT_TRUE(continuous);
  EXPECT_NEAR(run.speed(leader, 7, 10), 0.25, 0.03);
  EXPECT_EQ(run.runner.world().now(), 10 * kSecond);
}

TEST(LiveEdit, ABrokenEditIsRefusedWithItsDiagnosticsAndTheRunIsUnchanged) {
  PaperRun reference;
  reference.runner.run(7 * kSecond);
  reference.runner.finish();
  PaperRun run;
  const int leader = run.runner.find_robot("leader");
  run.runner.run(5 * kSecond);
  const Schedule* before = run.schedule(leader);
  const std::string file = run.spec.robots[size_t(leader)].diagram;
  struct Case {
    std::function<void()> edit;
    const char* code;
  };
  const Case cases[] = {
      {[&] { run.runner.edit_diagram(leader, file, leader_with_half_speed(file, "speed.nope")); },
       "E021"},
      {[&] { run.runner.edit_block_param(leader, "speed", "vmax", Value(-1.0)); }, "E032"},
      {[&] { run.runner.edit_param(leader, "sped", Value(0.3)); }, "E030"},
      {[&] { run.runner.edit_block_param(leader, "nothing", "vmax", Value(0.3)); }, "E030"},
  };
  for (const Case& c : cases) {
    try {
      c.edit();
      ADD_FAILURE() << c.code << ": the edit was accepted";
    } catch (const EditRefused& e) {
      bool found = false;
      for (const auto& d : e.diagnostics().items()) found = found || d.code == c.code;
      EXPECT_TRUE(found) << c.code << ": " << format_diagnostics(e.diagnostics());
    }
  }
  EXPECT_EQ(run.schedule(leader), before);
  EXPECT_TRUE(run.sink.inputs.empty());
  // A refused edit is not remembered: the next one builds on the diagram as it was.
  run.runner.edit_block_param(leader, "speed", "vmax", Value(1.0));
  run.runner.run(7 * kSecond);
  run.runner.finish();
  EXPECT_EQ(run.runner.summary()["trajectory_hash"], reference.runner.summary()["trajectory_hash"]);
  EXPECT_EQ(run.runner.summary()["world_hash"], reference.runner.summary()["world_hash"]);
}

TEST(LiveEdit, AnEditGivenMidStepWaitsForTheNextStep) {
  PaperRun run;
  const int leader = run.runner.find_robot("leader");
  run.runner.run(2 * kSecond);
  auto wave = run.runner.step_wave();
  ASSERT_TRUE(wave && run.runner.mid_step());
  const Time at = run.runner.edit_param(leader, "speed", Value(0.3));
  EXPECT_FALSE(run.runner.last_edit()->applied);
  EXPECT_EQ(at, run.runner.world().now() + run.runner.world().step_length());
  run.runner.run(at);
  EXPECT_TRUE(run.runner.last_edit()->applied);
  ASSERT_EQ(run.sink.inputs.size(), 1u);
  EXPECT_EQ(run.sink.inputs[0].t, at);
}

TEST(LiveEdit, RobotsUsingAFileAreThoseWhoseDiagramReadsIt) {
  PaperRun run;
  const auto& robots = run.spec.robots;
  EXPECT_EQ(run.runner.robots_using(robots[1].diagram), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(run.runner.robots_using(robots[0].diagram), (std::vector<int>{0}));
  const std::string part =
      (testing::source_dir() / "diagrams" / "parts" / "own_pose.diagram.json").string();
  EXPECT_EQ(run.runner.robots_using(part).size(), 4u);
}

}  // namespace
}  // namespace formica::sim
