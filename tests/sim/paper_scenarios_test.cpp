// The reference paper's formation, rebuilt as diagram files (diagrams/leader.diagram.json,
// diagrams/follower.diagram.json, diagrams/parts/), run in its scenarios
// (diagrams/scenarios/*.scenario.json). Every scenario with an "expect" section runs to its
// end and must meet what it declares; the paper's own scenario and the ones that go beyond
// it (a failed robot, noisy GPS, a bumper stop) get checks of their story as well.
// docs/paper.md gives the figures and why the bounds are what they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "blocks/formation_math.h"
#include "blocks/library.h"
#include "sim/expectations.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

fs::path scenario_dir() {
  return formica::testing::source_dir() / "diagrams" / "scenarios";
}

// One finished run, kept so that each scenario runs once however many tests read it.
struct Run {
  ScenarioSpec spec;
  json summary;
  std::vector<RunEvent> events;
  std::vector<TrajectoryRow> rows;
  RunMeasures measures;  // what check_expectations() reads
  std::string diagnostics;
  bool ok = false;

  int robot(const std::string& name) const {
    for (size_t i = 0; i < spec.robots.size(); ++i) {
      if (spec.robots[i].def.name == name) return static_cast<int>(i);
    }
    return -1;
  }
  std::vector<const TrajectoryRow*> rows_of(int robot) const {
    std::vector<const TrajectoryRow*> out;
    for (const auto& r : rows) {
      if (r.robot == robot) out.push_back(&r);
    }
    return out;
  }
  std::vector<const RunEvent*> events_of(const std::string& kind) const {
    std::vector<const RunEvent*> out;
    for (const auto& e : events) {
      if (e.json.value("kind", "") == kind) out.push_back(&e);
    }
    return out;
  }
  // The formations the operator's robot (the leader) announced, in order.
  std::vector<std::string> leader_formations() const {
    std::vector<std::string> out;
    for (const auto* e : events_of("formation")) {
      if (e->json.value("robot", "") == spec.operator_robot) out.push_back(e->json["formation"]);
    }
    return out;
  }
  std::vector<double> leader_switch_times() const {
    std::vector<double> out;
    for (const auto* e : events_of("formation")) {
      if (e->json.value("robot", "") == spec.operator_robot) out.push_back(to_seconds(e->t));
    }
    return out;
  }
  // Diagram messages ("event" outputs) of one robot containing `text`.
  std::vector<double> messages(const std::string& robot, const std::string& text) const {
    std::vector<double> out;
    for (const auto* e : events_of("diagram")) {
      if (e->json.value("robot", "") == robot &&
          e->json.value("message", "").find(text) != std::string::npos) {
        out.push_back(to_seconds(e->t));
      }
    }
    return out;
  }
  double kill_time(int robot) const {
    for (const auto* e : events_of("robot_killed")) {
      if (e->json.value("robot", "") == spec.robots[static_cast<size_t>(robot)].def.name) {
        return to_seconds(e->t);
      }
    }
    return INFINITY;
  }
  double param(int robot, const std::string& name, double fallback) const {
    const auto& p = spec.robots[static_cast<size_t>(robot)].params;
    auto it = p.find(name);
    return it == p.end() ? fallback : it->second.as_number();
  }
};

std::shared_ptr<const Run> run_scenario(const std::string& file) {
  static std::map<std::string, std::shared_ptr<const Run>> cache;
  auto& cached = cache[file];
  if (cached) return cached;
  auto run = std::make_shared<Run>();
  Diagnostics diags;
  auto spec = load_scenario_file((scenario_dir() / file).string(), diags);
  if (spec && !diags.has_errors()) {
    run->spec = *spec;
    ScenarioRunner runner(*spec, standard_library(), diags);
    MemorySink memory;
    ExpectationSink measure(run->spec);
    runner.add_sink(memory);
    runner.add_sink(measure);
    if (runner.ok()) {
      runner.run();
      runner.finish();
      run->summary = memory.final_summary->to_json();
      run->events = std::move(memory.events);
      run->rows = std::move(memory.rows);
      run->measures = measure.measures();
      run->ok = true;
    }
  }
  run->diagnostics = format_diagnostics(diags);
  cached = run;
  return cached;
}

// A formation error's RMS and max over its samples.
struct ErrorStats {
  double rms = 0;
  double max = 0;
  size_t samples = 0;
};

// The true formation error while the square is held: each follower's true position against
// the place eq. 6 gives from its master's true position and the leader's true heading. With
// noisy GPS the robots' own `formation_error` outputs measure what they believe, not this.
ErrorStats true_square_error(const Run& run) {
  int leader = run.robot(run.spec.operator_robot);
  std::map<int, int> robot_of_slot;
  for (size_t i = 0; i < run.spec.robots.size(); ++i) {
    int slot = static_cast<int>(i) == leader
                   ? 0
                   : static_cast<int>(run.param(static_cast<int>(i), "slot", -1));
    if (slot >= 0) robot_of_slot[slot] = static_cast<int>(i);
  }
  std::map<Time, std::map<int, const TrajectoryRow*>> at;
  for (const auto& r : run.rows) at[r.t][r.robot] = &r;
  ErrorStats s;
  double sum = 0;
  for (const auto& [t, rows] : at) {
    if (to_seconds(t) < run.spec.expect.steady_after) continue;
    double alpha = rows.at(leader)->pose.heading;
    for (const auto& [slot, robot] : robot_of_slot) {
      if (slot == 0 || rows.at(robot)->formation != "square") continue;
      formation::Layout layout{run.param(robot, "L", 1.2), run.param(robot, "L_line", 1.2),
                               run.param(robot, "gap", 1.2)};
      auto rel = formation::slot_relation(formation::Shape::Square, slot, layout);
      const Pose& m = rows.at(robot_of_slot.at(rel.master))->pose;
      auto target = formation::target_eq6({m.x, m.z}, alpha, rel.distance, rel.theta);
      const Pose& p = rows.at(robot)->pose;
      double e = std::hypot(p.x - target.x, p.z - target.z);
      sum += e * e;
      s.max = std::max(s.max, e);
      ++s.samples;
    }
  }
  if (s.samples) s.rms = std::sqrt(sum / double(s.samples));
  return s;
}

std::vector<std::string> scenarios_with_expectations() {
  std::vector<std::string> out;
  for (const auto& f : formica::testing::files_in(scenario_dir(), ".scenario.json")) {
    Diagnostics diags;
    auto spec = load_scenario_file(f.string(), diags);
    if (spec && spec->expect.declared) {
      out.push_back(f.filename().string());
    }
  }
  return out;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param.substr(0, info.param.find(".scenario.json"));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

// Every scenario that declares expectations meets them ----------------------------------

class PaperScenarioExpect : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperScenarioExpect, MeetsItsExpectations) {
  auto run = run_scenario(GetParam());
  ASSERT_TRUE(run->ok) << run->diagnostics;
  const Expectations& ex = run->spec.expect;
  EXPECT_DOUBLE_EQ(run->summary["duration"].get<double>(), to_seconds(run->spec.duration));
  // The one check of "expect", the one `formica test` prints (sim/expectations.h).
  auto results = check_expectations(ex, run->measures);
  ASSERT_FALSE(results.empty());
  for (const ExpectationResult& r : results) {
    if (r.skipped) continue;  // filter_improves, below
    EXPECT_TRUE(r.passed) << r.text() << " (" << r.message << ")";
  }
  // The error bounds rest on enough steady-state samples to mean something.
  if (ex.max_formation_error || ex.max_formation_rms) {
    size_t samples = 0;
    for (const auto& p : run->measures.summary->per_robot) samples += p.samples;
    EXPECT_GT(samples, 100u);
  }
  if (ex.filter_improves) {
    // This run filters its GPS; the named scenario is the same run on raw fixes.
    auto raw = run_scenario(*ex.filter_improves);
    ASSERT_TRUE(raw->ok) << raw->diagnostics;
    ErrorStats filtered = true_square_error(*run);
    ErrorStats unfiltered = true_square_error(*raw);
    ASSERT_GT(filtered.samples, 100u);
    EXPECT_LT(filtered.rms, 0.6 * unfiltered.rms) << "true formation error RMS, Kalman vs raw";
    EXPECT_LT(filtered.max, unfiltered.max);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScenarioFiles, PaperScenarioExpect,
                         ::testing::ValuesIn(scenarios_with_expectations()), test_name);

TEST(PaperScenario, EveryScenarioDeclaresExpectations) {
  std::set<std::string> have;
  for (const auto& f : scenarios_with_expectations()) have.insert(f);
  for (const char* f :
       {"paper.scenario.json", "method1.scenario.json", "circle.scenario.json",
        "failure.scenario.json", "noisy-gps.scenario.json", "noisy-gps-kalman.scenario.json",
        "bumper.scenario.json",
        // the world's faults (docs/world.md, "Faults")
        "gps-dropout.scenario.json", "radio-loss.scenario.json", "laser-failure.scenario.json",
        "bumper-stuck.scenario.json", "wheel-slip.scenario.json", "drive-hang.scenario.json",
        // the paper's follower as printed (diagrams/paper-literal/) beside the robust ones
        "literal-vs-robust.scenario.json"}) {
    EXPECT_TRUE(have.count(f)) << f;
  }
}

// Expectations on events name kinds and fields from run_event_kinds(): every line a run
// logs must be in that table, or an "events_seen" could never match it.
TEST(PaperScenario, EveryEventARunLogsIsInTheTable) {
  std::set<std::string> kinds;
  for (const char* file :
       {"paper.scenario.json", "bumper.scenario.json", "failure.scenario.json"}) {
    auto run = run_scenario(file);
    ASSERT_TRUE(run->ok) << run->diagnostics;
    for (const RunEvent& e : run->events) {
      const RunEventKind* kind = find_run_event_kind(e.kind());
      ASSERT_NE(kind, nullptr) << file << ": " << e.json.dump();
      kinds.insert(kind->kind);
      for (const auto& [key, value] : e.json.items()) {
        if (key == "t" || key == "kind") continue;
        EXPECT_NE(std::find_if(kind->fields.begin(), kind->fields.end(),
                               [&](const char* f) { return key == f; }),
                  kind->fields.end())
            << file << ": field '" << key << "' of " << e.json.dump();
      }
    }
  }
  for (const char* k :
       {"world", "formation", "diagram", "bumper_pressed", "collision", "robot_killed"}) {
    EXPECT_TRUE(kinds.count(k)) << k << " never logged by these runs";
  }
}

// The paper's scenario: square -> line in three steps before the passage, and back -------

TEST(PaperScenario, SwitchesToTheLineInThreeStepsBeforeThePassage) {
  auto run = run_scenario("paper.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  int leader = run->robot("leader");
  auto recognised = run->messages("leader", "formation step: recognised");
  auto drop_back = run->messages("leader", "formation step: drop_back");
  auto line = run->messages("leader", "formation step: line");
  // The obstacle is recognised once; the operator's buttons later switch without it.
  ASSERT_EQ(recognised.size(), 1u);
  ASSERT_GE(drop_back.size(), 1u);
  ASSERT_GE(line.size(), 1u);
  EXPECT_LT(recognised[0], drop_back[0]);
  EXPECT_LT(drop_back[0], line[0]);
  // Step 2: the robot behind the leader (slot 2, "purple") really drops back.
  auto purple = run->rows_of(run->robot("f2"));
  auto lrows = run->rows_of(leader);
  ASSERT_EQ(purple.size(), lrows.size());
  double gap_before = 0, gap_after = 0;
  for (size_t i = 0; i < purple.size(); ++i) {
    double t = to_seconds(purple[i]->t);
    const Pose& lp = lrows[i]->pose;
    double gap = std::hypot(lp.x - purple[i]->pose.x, lp.z - purple[i]->pose.z);
    if (std::abs(t - drop_back[0]) < 0.05) gap_before = gap;
    if (std::abs(t - line[0]) < 0.05) gap_after = gap;
  }
  EXPECT_GT(gap_after, gap_before + 0.6) << "the purple robot opens a gap before the line forms";
  // Every robot is in the line (on the leader's track, x = 0) before it reaches the
  // obstacles' near face, and through the passage without touching.
  double near_face = 12.0 - 0.5;
  for (const char* name : {"leader", "f1", "f2", "f3"}) {
    bool checked = false;
    for (const auto* r : run->rows_of(run->robot(name))) {
      if (r->pose.z > near_face - 0.6 && r->pose.z < near_face + 1.6) {
        EXPECT_LT(std::abs(r->pose.x), 0.25) << name << " at t = " << to_seconds(r->t);
        checked = true;
      }
    }
    EXPECT_TRUE(checked) << name << " never reached the passage";
  }
  EXPECT_EQ(run->summary["collisions"].get<int>(), 0);
}

TEST(PaperScenario, RestoresTheSquareBehindThePassage) {
  auto run = run_scenario("paper.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  auto formations = run->leader_formations();
  ASSERT_FALSE(formations.empty());
  EXPECT_EQ(formations.back(), "square");
  // Every follower heard the same sequence from the leader.
  for (const char* name : {"f1", "f2", "f3"}) {
    std::vector<std::string> seen;
    for (const auto* e : run->events_of("formation")) {
      if (e->json.value("robot", "") == name) seen.push_back(e->json["formation"]);
    }
    EXPECT_EQ(seen, formations) << name;
  }
  // At the end the robots stand in the square again: f1 beside the leader, f2 behind it.
  const auto& end = run->rows;
  auto last = [&](const char* name) {
    const TrajectoryRow* out = nullptr;
    for (const auto& r : end) {
      if (r.robot == run->robot(name)) out = &r;
    }
    return out->pose;
  };
  Pose l = last("leader"), f1 = last("f1"), f2 = last("f2"), f3 = last("f3");
  EXPECT_NEAR(f1.x - l.x, 1.2, 0.1);
  EXPECT_NEAR(f1.z - l.z, 0.0, 0.1);
  EXPECT_NEAR(f2.x - l.x, 0.0, 0.1);
  EXPECT_NEAR(f2.z - l.z, -1.2, 0.1);
  EXPECT_NEAR(f3.x - l.x, 1.2, 0.1);
  EXPECT_NEAR(f3.z - l.z, -1.2, 0.1);
}

TEST(PaperScenario, OperatorButtonsSwitchTheFormationToo) {
  auto run = run_scenario("paper.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  // The operator presses "line" at 42 s and "square" at 52 s (paper.scenario.json): no
  // recognition step (that is for obstacles), but the robot behind the leader still drops
  // back before the line forms.
  std::vector<std::pair<double, std::string>> after;
  for (const auto* e : run->events_of("formation")) {
    double t = to_seconds(e->t);
    if (e->json.value("robot", "") == "leader" && t >= 42.0)
      after.emplace_back(t, e->json["formation"]);
  }
  ASSERT_EQ(after.size(), 3u);
  EXPECT_NEAR(after[0].first, 42.0, 0.15);
  EXPECT_EQ(after[0].second, "opening");
  EXPECT_EQ(after[1].second, "line");
  EXPECT_NEAR(after[2].first, 52.0, 0.15);
  EXPECT_EQ(after[2].second, "square");
  EXPECT_TRUE(run->messages("leader", "formation step: recognised").size() == 1u);
}

TEST(PaperScenario, RunsFasterThanRealTime) {
  auto run = run_scenario("paper.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  // Where MRDS had "a very long response time" with four robots.
  EXPECT_GT(run->summary["real_time_factor"].get<double>(), 5.0);
}

// Circular motion: arcs, no spiral --------------------------------------------------------

TEST(PaperScenario, CircleKeepsEveryFollowerOnItsArc) {
  auto run = run_scenario("circle.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  // The leader really drove a circle of about 4 m radius: its heading turned a full turn.
  double turned = 0;
  auto leader = run->rows_of(run->robot("leader"));
  for (size_t i = 1; i < leader.size(); ++i) {
    double d = leader[i]->pose.heading - leader[i - 1]->pose.heading;
    turned += std::remainder(d, 2 * M_PI);
  }
  EXPECT_NEAR(std::abs(turned), 2 * M_PI, 0.3);
  // No spiral: while circling, each follower's error stays bounded and does not grow.
  for (const char* name : {"f1", "f2", "f3"}) {
    double first_half = 0, second_half = 0;
    for (const auto* r : run->rows_of(run->robot(name))) {
      double t = to_seconds(r->t);
      if (t > 15 && t < 30) first_half = std::max(first_half, r->formation_error);
      if (t > 40 && t < 54) second_half = std::max(second_half, r->formation_error);
    }
    EXPECT_LT(first_half, 0.2) << name;
    EXPECT_LT(second_half, first_half + 0.03) << name << ": the error grows round the circle";
  }
}

// A failed robot: its follower re-attaches to its master ----------------------------------

TEST(PaperScenario, FailureReattachesToTheDeadRobotsMaster) {
  auto run = run_scenario("failure.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  int dead = run->robot("f2");
  double killed = run->kill_time(dead);
  ASSERT_NEAR(killed, 12.0, 0.01);
  auto noticed = run->messages("f3", "master 2 silent");
  ASSERT_EQ(noticed.size(), 1u);
  EXPECT_GT(noticed[0], killed);
  EXPECT_LT(noticed[0], killed + 1.0);
  // Nobody else thought a master failed.
  EXPECT_TRUE(run->messages("f1", "silent").empty());
  // The dead robot stays where it died; slot 3 keeps its place beside where slot 2 would
  // be (1.2 m left and 1.2 m behind the leader), through the turn, far from the wreck.
  int leader = run->robot("leader");
  auto lrows = run->rows_of(leader);
  auto f3 = run->rows_of(run->robot("f3"));
  auto wreck = run->rows_of(dead).back()->pose;
  for (size_t i = 0; i < f3.size(); ++i) {
    double t = to_seconds(f3[i]->t);
    if (t < killed + 6) continue;
    EXPECT_LT(f3[i]->formation_error, 0.2) << "t = " << t;
    const Pose& l = lrows[i]->pose;
    EXPECT_NEAR(std::hypot(f3[i]->pose.x - l.x, f3[i]->pose.z - l.z), 1.2 * std::sqrt(2.0), 0.25)
        << "t = " << t;
    EXPECT_GT(std::hypot(f3[i]->pose.x - wreck.x, f3[i]->pose.z - wreck.z), 1.0);
  }
  EXPECT_EQ(run->summary["collisions"].get<int>(), 0);
}

// Bumper: stop, wait, go on ----------------------------------------------------------------

TEST(PaperScenario, BumperStopsWaitsAndGoesOnWhenTheCrateIsMoved) {
  auto run = run_scenario("bumper.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  auto collisions = run->events_of("collision");
  ASSERT_EQ(collisions.size(), 1u);
  EXPECT_EQ(collisions[0]->json["robot"], "f1");
  EXPECT_EQ(collisions[0]->json["with"], "crate") << "robots never touch one another";
  auto stopped = run->messages("f1", "stopped by the bumper");
  auto going = run->messages("f1", "path clear, going on");
  ASSERT_EQ(stopped.size(), 1u);
  ASSERT_EQ(going.size(), 1u);
  double moved = 20.0;
  EXPECT_LT(stopped[0], moved);
  EXPECT_GT(going[0], moved);
  // While it waits it stands still.
  auto f1 = run->rows_of(run->robot("f1"));
  const Pose* at_stop = nullptr;
  for (const auto* r : f1) {
    double t = to_seconds(r->t);
    if (t > stopped[0] + 0.5 && !at_stop) at_stop = &r->pose;
    if (at_stop && t > stopped[0] + 0.5 && t < moved) {
      EXPECT_NEAR(r->pose.z, at_stop->z, 0.02) << "t = " << t;
    }
  }
  // The robot behind it (slot 3, which follows slot 2) stops short by laser and, since the
  // stop lasts, turns away and goes round it (parts/way_out, issue 15), touching nobody.
  const auto f3_stops = run->messages("f3", "something close ahead");
  const auto f3_ways = run->messages("f3", "way out: blocked, turning away");
  ASSERT_GE(f3_stops.size(), 1u);
  ASSERT_GE(f3_ways.size(), 1u);
  EXPECT_LT(f3_stops[0], moved);
  EXPECT_GT(f3_ways[0], f3_stops[0] + 0.9) << "slot 3's patience is 1 s";
  // And it catches up: back in its place well before the end.
  EXPECT_LT(f1.back()->formation_error, 0.05);
}

// Noisy GPS: the Kalman filter improves the formation --------------------------------------

TEST(PaperScenario, NoisyGpsKalmanFilterHalvesTheTrueError) {
  auto raw = run_scenario("noisy-gps.scenario.json");
  auto filtered = run_scenario("noisy-gps-kalman.scenario.json");
  ASSERT_TRUE(raw->ok) << raw->diagnostics;
  ASSERT_TRUE(filtered->ok) << filtered->diagnostics;
  ErrorStats r = true_square_error(*raw);
  ErrorStats k = true_square_error(*filtered);
  EXPECT_LT(k.rms, 0.5 * r.rms) << "raw " << r.rms << " m, Kalman " << k.rms << " m";
  EXPECT_EQ(filtered->summary["collisions"].get<int>(), 0);
}

// Avoidance method 1: the square passes the pillar ------------------------------------------

TEST(PaperScenario, Method1KeepsTheSquareClearOfThePillar) {
  auto run = run_scenario("method1.scenario.json");
  ASSERT_TRUE(run->ok) << run->diagnostics;
  EXPECT_EQ(run->leader_formations(), std::vector<std::string>{"square"});
  EXPECT_EQ(run->summary["collisions"].get<int>(), 0);
  EXPECT_GE(run->summary["min_clearance"]["robot_obstacle"].get<double>(), 0.3);
  // Every robot got past the pillar (z = 10).
  for (const char* name : {"leader", "f1", "f2", "f3"}) {
    EXPECT_GT(run->rows_of(run->robot(name)).back()->pose.z, 14.0) << name;
  }
}

// The paper's follower as printed (diagrams/paper-literal/) ------------------------------

// One robot's formation error over the rows from `after` to before `by` (s).
ErrorStats error_between(const Run& run, const std::string& robot, double after, double by) {
  ErrorStats s;
  double sum = 0;
  for (const auto* r : run.rows_of(run.robot(robot))) {
    double t = to_seconds(r->t);
    if (t < after || t >= by || std::isnan(r->formation_error)) continue;
    sum += r->formation_error * r->formation_error;
    s.max = std::max(s.max, r->formation_error);
    ++s.samples;
  }
  if (s.samples) s.rms = std::sqrt(sum / double(s.samples));
  return s;
}

// literal-vs-robust is paper.scenario.json with f3 on the literal diagram. On the straight
// (5 to 14 s, before the leader sees the passage) the same slot behind the same master keeps
// its place with the robust law and lags with the literal one: eq. 5 as printed makes every
// command half power, so it goes stop and go at the edge of its tolerance. Measured: RMS
// 0.040 m literal, 0.002 m robust (20 times). Turned into the robust law, this fails.
TEST(PaperScenario, LiteralFollowerLagsWhereTheRobustOneKeepsItsPlace) {
  auto literal = run_scenario("literal-vs-robust.scenario.json");
  auto robust = run_scenario("paper.scenario.json");
  ASSERT_TRUE(literal->ok) << literal->diagnostics;
  ASSERT_TRUE(robust->ok) << robust->diagnostics;
  ErrorStats l = error_between(*literal, "f3", 5, 14);
  ErrorStats r = error_between(*robust, "f3", 5, 14);
  ASSERT_GT(l.samples, 80u);
  ASSERT_EQ(l.samples, r.samples);
  std::printf("straight 5-14 s, f3: literal RMS %.4f max %.4f m, robust RMS %.4f max %.4f m\n",
              l.rms, l.max, r.rms, r.max);
  EXPECT_GT(l.rms, 0.02);
  EXPECT_LT(r.rms, 0.01);
  EXPECT_GT(l.rms, 8 * r.rms);
  // Eq. 5 as printed: every command the literal f3 sends is zero or has |left| + |right| = 1,
  // and both occur on the straight (stop and go).
  int stops = 0, goes = 0;
  for (const auto* row : literal->rows_of(literal->robot("f3"))) {
    double sum = std::abs(row->powers.left) + std::abs(row->powers.right);
    ASSERT_TRUE(sum == 0 || std::abs(sum - 1) < 1e-9) << to_seconds(row->t) << " s: " << sum;
    double t = to_seconds(row->t);
    if (t < 5 || t >= 14) continue;
    if (sum == 0) {
      ++stops;
    } else {
      ++goes;
    }
  }
  EXPECT_GT(stops, 10);
  EXPECT_GT(goes, 10);
  // At a standstill eq. 5 is 0/0: while the leader stands (until 1 s) f3 is in its place
  // and the literal diagram sends zero power.
  for (const auto* row : literal->rows_of(literal->robot("f3"))) {
    if (to_seconds(row->t) >= 1.0) break;
    EXPECT_EQ(row->powers, (WheelPair{0, 0})) << to_seconds(row->t) << " s";
  }
  // The robust robots beside it keep their places on the straight as in paper.scenario.json.
  for (const char* name : {"f1", "f2"}) {
    EXPECT_LT(error_between(*literal, name, 5, 14).max, 0.03) << name;
  }
}

}  // namespace
}  // namespace formica::sim
