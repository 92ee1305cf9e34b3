// What a run records so that it can be made again (docs/runs.md, "Recording and replay"):
// the live operator's inputs (ScenarioRunner::operator_input, inputs.jsonl), run.json,
// the movable obstacles' poses (obstacles.csv) and the decimated laser scans (laser.jsonl).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "blocks/library.h"
#include "sim/run_files.h"
#include "sim/run_sink.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string crate_file() {
  return (formica::testing::data_dir() / "replay" / "live-crate.scenario.json").string();
}

ScenarioSpec load(const std::string& file) {
  Diagnostics diags;
  auto spec = load_scenario_file(file, diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  return spec ? *spec : ScenarioSpec{};
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("formica-recording-" + name);
  fs::remove_all(dir);
  return dir;
}

struct Outcome {
  std::string trajectory_hash;
  std::string world_hash;
  std::vector<RunInput> inputs;
};

// The crate scenario run to its end, with a turn given live at 2 s and a straight-on at 4 s.
Outcome run_with_live_inputs(MemorySink& memory) {
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  EXPECT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.add_sink(memory);
  runner.run(2 * kSecond);
  runner.operator_input({{{"turn", 0.6}}, {}});
  runner.run(4 * kSecond);
  runner.operator_input({{{"turn", 0.0}, {"forward", 0.2}}, {{"square", true}}});
  runner.run();
  runner.finish();
  auto s = runner.summary();
  return {s["trajectory_hash"], s["world_hash"], memory.inputs};
}

TEST(RunRecording, AnOperatorInputTakesEffectAtTheNextStepAndIsRecordedThere) {
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  MemorySink memory;
  runner.add_sink(memory);
  runner.run(2 * kSecond);
  const Time now = runner.world().now();
  const Time at = runner.operator_input({{{"turn", 0.6}}, {{"line", true}}});
  EXPECT_EQ(at, now + runner.world().step_length());
  EXPECT_TRUE(memory.inputs.empty()) << "recorded before it took effect";
  runner.run(3 * kSecond);
  ASSERT_EQ(memory.inputs.size(), 1u);
  const RunInput& in = memory.inputs[0];
  EXPECT_EQ(in.t, at);
  EXPECT_EQ(in.kind(), "operator");
  EXPECT_EQ(in.json["t_ns"].get<Time>(), at);
  EXPECT_EQ(in.json["robot"], "leader");
  EXPECT_EQ(in.json["axes"], nlohmann::ordered_json({{"turn", 0.6}}));
  EXPECT_EQ(in.json["buttons"], nlohmann::ordered_json({{"line", true}}));
  EXPECT_EQ(memory.inputs_jsonl(), in.json.dump() + "\n");

  // It changed the run: the same scenario without the input goes elsewhere.
  MemorySink plain_memory;
  ScenarioRunner plain(spec, standard_library(), diags);
  plain.add_sink(plain_memory);
  plain.run(3 * kSecond);
  EXPECT_NE(runner.summary()["trajectory_hash"], plain.summary()["trajectory_hash"]);
  EXPECT_TRUE(plain_memory.inputs.empty());
}

TEST(RunRecording, InputsGivenBackAtTheirRecordedTimesMakeTheSameRun) {
  MemorySink live;
  const Outcome original = run_with_live_inputs(live);
  ASSERT_EQ(original.inputs.size(), 2u);

  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner again(spec, standard_library(), diags);
  // From the JSON lines, as a replay reads them.
  for (const RunInput& in : original.inputs) {
    const json line = json::parse(inputs_jsonl_line(in));
    OperatorInput input;
    for (const auto& [k, v] : line["axes"].items()) input.axes[k] = v.get<double>();
    for (const auto& [k, v] : line["buttons"].items()) input.buttons[k] = v.get<bool>();
    EXPECT_EQ(again.operator_input_at(line["t_ns"].get<Time>(), input), in.t);
  }
  MemorySink memory;
  again.add_sink(memory);
  again.run();
  again.finish();
  EXPECT_EQ(again.summary()["trajectory_hash"], original.trajectory_hash);
  EXPECT_EQ(again.summary()["world_hash"], original.world_hash);
  EXPECT_EQ(memory.inputs_jsonl(), live.inputs_jsonl());
}

TEST(RunRecording, AnInputBetweenTwoStepsTakesEffectAtTheSecond) {
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  const Time step = runner.world().step_length();
  // Half a step after 1 s: the step after it.
  EXPECT_EQ(runner.operator_input_at(kSecond + step / 2, {{{"forward", 0.1}}, {}}), kSecond + step);
  MemorySink memory;
  runner.add_sink(memory);
  runner.run(2 * kSecond);
  ASSERT_EQ(memory.inputs.size(), 1u);
  EXPECT_EQ(memory.inputs[0].t, kSecond + step);
}

TEST(RunRecording, OperatorInputRefusesWhatItCannotApply) {
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  EXPECT_THROW(runner.operator_input({{{"turn", 1.5}}, {}}), std::invalid_argument);
  EXPECT_THROW(runner.operator_input({{{"turn", NAN}}, {}}), std::invalid_argument);
  EXPECT_THROW(runner.operator_input_at(0, {}), std::invalid_argument);  // not after now
  runner.operator_input_at(2 * kSecond, {});
  EXPECT_THROW(runner.operator_input_at(kSecond, {}), std::invalid_argument);  // out of order
  runner.finish();
  EXPECT_THROW(runner.operator_input({}), std::logic_error);

  // No operator: nobody to give it to.
  ScenarioSpec wander =
      load((formica::testing::source_dir() / "diagrams" / "scenarios" / "wander.scenario.json")
               .string());
  ASSERT_TRUE(wander.operator_robot.empty());
  ScenarioRunner alone(wander, standard_library(), diags);
  EXPECT_THROW(alone.operator_input({}), std::logic_error);
}

TEST(RunRecording, RunJsonHoldsWhatItTakesToRunItAgainAndDrawTheWorld) {
  const fs::path dir = fresh_dir("run-json");
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  runner.set_overrides({{"leader.L=1.5"}, 9, 2.5});
  RunFileSink files(dir.string());
  runner.add_sink(files);
  runner.start();
  // Written at begin(), before the run goes on.
  const json run = json::parse(read(dir / "run.json"));
  EXPECT_EQ(run["format"], kRunFormat);
  EXPECT_EQ(run["formica"], formica_version());
  EXPECT_EQ(run["scenario"], "live-crate");
  EXPECT_EQ(run["file"], crate_file());
  EXPECT_TRUE(fs::path(run["file_absolute"].get<std::string>()).is_absolute());
  EXPECT_TRUE(fs::equivalent(run["file_absolute"].get<std::string>(), crate_file()));
  EXPECT_EQ(run["seed"], spec.world.seed);
  EXPECT_EQ(run["duration_ns"].get<Time>(), spec.duration);
  EXPECT_EQ(run["duration"].get<double>(), to_seconds(spec.duration));
  EXPECT_EQ(run["control_period"].get<double>(), to_seconds(spec.control_period));
  EXPECT_EQ(run["physics_step"].get<double>(), spec.world.step);
  EXPECT_EQ(run["physics_step_ns"].get<Time>(), runner.world().step_length());
  EXPECT_EQ(run["overrides"], json({{"params", {"leader.L=1.5"}}, {"seed", 9}, {"duration", 2.5}}));
  EXPECT_EQ(run["operator"], json({{"robot", "leader"}, {"live", true}}));
  ASSERT_EQ(run["robots"].size(), 1u);
  const json& leader = run["robots"][0];
  EXPECT_EQ(leader["name"], "leader");
  EXPECT_EQ(leader["colour"], "red");
  EXPECT_EQ(leader["diagram"], spec.robots[0].diagram);
  EXPECT_TRUE(fs::exists(leader["diagram"].get<std::string>()));
  EXPECT_EQ(leader["params"], json({{"switch_to_line", false}}));
  EXPECT_EQ(leader["start"], json({{"x", 0.0}, {"z", 0.0}, {"heading", 0.0}}));
  ASSERT_EQ(run["obstacles"].size(), 2u);
  const json& crate = run["obstacles"][0];
  EXPECT_EQ(crate["name"], "crate");
  EXPECT_EQ(crate["shape"], "box");
  EXPECT_EQ(crate["length"], 0.5);
  EXPECT_EQ(crate["width"], 0.5);
  EXPECT_EQ(crate["height"], 0.15);
  EXPECT_EQ(crate["pose"], json({{"x", 0.0}, {"z", 2.0}, {"heading", 0.0}}));
  EXPECT_EQ(crate["movable"], true);
  EXPECT_EQ(crate["mass"], 5.0);
  const json& post = run["obstacles"][1];
  EXPECT_EQ(post["shape"], "cylinder");
  EXPECT_EQ(post["radius"], 0.2);
  EXPECT_EQ(post["movable"], false);
  EXPECT_FALSE(post.contains("mass"));
}

TEST(RunRecording, TheFolderHasAnEmptyInputsFileWhenNothingCameIn) {
  const fs::path dir = fresh_dir("no-inputs");
  ScenarioSpec spec = load(crate_file());
  spec.duration = kSecond;
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  RunFileSink files(dir.string());
  runner.add_sink(files);
  runner.run();
  runner.finish();
  ASSERT_EQ(files.error(), "");
  ASSERT_TRUE(fs::exists(dir / "inputs.jsonl"));
  EXPECT_EQ(read(dir / "inputs.jsonl"), "");
}

TEST(RunRecording, TheInputsFileIsWhatTheSinksReceived) {
  const fs::path dir = fresh_dir("inputs");
  MemorySink memory;
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  RunFileSink files(dir.string());
  runner.add_sink(files);
  runner.add_sink(memory);
  runner.run(kSecond);
  runner.operator_input({{{"forward", -0.25}}, {}});
  runner.run(2 * kSecond);
  // On disk at once, before the run ends.
  EXPECT_EQ(read(dir / "inputs.jsonl"), memory.inputs_jsonl());
  runner.finish();
  const auto lines = lines_of(read(dir / "inputs.jsonl"));
  ASSERT_EQ(lines.size(), 1u);
  const json line = json::parse(lines[0]);
  EXPECT_EQ(line["t_ns"].get<Time>(), memory.inputs[0].t);
  EXPECT_EQ(line["axes"]["forward"].get<double>(), -0.25);
}

TEST(RunRecording, MovableObstaclesGetARowEachControlTickInObstaclesCsv) {
  const fs::path dir = fresh_dir("obstacles");
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  MemorySink memory;
  RunFileSink files(dir.string());
  runner.add_sink(memory);
  runner.add_sink(files);
  runner.run();
  runner.finish();
  // Only the movable crate, never the static post; one row a tick, as the robot's.
  ASSERT_EQ(memory.obstacle_rows.size(), memory.rows.size());
  for (size_t i = 0; i < memory.rows.size(); ++i) {
    EXPECT_EQ(memory.obstacle_rows[i].t, memory.rows[i].t);
    EXPECT_EQ(memory.header.obstacles[static_cast<size_t>(memory.obstacle_rows[i].obstacle)].name,
              "crate");
  }
  EXPECT_EQ(read(dir / "obstacles.csv"), memory.obstacles_csv());
  const auto lines = lines_of(read(dir / "obstacles.csv"));
  ASSERT_EQ(lines.size(), memory.rows.size() + 1);
  EXPECT_EQ(lines[0], "t,obstacle,x,z,heading");
  EXPECT_EQ(lines[1], "0.000000,crate,0.000000,2.000000,0.000000");
  // Carried away at 6 s (the timeline's move_obstacle): there from then on.
  const ObstacleRow& last = memory.obstacle_rows.back();
  EXPECT_NEAR(last.pose.x, -2.0, 1e-6);
  EXPECT_NEAR(last.pose.z, 4.0, 1e-6);
  // The robot rows are what they were: trajectory.csv has the robot alone.
  for (const auto& line : lines_of(read(dir / "trajectory.csv"))) {
    EXPECT_EQ(line.find("crate"), std::string::npos) << line;
  }
}

TEST(RunRecording, AScenarioWithoutMovableObstaclesHasAHeaderOnlyObstaclesCsv) {
  const fs::path dir = fresh_dir("static");
  ScenarioSpec spec = load(
      (formica::testing::source_dir() / "diagrams" / "scenarios" / "paper.scenario.json").string());
  spec.duration = kSecond / 2;
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  RunFileSink files(dir.string());
  runner.add_sink(files);
  runner.run();
  runner.finish();
  EXPECT_EQ(read(dir / "obstacles.csv"), obstacles_csv_header());
}

TEST(LaserFileSink, KeepsTheFirstAndEveryNthScanOfEachRobotInMillimetres) {
  const fs::path dir = fresh_dir("laser");
  fs::create_directories(dir);
  ScenarioSpec spec = load(crate_file());
  spec.duration = 5 * kSecond;
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  LaserFileSink laser((dir / "laser.jsonl").string(), 4);
  runner.add_sink(laser);
  runner.run();
  runner.finish();
  ASSERT_EQ(laser.error(), "");
  // Scans every 250 ms from 0 to 5 s: 21; the first and every 4th after: 0, 1, 2, 3, 4 s, 5 s.
  const auto lines = lines_of(read(dir / "laser.jsonl"));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(laser.lines(), 6u);
  const LaserDef& def = spec.robots[0].def.laser;
  for (size_t i = 0; i < lines.size(); ++i) {
    const json scan = json::parse(lines[i]);
    EXPECT_DOUBLE_EQ(scan["t"].get<double>(), 4 * 0.25 * double(i));
    EXPECT_EQ(scan["robot"], "leader");
    EXPECT_NEAR(scan["angle_min"].get<double>(), -def.field_of_view / 2, 1e-6);
    EXPECT_NEAR(scan["angle_max"].get<double>(), def.field_of_view / 2, 1e-6);
    EXPECT_EQ(scan["max_range"].get<double>(), def.max_range);
    ASSERT_EQ(scan["ranges"].size(), static_cast<size_t>(def.rays));
    for (const auto& r : scan["ranges"]) {
      ASSERT_TRUE(r.is_number_integer()) << r;
      EXPECT_GE(r.get<int>(), 0);
      EXPECT_LE(r.get<int>(), static_cast<int>(def.max_range * 1000));
    }
  }
  // The post at (3, 3) is in sight: some ray reads it, in mm, below the maximum.
  const json first = json::parse(lines[0]);
  int hits = 0;
  for (const auto& r : first["ranges"]) hits += r.get<int>() < 8000;
  EXPECT_GT(hits, 0);
  EXPECT_THROW(LaserFileSink("x", 0), std::invalid_argument);
}

TEST(RunRecording, RecordingChangesNothingOfTheRun) {
  ScenarioSpec spec = load(crate_file());
  Diagnostics diags;
  ScenarioRunner plain(spec, standard_library(), diags);
  plain.run();
  const fs::path dir = fresh_dir("changes-nothing");
  ScenarioRunner recorded(spec, standard_library(), diags);
  RunFileSink files(dir.string());
  LaserFileSink laser((dir / "laser.jsonl").string(), 1);
  recorded.add_sink(files);
  recorded.add_sink(laser);
  recorded.run();
  EXPECT_EQ(plain.summary()["trajectory_hash"], recorded.summary()["trajectory_hash"]);
  EXPECT_EQ(plain.summary()["world_hash"], recorded.summary()["world_hash"]);
}

TEST(ScenarioLoader, OperatorLiveIsABooleanAndDefaultsToFalse) {
  const fs::path scenarios = formica::testing::source_dir() / "diagrams" / "scenarios";
  const ScenarioSpec drive = load((scenarios / "drive.scenario.json").string());
  EXPECT_TRUE(drive.operator_live);
  EXPECT_EQ(drive.operator_robot, "leader");
  EXPECT_FALSE(drive.operator_timeline.empty());
  EXPECT_FALSE(load((scenarios / "paper.scenario.json").string()).operator_live);

  Diagnostics diags;
  load_scenario_file((formica::testing::data_dir() / "bad-scenarios" /
                      "E008-operator-live-not-a-boolean.scenario.json")
                         .string(),
                     diags);
  ASSERT_EQ(diags.items().size(), 1u) << format_diagnostics(diags);
  const Diagnostic& d = diags.items()[0];
  EXPECT_EQ(d.code, "E008");
  EXPECT_EQ(d.loc.pointer, "/operator/live");
  EXPECT_NE(d.message.find("'live'"), std::string::npos) << d.message;
}

}  // namespace
}  // namespace formica::sim
