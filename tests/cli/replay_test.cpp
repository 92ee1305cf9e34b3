// `formica replay RUN_DIR` (docs/cli.md, "replay"): a run folder made again from run.json and
// inputs.jsonl, compared with its summary.json; and what `formica run` records for it.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "blocks/library.h"
#include "formica_process.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string crate_file() {
  return (testing::data_dir() / "replay" / "live-crate.scenario.json").string();
}

// The crate scenario recorded into `dir`: `script` drives the runner as a studio would (runs,
// live inputs, edits); the run is finished after it.
void record_crate_run(
    const fs::path& dir,
    const std::function<void(sim::ScenarioRunner&, const sim::ScenarioSpec&)>& script) {
  Diagnostics diags;
  auto spec = sim::load_scenario_file(crate_file(), diags);
  ASSERT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  sim::RunFileSink files(dir.string());
  runner.add_sink(files);
  script(runner, *spec);
  runner.finish();
  ASSERT_EQ(files.error(), "");
}

// The crate scenario into `dir`, with two inputs given live as a studio would, to `until`.
void record_live_run(const fs::path& dir, Time until) {
  record_crate_run(dir, [until](sim::ScenarioRunner& runner, const sim::ScenarioSpec&) {
    runner.run(2 * kSecond);
    runner.operator_input({{{"turn", 0.5}}, {}});
    runner.run(3 * kSecond);
    runner.operator_input({{{"turn", -0.3}, {"forward", 0.3}}, {{"line", true}}});
    runner.run(until);
  });
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

json summary_of(const fs::path& dir) {
  return json::parse(testing::read_text(dir / "summary.json"));
}

TEST(CliReplay, ARunWithLiveOperatorInputsReplaysIdentical) {
  const auto dir = testing::scratch_dir("replay-live") / "run";
  record_live_run(dir, 8 * kSecond);
  ASSERT_EQ(lines_of(testing::read_text(dir / "inputs.jsonl")).size(), 2u);
  const json summary = summary_of(dir);
  testing::Ran r = testing::run_formica({"replay", dir.string()});
  EXPECT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_EQ(r.out, "replay: identical (trajectory_hash " +
                       summary["trajectory_hash"].get<std::string>() + ", world_hash " +
                       summary["world_hash"].get<std::string>() + ")\n");
  EXPECT_EQ(testing::run_formica({"replay", "--quiet", dir.string()}).out, "");
}

TEST(CliReplay, TheReplaysOwnFolderHoldsTheSameRunAndTheSameInputs) {
  const auto scratch = testing::scratch_dir("replay-out");
  record_live_run(scratch / "run", 8 * kSecond);
  testing::Ran r = testing::run_formica(
      {"replay", (scratch / "run").string(), "--out", (scratch / "again").string()});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  for (const char* f : {"trajectory.csv", "obstacles.csv", "inputs.jsonl", "events.jsonl"}) {
    EXPECT_EQ(testing::read_text(scratch / "again" / f), testing::read_text(scratch / "run" / f))
        << f;
  }
  EXPECT_EQ(summary_of(scratch / "again")["trajectory_hash"],
            summary_of(scratch / "run")["trajectory_hash"]);
  // And it is itself a run that replays.
  EXPECT_EQ(testing::run_formica({"replay", (scratch / "again").string()}).code, cli::kExitOk);
  EXPECT_EQ(testing::run_formica(
                {"replay", (scratch / "run").string(), "--out", (scratch / "run").string()})
                .code,
            cli::kExitUsage);
}

TEST(CliReplay, ChangingOneInputsValueMakesTheReplayDifferAndSaysWhen) {
  const auto dir = testing::scratch_dir("replay-changed") / "run";
  record_live_run(dir, 8 * kSecond);
  auto lines = lines_of(testing::read_text(dir / "inputs.jsonl"));
  ASSERT_EQ(lines.size(), 2u);
  json first = json::parse(lines[0]);
  first["axes"]["turn"] = 0.51;
  {
    std::ofstream out(dir / "inputs.jsonl", std::ios::binary | std::ios::trunc);
    out << first.dump() << "\n" << lines[1] << "\n";
  }
  testing::Ran r = testing::run_formica({"replay", dir.string()});
  EXPECT_EQ(r.code, cli::kExitFailed) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("replay: differs: trajectory_hash "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(recorded " + summary_of(dir)["trajectory_hash"].get<std::string>() + ")"),
            std::string::npos)
      << r.err;
  // The first input took effect just after 2 s: the trajectory can differ no earlier.
  const size_t at = r.err.find("first differs at t = ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const double t = std::stod(r.err.substr(at + 21));
  EXPECT_GT(t, 2.0) << r.err;
  EXPECT_LE(t, 8.0) << r.err;
}

// The crate scenario into `dir` with a live edit of each kind, as the studio makes them: the
// leader's top speed at 2 s, then its diagram with a block halving the stick at 4 s.
void record_edited_run(const fs::path& dir) {
  record_crate_run(dir, [](sim::ScenarioRunner& runner, const sim::ScenarioSpec& spec) {
    runner.run(2 * kSecond);
    runner.edit_param(0, "speed", Value(0.25));
    runner.run(4 * kSecond);
    const std::string file = spec.robots[0].diagram;
    json d = json::parse(testing::read_text(file));
    d["blocks"].push_back(
        {{"id", "slow"}, {"type", "flow.calculate"}, {"params", {{"expression", "value * 0.5"}}}});
    for (auto& w : d["wires"]) {
      if (w["from"] == "stick.forward" && w["to"] == "pace.forward") w["to"] = "slow.in";
    }
    d["wires"].push_back({{"from", "slow.out"}, {"to", "pace.forward"}});
    runner.edit_diagram(0, file, d.dump(2));
    runner.run(6 * kSecond);
  });
}

TEST(CliReplay, ARunWithAParamEditAndADiagramEditReplaysIdentical) {
  const auto dir = testing::scratch_dir("replay-edits") / "run";
  record_edited_run(dir);
  auto lines = lines_of(testing::read_text(dir / "inputs.jsonl"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(json::parse(lines[0])["kind"], "param");
  EXPECT_EQ(json::parse(lines[1])["kind"], "diagram");
  testing::Ran r = testing::run_formica({"replay", dir.string()});
  EXPECT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_TRUE(r.out.starts_with("replay: identical (")) << r.out;
}

TEST(CliReplay, ChangingARecordedEditMakesTheReplayDiffer) {
  const auto scratch = testing::scratch_dir("replay-edits-changed");
  record_edited_run(scratch / "run");
  auto lines = lines_of(testing::read_text(scratch / "run" / "inputs.jsonl"));
  ASSERT_EQ(lines.size(), 2u);
  for (int which = 0; which < 2; ++which) {
    fs::remove_all(scratch / "copy");
    fs::copy(scratch / "run", scratch / "copy");
    json param = json::parse(lines[0]);
    json diagram = json::parse(lines[1]);
    if (which == 0) {
      param["value"] = 0.35;
    } else {
      const std::string text = diagram["text"];
      diagram["text"] = text.substr(0, text.find("value * 0.5")) + "value * 0.6" +
                        text.substr(text.find("value * 0.5") + 11);
    }
    std::ofstream(scratch / "copy" / "inputs.jsonl", std::ios::binary | std::ios::trunc)
        << param.dump() << "\n"
        << diagram.dump() << "\n";
    testing::Ran r = testing::run_formica({"replay", (scratch / "copy").string()});
    EXPECT_EQ(r.code, cli::kExitFailed) << which << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("replay: differs: trajectory_hash "), std::string::npos) << r.err;
  }
}

TEST(CliReplay, AFolderThatIsNotAFinishedRunExitsTwoAndNamesTheFile) {
  const auto scratch = testing::scratch_dir("replay-not-a-run");
  testing::Ran none = testing::run_formica({"replay", (scratch / "nothing").string()});
  EXPECT_EQ(none.code, cli::kExitUsage);
  EXPECT_NE(none.err.find("is not a folder"), std::string::npos) << none.err;

  record_live_run(scratch / "run", 3 * kSecond);
  struct Case {
    const char* file;
    std::string replaced_by;  // empty: removed
    const char* said;
  };
  const Case cases[] = {
      {"run.json", "", "it has no run.json"},
      {"run.json", "{\"format\": \"formica-run/9\"}", "is not formica-run/1"},
      {"summary.json", "", "it has no summary.json"},
      {"summary.json", "not json", "summary.json is not a JSON object"},
      {"inputs.jsonl", "", "it has no inputs.jsonl"},
      {"inputs.jsonl", "{\"t\": 1, \"kind\": \"operator\"}\n", "inputs.jsonl:1: no \"t_ns\""},
      {"inputs.jsonl", "{\"t_ns\": 100, \"kind\": \"param\"}\n", "inputs.jsonl:1: no \"robot\""},
  };
  for (const Case& c : cases) {
    const auto dir = scratch / "copy";
    fs::remove_all(dir);
    fs::copy(scratch / "run", dir);
    if (c.replaced_by.empty()) {
      fs::remove(dir / c.file);
    } else {
      std::ofstream(dir / c.file, std::ios::binary | std::ios::trunc) << c.replaced_by;
    }
    testing::Ran r = testing::run_formica({"replay", dir.string()});
    EXPECT_EQ(r.code, cli::kExitUsage) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.said), std::string::npos) << c.file << ": " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  }
}

TEST(CliReplay, ALiveScenarioRunWithNoInputsReplaysIdentical) {
  const auto dir = testing::scratch_dir("replay-drive") / "run";
  testing::Ran run = testing::run_formica(
      {"run", "diagrams/scenarios/drive.scenario.json", "--duration", "3", "--out", dir.string()});
  ASSERT_EQ(run.code, cli::kExitOk) << run.err;
  EXPECT_EQ(testing::read_text(dir / "inputs.jsonl"), "");
  testing::Ran r = testing::run_formica({"replay", dir.string()});
  EXPECT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_TRUE(r.out.starts_with("replay: identical (")) << r.out;
}

TEST(CliReplay, AStoppedRunReplaysToTheTimeItReached) {
  const auto dir = testing::scratch_dir("replay-stopped") / "run";
  record_live_run(dir, 4500 * kMillisecond);
  const json summary = summary_of(dir);
  ASSERT_EQ(summary["stopped_early"], true);
  ASSERT_DOUBLE_EQ(summary["duration"].get<double>(), 4.5);
  testing::Ran r =
      testing::run_formica({"replay", dir.string(), "--out", (dir / "again").string()});
  EXPECT_EQ(r.code, cli::kExitOk) << r.err;
  const json again = summary_of(dir / "again");
  EXPECT_EQ(again["duration"], summary["duration"]);
  EXPECT_EQ(again["stopped_early"], true);
}

TEST(CliReplay, TheRunsOverridesAreRecordedAndReplayed) {
  const auto dir = testing::scratch_dir("replay-overrides") / "run";
  testing::Ran run = testing::run_formica({"run", "diagrams/scenarios/wander.scenario.json",
                                           "--param", "r1.cruise=0.3", "--seed", "5", "--duration",
                                           "2", "--out", dir.string()});
  ASSERT_EQ(run.code, cli::kExitOk) << run.err;
  const json recorded = json::parse(testing::read_text(dir / "run.json"));
  EXPECT_EQ(recorded["overrides"],
            json({{"params", {"r1.cruise=0.3"}}, {"seed", 5}, {"duration", 2.0}}));
  EXPECT_EQ(recorded["seed"], 5);
  EXPECT_EQ(recorded["duration_ns"], 2 * kSecond);
  EXPECT_EQ(recorded["file"], "diagrams/scenarios/wander.scenario.json");
  EXPECT_TRUE(fs::path(recorded["file_absolute"].get<std::string>()).is_absolute());
  EXPECT_EQ(recorded["operator"], nullptr);
  // From another folder: the absolute path finds the scenario.
  testing::Ran r = testing::run_line({"replay", dir.string()});
  EXPECT_EQ(r.code, cli::kExitOk) << r.err;
  // Without the override the run is another one: a replay that dropped it would differ.
  testing::Ran plain = testing::run_formica({"run", "diagrams/scenarios/wander.scenario.json",
                                             "--seed", "5", "--duration", "2", "--quiet", "--out",
                                             (dir.parent_path() / "plain").string()});
  ASSERT_EQ(plain.code, cli::kExitOk);
  EXPECT_NE(summary_of(dir.parent_path() / "plain")["trajectory_hash"],
            summary_of(dir)["trajectory_hash"]);
}

TEST(CliRunScenario, RecordLaserWritesEveryTenthScanOfEachRobot) {
  const auto dir = testing::scratch_dir("record-laser") / "run";
  testing::Ran r =
      testing::run_formica({"run", "diagrams/scenarios/wander.scenario.json", "--duration", "5",
                            "--record", "laser", "--out", dir.string()});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_NE(r.out.find("laser.jsonl"), std::string::npos) << r.out;
  // 21 scans a robot from 0 to 5 s every 250 ms: the 1st, 11th and 21st of each.
  const auto lines = lines_of(testing::read_text(dir / "laser.jsonl"));
  const size_t robots = summary_of(dir)["robots"].get<size_t>();
  ASSERT_EQ(lines.size(), 3 * robots);
  std::map<std::string, std::vector<double>> times;
  for (const auto& line : lines) {
    const json scan = json::parse(line);
    times[scan["robot"]].push_back(scan["t"].get<double>());
    EXPECT_EQ(scan["ranges"].size(), 361u);
    EXPECT_TRUE(scan["ranges"][0].is_number_integer());
  }
  ASSERT_EQ(times.size(), robots);
  for (const auto& [robot, ts] : times) {
    EXPECT_EQ(ts, (std::vector<double>{0.0, 2.5, 5.0})) << robot;
  }
  // A later run without --record leaves no scans of this one behind.
  ASSERT_EQ(testing::run_formica({"run", "diagrams/scenarios/wander.scenario.json", "--duration",
                                  "1", "--quiet", "--out", dir.string()})
                .code,
            cli::kExitOk);
  EXPECT_FALSE(fs::exists(dir / "laser.jsonl"));
}

TEST(CliRunScenario, RecordIsRefusedWithoutOutOrForADiagramOrForSomethingUnknown) {
  testing::Ran no_out =
      testing::run_line({"run", "diagrams/scenarios/wander.scenario.json", "--record", "laser"});
  EXPECT_EQ(no_out.code, cli::kExitUsage);
  EXPECT_NE(no_out.err.find("--record needs --out DIR"), std::string::npos) << no_out.err;
  testing::Ran diagram =
      testing::run_line({"run", "diagrams/examples/counter.diagram.json", "--record", "laser"});
  EXPECT_EQ(diagram.code, cli::kExitUsage);
  EXPECT_NE(diagram.err.find("--record is for scenarios"), std::string::npos) << diagram.err;
  testing::Ran unknown = testing::run_line(
      {"run", "diagrams/scenarios/wander.scenario.json", "--record", "sonar", "--out", "x"});
  EXPECT_EQ(unknown.code, cli::kExitUsage);
  EXPECT_NE(unknown.err.find("'sonar' is not one of laser"), std::string::npos) << unknown.err;
}

TEST(CliRunScenario, EveryRunFolderHasRunJsonInputsAndObstacles) {
  const auto dir = testing::scratch_dir("run-folder") / "run";
  testing::Ran r = testing::run_formica(
      {"run", "diagrams/scenarios/paper.scenario.json", "--duration", "1", "--out", dir.string()});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  for (const char* f : {"run.json", "trajectory.csv", "obstacles.csv", "events.jsonl",
                        "inputs.jsonl", "summary.json", "trajectory.svg"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_NE(r.out.find(f), std::string::npos) << f << " not in: " << r.out;
  }
  // A timeline is part of the scenario file, not an input.
  EXPECT_EQ(testing::read_text(dir / "inputs.jsonl"), "");
  const json run = json::parse(testing::read_text(dir / "run.json"));
  EXPECT_EQ(run["operator"], json({{"robot", "leader"}, {"live", false}}));
  EXPECT_EQ(run["robots"].size(), 4u);
  EXPECT_EQ(run["obstacles"].size(), 2u);
}

}  // namespace
}  // namespace formica
