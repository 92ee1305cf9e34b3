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

// A scenario with robots r1, r2, r3 (no diagrams: the loader does not need them), an
// obstacle "crate" and this "expect" section.
ScenarioSpec scenario_expecting(const std::string& expect, Diagnostics& diags) {
  const auto file = fs::temp_directory_path() /
                    ("formica-expect-" + std::to_string(::getpid()) + ".scenario.json");
  std::ofstream(file) << R"({ "format": "formica-scenario/1", "name": "made up", "duration": 10,
  "world": { "obstacles": [ { "name": "crate", "pose": { "x": 0, "z": 20 } } ] },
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

}  // namespace
}  // namespace formica::sim
