// A scenario's "expect" section: the keys as the loader reads them, and check_expectations()
// on runs made up row by row, so each bound is seen to pass at its limit and fail beyond it
// without running the world (sim/expectations.h; docs/runs.md lists the keys).
#include "sim/expectations.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/scenario.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;

// A scenario with robots r1, r2, r3 (no diagrams: the loader does not need them), a movable
// obstacle "crate", a static one "wall" and this "expect" section.
ScenarioSpec scenario_expecting(const std::string& expect, Diagnostics& diags) {
  const auto file = fs::temp_directory_path() /
                    ("formica-expect-" + std::to_string(::getpid()) + ".scenario.json");
  std::ofstream(file) << R"({ "format": "formica-scenario/1", "name": "made up", "duration": 10,
  "world": { "obstacles": [ { "name": "crate", "movable": true, "pose": { "x": 0, "z": 20 } },
                            { "name": "wall", "pose": { "x": 10, "z": 20 } } ] },
  "robots": [ { "name": "r1", "start": { "x": 0, "z": 0 } },
              { "name": "r2", "start": { "x": 2, "z": 0 } },
              { "name": "r3", "start": { "x": 4, "z": 0 } } ],
  "operator": { "robot": "r1" },
  "expect": )" + expect + " }";
  auto spec = load_scenario_file(file.string(), diags);
  fs::remove(file);
  return spec ? *spec : ScenarioSpec{};
}

ScenarioSpec scenario_expecting(const std::string& expect) {
  Diagnostics diags;
  ScenarioSpec spec = scenario_expecting(expect, diags);
  EXPECT_FALSE(diags.has_errors()) << format_diagnostics(diags);
  return spec;
}

// A run made up for a spec: begin() with its robots, then what the test feeds.
struct MadeUpRun {
  explicit MadeUpRun(const ScenarioSpec& s) : spec(s), sink(spec) {
    RunHeader h;
    for (const auto& r : spec.robots) h.robots.push_back({r.def.name, "red"});
    sink.begin(h);
  }
  void row(double t, int robot, double x, double z) {
    TrajectoryRow r;
    r.t = from_seconds(t);
    r.robot = robot;
    r.pose = Pose{x, z, 0};
    sink.row(r);
  }
  void event(double t, nlohmann::ordered_json j) {
    RunEvent e;
    e.t = from_seconds(t);
    e.json = {{"t", t}};
    for (auto& [k, v] : j.items()) e.json[k] = v;
    sink.event(e);
  }
  std::vector<ExpectationResult> check(const RunSummary& summary) {
    sink.summary(summary);
    return check_expectations(spec.expect, sink.measures());
  }
  ScenarioSpec spec;
  ExpectationSink sink;
};

std::vector<std::string> lines(const std::vector<ExpectationResult>& results) {
  std::vector<std::string> out;
  for (const auto& r : results) out.push_back((r.passed ? "ok " : "FAIL ") + r.text());
  return out;
}

TEST(Expectations, EachBoundOfTheSummaryPassesAtItsLimitAndFailsBeyondIt) {
  MadeUpRun run(scenario_expecting(R"({ "max_collisions": 1, "min_clearance": 0.25,
      "max_formation_error": 0.25, "max_formation_rms": 0.1, "max_faults": 0 })"));
  RunSummary s;
  s.collisions = 1;
  s.min_robot_clearance = 0.25;
  s.min_obstacle_clearance = 3;
  s.error_max = 0.31;
  s.error_rms = 0.1;
  s.faults = 2;
  s.per_robot = {{"r2", 0.1, 0.31, 150}};
  EXPECT_EQ(lines(run.check(s)), (std::vector<std::string>{
                                     "ok max_collisions: 1 <= 1",
                                     "ok min_clearance: 0.25 m >= 0.25 m",
                                     "FAIL max_formation_error: 0.31 m > 0.25 m",
                                     "ok max_formation_rms: 0.1 m <= 0.1 m",
                                     "FAIL max_faults: 2 > 0",
                                 }));
}

TEST(Expectations, FormationErrorWithoutSamplesFailsAndSaysWhy) {
  MadeUpRun run(scenario_expecting(R"({ "max_formation_rms": 0.1, "steady_after": 5 })"));
  auto results = run.check(RunSummary{});
  ASSERT_EQ(results.size(), 2u);  // and max_faults
  EXPECT_FALSE(results[0].passed);
  EXPECT_EQ(results[0].text(), "max_formation_rms: no samples 0.1 m");
  EXPECT_NE(results[0].message.find("after steady_after"), std::string::npos);
}

TEST(Expectations, ReachHoldsOnlyWhenTheRobotStaysFromByToTheEnd) {
  MadeUpRun run(scenario_expecting(R"({ "reach": [
      { "robot": "r2", "x": 3, "z": 4, "within": 0.1, "by": 2 },
      { "robot": "r3", "x": 3, "z": 4, "within": 0.1, "by": 2 },
      { "robot": "r1", "x": 0, "z": 0, "within": 0.1, "by": 20 } ] })"));
  for (double t : {0.0, 1.0, 2.0, 3.0}) {
    run.row(t, 0, 0, 0);
    run.row(t, 1, t < 2 ? 0 : 3.05, t < 2 ? 0 : 4);  // there by 2 s and stays
    run.row(t, 2, 3, t < 3 ? 4 : 4.5);               // there, then leaves
  }
  auto results = run.check(RunSummary{});
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(lines(results)[0], "ok reach r2 (3, 4) within 0.1 m by 2 s: 0.05 m <= 0.1 m");
  EXPECT_EQ(lines(results)[1], "FAIL reach r3 (3, 4) within 0.1 m by 2 s: 0.5 m > 0.1 m");
  EXPECT_FALSE(results[2].passed) << "no rows from 20 s on: the run ended at 3 s";
  EXPECT_EQ(results[2].measured, "no rows");
  EXPECT_NE(results[2].message.find("ended at 3 s"), std::string::npos) << results[2].message;
}

// Rows of r1 (the one that moves), r2 and r3 every 0.1 s for `seconds`: r1 drives at 0.5 m/s
// from t = 1; r2 stands still from 2 s to 2 + r2_stop; r3 always drives.
void stop_and_go(MadeUpRun& run, double seconds, double r2_stop) {
  double r2z = 0;
  for (int k = 0; k <= static_cast<int>(seconds * 10); ++k) {
    const double t = k * 0.1;
    const double lead = t < 1 ? 0 : 0.5 * (t - 1);
    if (k > 0 && !(t > 2 + 1e-9 && t < 2 + r2_stop + 1e-9)) r2z += 0.05;
    run.row(t, 0, 0, lead);
    run.row(t, 1, 2, r2z);
    run.row(t, 2, 4, 0.05 * k);
  }
}

TEST(Expectations, MaxStoppedIsTheLongestStillSpellWhileTheOtherMovesAndFailsBeyondIt) {
  const char* expect = R"({ "max_stopped": { "while_moving": "r1", "seconds": 3 } })";
  MadeUpRun at_limit(scenario_expecting(expect));
  stop_and_go(at_limit, 10, 3);
  auto ok = at_limit.check(RunSummary{});
  ASSERT_EQ(ok.size(), 2u);  // and max_faults
  EXPECT_EQ(lines(ok)[0], "ok max_stopped while r1 moves: 3 s (r2 from 2 s) <= 3 s");
  MadeUpRun beyond(scenario_expecting(expect));
  stop_and_go(beyond, 10, 3.5);
  EXPECT_EQ(lines(beyond.check(RunSummary{}))[0],
            "FAIL max_stopped while r1 moves: 3.5 s (r2 from 2 s) > 3 s");
}

TEST(Expectations, MaxStoppedDoesNotCountStandingStillWhileTheOtherStandsToo) {
  // r2 stands from 2 s to 8 s, but r1 stands from 4 s to 7 s: the spells are 2 s and 1 s.
  MadeUpRun run(scenario_expecting(R"({ "max_stopped": { "while_moving": "r1", "seconds": 2 } })"));
  double r1z = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = k * 0.1;
    if (k > 0 && !(t > 4 + 1e-9 && t < 7 + 1e-9)) r1z += 0.05;
    run.row(t, 0, 0, r1z);
    run.row(t, 1, 2, t < 2 ? 0.05 * k : (t < 8 ? 1.0 : 1.0 + 0.05 * (k - 80)));
    run.row(t, 2, 4, 0.05 * k);
  }
  EXPECT_EQ(lines(run.check(RunSummary{}))[0],
            "ok max_stopped while r1 moves: 2 s (r2 from 2 s) <= 2 s");
}

// r1 announces the line at 0 s and the square at `announce`; r2 and r3 say formation errors
// every 0.1 s, r2's `high` from the square until `settles` s after it, 0.1 before and after.
void errors_after(MadeUpRun& run, double announce, double settles, double high, double until) {
  run.event(0, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "line"}});
  run.event(announce, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "square"}});
  for (int k = 0; k <= static_cast<int>(until * 10); ++k) {
    const double t = k * 0.1;
    for (int robot : {1, 2}) {
      TrajectoryRow r;
      r.t = from_seconds(t);
      r.robot = robot;
      const bool late = robot == 1 && t >= announce && t < announce + settles - 1e-9;
      r.formation_error = late ? high : 0.1;
      run.sink.row(r);
    }
  }
}

TEST(Expectations, FormationRecoversWhenEveryErrorIsUnderTheBoundFromByOn) {
  const char* expect =
      R"({ "formation_recovers": { "formation": "square", "within": 0.35, "by": 5 } })";
  MadeUpRun ok(scenario_expecting(expect));
  errors_after(ok, 1, 4, 1.3, 12);
  EXPECT_EQ(lines(ok.check(RunSummary{}))[0],
            "ok formation_recovers square under 0.35 m: 3.9 s <= 5 s");
  MadeUpRun late(scenario_expecting(expect));
  errors_after(late, 1, 6.5, 1.3, 12);
  EXPECT_EQ(lines(late.check(RunSummary{}))[0],
            "FAIL formation_recovers square under 0.35 m: still 1.3 m at 6.4 s after 1 s > 5 s");
}

TEST(Expectations, FormationRecoversDoesNotJudgeTheFirstAnnouncementNorAWindowCutShort) {
  MadeUpRun start(scenario_expecting(
      R"({ "formation_recovers": { "formation": "square", "within": 0.35, "by": 5 } })"));
  start.event(0, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "square"}});
  for (int k = 0; k <= 100; ++k) {
    TrajectoryRow r;
    r.t = from_seconds(k * 0.1);
    r.robot = 1;
    r.formation_error = 1.5;  // out of its slot at the start: no switch to recover from
    start.sink.row(r);
  }
  EXPECT_TRUE(start.check(RunSummary{})[0].passed);

  MadeUpRun run(scenario_expecting(
      R"({ "formation_recovers": { "formation": "square", "within": 0.35, "by": 5 } })"));
  errors_after(run, 1, 20, 1.3, 3);  // still far off at 3 s, when the line is announced
  run.event(3, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "line"}});
  auto results = run.check(RunSummary{});
  EXPECT_TRUE(results[0].passed) << results[0].text();
  EXPECT_NE(results[0].message.find("the slowest of the 0 switches"), std::string::npos)
      << results[0].message;
}

TEST(Expectations, MaxDistanceAtEndReadsEachRobotsLastRowAndNamesTheFarthest) {
  MadeUpRun run(scenario_expecting(R"({ "max_distance_at_end": [
      { "from": "r1", "within": 2.5 },
      { "from": "r1", "within": 2.5, "robots": ["r2"] } ] })"));
  run.row(0, 0, 0, 0);
  run.row(0, 1, 50, 50);  // far away at first: only the last row counts
  run.row(0, 2, 0, 1);
  run.row(1, 0, 1, 1);
  run.row(1, 1, 1, 3);  // 2 m from r1
  run.row(1, 2, 4, 5);  // 5 m from r1
  auto l = lines(run.check(RunSummary{}));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "FAIL max_distance_at_end from r1: 5 m (r3) > 2.5 m");
  EXPECT_EQ(l[1], "ok max_distance_at_end from r1: 2 m (r2) <= 2.5 m");
}

// "obstacle_at_end" reads the obstacle's last obstacles.csv row only: pushed away and put
// back passes, left away fails, and a run without a row of it says so.
TEST(Expectations, ObstacleAtEndReadsTheObstaclesLastRow) {
  const ScenarioSpec spec = scenario_expecting(R"({ "obstacle_at_end": [
      { "obstacle": "crate", "x": 0, "z": 20, "within": 0.3 },
      { "obstacle": "crate", "x": 0, "z": 20, "within": 0.1 } ] })");
  ExpectationSink sink(spec);
  RunHeader h;
  h.robots.push_back({"r1", "red"});
  ObstacleDef crate;
  crate.name = "crate";
  h.obstacles.push_back(crate);
  sink.begin(h);
  sink.summary(RunSummary{});
  auto none = lines(check_expectations(spec.expect, sink.measures()));
  ASSERT_EQ(none.size(), 3u);
  EXPECT_EQ(none[0], "FAIL obstacle_at_end crate (0, 20): no rows");
  auto at = [&](double t, double x, double z) {
    ObstacleRow r;
    r.t = from_seconds(t);
    r.obstacle = 0;
    r.pose = Pose{x, z, 0};
    sink.obstacle(r);
  };
  at(1, 0, 20);
  at(2, 3, 20);        // pushed aside
  at(3, 0.12, 20.16);  // and back, 0.2 m off
  auto l = lines(check_expectations(spec.expect, sink.measures()));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "ok obstacle_at_end crate (0, 20): 0.2 m <= 0.3 m");
  EXPECT_EQ(l[1], "FAIL obstacle_at_end crate (0, 20): 0.2 m > 0.1 m");
  at(4, 1, 20);  // pushed away again at the end
  EXPECT_EQ(lines(check_expectations(spec.expect, sink.measures()))[0],
            "FAIL obstacle_at_end crate (0, 20): 1 m > 0.3 m");
}

TEST(ScenarioExpect, ObstacleAtEndLoadsAndItsMistakesAreNamed) {
  auto spec = scenario_expecting(
      R"({ "obstacle_at_end": [ { "obstacle": "crate", "x": 1.5, "z": -2, "within": 0.3 } ] })");
  ASSERT_EQ(spec.expect.obstacle_at_end.size(), 1u);
  EXPECT_EQ(spec.expect.obstacle_at_end[0].obstacle, "crate");
  EXPECT_EQ(spec.expect.obstacle_at_end[0].x, 1.5);
  EXPECT_EQ(spec.expect.obstacle_at_end[0].z, -2);
  EXPECT_EQ(spec.expect.obstacle_at_end[0].within, 0.3);
  Diagnostics diags;
  scenario_expecting(R"({ "obstacle_at_end": [ { "obstacle": "crat", "x": 0, "z": 0, "within": 1 },
      { "obstacle": "crate", "x": 0, "z": 0 }, { "obstacle": "crate", "x": 0, "z": 0,
      "within": -1 }, { "obstacle": "crate", "x": 0, "z": 0, "within": 1, "by": 3 },
      { "obstacle": "wall", "x": 10, "z": 20, "within": 1 } ] })",
                     diags);
  std::vector<std::string> got;
  for (const auto& d : diags.items()) got.push_back(d.code + " " + d.loc.pointer);
  EXPECT_EQ(got, (std::vector<std::string>{
                     "E106 /expect/obstacle_at_end/0/obstacle",
                     "E008 /expect/obstacle_at_end/1",
                     "E104 /expect/obstacle_at_end/2/within",
                     "E009 /expect/obstacle_at_end/3/by",
                     "E106 /expect/obstacle_at_end/4/obstacle",
                 }))
      << format_diagnostics(diags);
  EXPECT_EQ(diags.items().front().hint, "did you mean 'crate'?");
  // A static obstacle never moves, so it has no rows: refused at load, not failed at the end.
  EXPECT_NE(diags.items().back().message.find("'wall', which is static"), std::string::npos)
      << format_diagnostics(diags);
}

TEST(Expectations, EventsSeenAndNeverMatchKindFieldsAndTimeWindow) {
  MadeUpRun run(scenario_expecting(R"({
      "events_seen": [ { "kind": "diagram", "robot": "r1", "message": "recognised" },
                       { "kind": "bumper_pressed", "robot": "r2", "segment": 2, "by": 5 },
                       { "kind": "formation", "formation": "line", "after": 10 } ],
      "events_never": [ { "kind": "collision", "with": "crate" },
                        { "kind": "robot_killed" } ] })"));
  run.event(1, {{"kind", "diagram"}, {"robot", "r1"}, {"message", "formation step: recognised"}});
  run.event(2, {{"kind", "bumper_pressed"}, {"robot", "r2"}, {"segment", 1}});
  run.event(4, {{"kind", "bumper_pressed"}, {"robot", "r2"}, {"segment", 2}});
  run.event(6, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "line"}, {"from", ""}});
  run.event(7, {{"kind", "collision"}, {"robot", "r1"}, {"with", "r2"}, {"x", 0}, {"z", 0}});
  run.event(8, {{"kind", "robot_killed"}, {"robot", "r3"}});
  run.event(9, {{"kind", "robot_killed"}, {"robot", "r2"}});
  EXPECT_EQ(lines(run.check(RunSummary{})),
            (std::vector<std::string>{
                "ok events_seen diagram robot=r1 message=recognised: seen at 1 s",
                "ok events_seen bumper_pressed robot=r2 segment=2 by 5 s: seen at 4 s",
                "FAIL events_seen formation formation=line after 10 s: never seen",
                "ok events_never collision with=crate: never seen",
                "FAIL events_never robot_killed: seen 2 times, first at 8 s",
                "ok max_faults: 0 <= 0",
            }));
}

TEST(Expectations, FormationsSeenAreTheOperatorsRobotsInOrder) {
  MadeUpRun run(scenario_expecting(R"({ "formations_seen": ["square", "line"] })"));
  run.event(1, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "square"}, {"from", ""}});
  run.event(1, {{"kind", "formation"}, {"robot", "r2"}, {"formation", "square"}, {"from", ""}});
  run.event(5, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "line"}, {"from", "square"}});
  auto results = run.check(RunSummary{});
  EXPECT_EQ(results[0].text(), "formations_seen: square, line == square, line");
  EXPECT_TRUE(results[0].passed);

  MadeUpRun other(scenario_expecting(R"({ "formations_seen": ["square", "line", "square"] })"));
  other.event(1, {{"kind", "formation"}, {"robot", "r1"}, {"formation", "square"}, {"from", ""}});
  auto failed = other.check(RunSummary{});
  EXPECT_FALSE(failed[0].passed);
  EXPECT_EQ(failed[0].text(), "formations_seen: square != square, line, square");
}

TEST(Expectations, AScenarioWithoutAnExpectSectionDeclaresNothing) {
  Diagnostics diags;
  ScenarioSpec spec = scenario_expecting("{}", diags);
  EXPECT_TRUE(spec.expect.declared) << "an empty section is declared: max_faults still holds";
  EXPECT_EQ(check_expectations(spec.expect, RunMeasures{}).size(), 1u);
  EXPECT_TRUE(check_expectations(Expectations{}, RunMeasures{}).empty());
}

TEST(Expectations, ARunThatNeverFinishedFailsWhatTheSummaryMeasures) {
  MadeUpRun run(scenario_expecting(R"({ "max_collisions": 0 })"));
  auto results = check_expectations(run.spec.expect, run.sink.measures());  // no summary
  ASSERT_EQ(results.size(), 2u);
  for (const auto& r : results) {
    EXPECT_FALSE(r.passed) << r.text();
    EXPECT_EQ(r.measured, "not measured");
  }
}

TEST(Expectations, FilterImprovesIsSkippedAndSaysWhereItIsChecked) {
  MadeUpRun run(scenario_expecting(R"({ "filter_improves": "noisy-gps.scenario.json" })"));
  auto results = run.check(RunSummary{});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(results[1].skipped);
  EXPECT_NE(results[1].message.find("paper_scenarios_test"), std::string::npos);
}

TEST(Expectations, ReportNumbersHaveNoTrailingZeros) {
  EXPECT_EQ(report_number(0.25), "0.25");
  EXPECT_EQ(report_number(3.0), "3");
  EXPECT_EQ(report_number(0.16604), "0.166");
  EXPECT_EQ(report_number(-0.00001), "0");
  EXPECT_EQ(report_number(12.34567), "12.3457");
}

// The loader: what each new key becomes, and its mistakes -------------------------------

TEST(ScenarioExpect, TheNewKeysLoadWithEveryField) {
  ScenarioSpec spec = scenario_expecting(R"({ "settle_after_switch": 8, "max_faults": 2,
      "max_distance_at_end": { "from": "r1", "within": 2.5, "robots": ["r2", "r3"] },
      "events_seen": [ { "kind": "collision", "robot": "r2", "with": "crate", "by": 4 } ],
      "events_never": [ { "kind": "fault", "after": 1 } ] })");
  const Expectations& x = spec.expect;
  EXPECT_EQ(x.settle_after_switch, 8);
  EXPECT_EQ(x.max_faults, 2);
  ASSERT_EQ(x.max_distance_at_end.size(), 1u);
  EXPECT_EQ(x.max_distance_at_end[0].from, "r1");
  EXPECT_EQ(x.max_distance_at_end[0].within, 2.5);
  EXPECT_EQ(x.max_distance_at_end[0].robots, (std::vector<std::string>{"r2", "r3"}));
  ASSERT_EQ(x.events_seen.size(), 1u);
  EXPECT_EQ(x.events_seen[0].kind, "collision");
  EXPECT_EQ(x.events_seen[0].fields.dump(), R"({"robot":"r2","with":"crate"})");
  EXPECT_EQ(x.events_seen[0].by, 4.0);
  EXPECT_FALSE(x.events_seen[0].after);
  ASSERT_EQ(x.events_never.size(), 1u);
  EXPECT_EQ(x.events_never[0].after, 1.0);
}

TEST(ScenarioExpect, AnUnknownEventKindOrFieldIsNamedWithTheClosest) {
  Diagnostics diags;
  scenario_expecting(R"({ "events_seen": [ { "kind": "colision" },
      { "kind": "formation", "formaton": "line" }, { "kind": "collision", "with": "crat" } ],
      "max_distance_at_end": { "from": "r9", "within": 1 }, "max_colisions": 2 })",
                     diags);
  std::vector<std::string> got;
  for (const auto& d : diags.items()) got.push_back(d.code + " " + d.loc.pointer + " " + d.hint);
  EXPECT_EQ(got, (std::vector<std::string>{
                     "E009 /expect/max_colisions did you mean 'max_collisions'?",
                     "E106 /expect/max_distance_at_end/from did you mean 'r1'?",
                     "E105 /expect/events_seen/0/kind did you mean 'collision'?",
                     "E009 /expect/events_seen/1/formaton did you mean 'formation'?",
                     "E106 /expect/events_seen/2/with did you mean 'crate'?",
                 }))
      << format_diagnostics(diags);
}

TEST(ScenarioExpect, MaxStoppedAndFormationRecoversLoadAndTheirMistakesAreNamed) {
  auto spec = scenario_expecting(R"({
      "max_stopped": { "while_moving": "r1", "seconds": 10, "speed": 0.05 },
      "formation_recovers": { "formation": "square", "within": 0.35, "by": 10 } })");
  ASSERT_TRUE(spec.expect.max_stopped && spec.expect.formation_recovers);
  EXPECT_EQ(spec.expect.max_stopped->while_moving, "r1");
  EXPECT_EQ(spec.expect.max_stopped->seconds, 10);
  EXPECT_EQ(spec.expect.max_stopped->speed, 0.05);
  EXPECT_EQ(spec.expect.formation_recovers->formation, "square");
  EXPECT_EQ(spec.expect.formation_recovers->within, 0.35);
  EXPECT_EQ(spec.expect.formation_recovers->by, 10);
  Diagnostics diags;
  scenario_expecting(R"({ "max_stopped": { "while_moving": "r9", "seconds": 10 },
      "formation_recovers": { "formation": "square", "within": -1, "by": 10, "bye": 1 } })",
                     diags);
  std::vector<std::string> got;
  for (const auto& d : diags.items()) got.push_back(d.code + " " + d.loc.pointer);
  EXPECT_EQ(got, (std::vector<std::string>{"E106 /expect/max_stopped/while_moving",
                                           "E009 /expect/formation_recovers/bye",
                                           "E104 /expect/formation_recovers/within"}))
      << format_diagnostics(diags);
  Diagnostics missing;
  scenario_expecting(R"({ "max_stopped": { "while_moving": "r1" } })", missing);
  ASSERT_EQ(missing.items().size(), 1u) << format_diagnostics(missing);
  EXPECT_EQ(missing.items()[0].code, "E008");
}

}  // namespace
}  // namespace formica::sim
