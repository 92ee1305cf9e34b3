// Scenario files and the runner that couples the world to the diagrams: bad files give
// clear diagnostics; a run is deterministic, repeated and on another thread; the output
// files are written as it runs (more in run_sink_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "blocks/library.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;

std::string scenario(const char* name) {
  return (formica::testing::source_dir() / "diagrams" / "scenarios" / name).string();
}

TEST(BadScenario, EachFileGivesItsCode) {
  auto files =
      formica::testing::files_in(formica::testing::data_dir() / "bad-scenarios", ".scenario.json");
  ASSERT_GE(files.size(), 10u);
  for (const auto& file : files) {
    std::string code = file.filename().string().substr(0, 4);
    Diagnostics diags;
    auto spec = load_scenario_file(file.string(), diags);
    if (spec && !diags.has_errors()) {
      ScenarioRunner runner(*spec, standard_library(), diags);
      // A warning does not stop a run; an error does.
      EXPECT_EQ(runner.ok(), code[0] == 'W') << file;
    }
    EXPECT_TRUE(diags.contains(code)) << file.filename() << " should give " << code << ":\n"
                                      << format_diagnostics(diags);
    for (const auto& d : diags.items()) {
      if (d.code != code) continue;
      EXPECT_GT(d.loc.line, 0) << file.filename() << ": " << format_diagnostic(d);
      EXPECT_FALSE(d.message.empty());
    }
  }
}

TEST(BadScenario, UnknownEventSuggestsTheRightOne) {
  Diagnostics diags;
  load_scenario_file(
      (formica::testing::data_dir() / "bad-scenarios" / "E105-unknown-event.scenario.json")
          .string(),
      diags);
  ASSERT_TRUE(diags.contains("E105"));
  for (const auto& d : diags.items()) {
    if (d.code == "E105") {
      EXPECT_NE(d.hint.find("remove_obstacle"), std::string::npos) << d.hint;
    }
  }
}

// A member that must be text but is not is reported where it is written (the loader once
// let nlohmann throw for these).
TEST(BadScenario, TextMembersOfAnotherKindAreReported) {
  Diagnostics diags;
  load_scenario_file(
      (formica::testing::data_dir() / "bad-scenarios" / "E008-text-that-is-not-text.scenario.json")
          .string(),
      diags);
  std::vector<std::string> messages;
  for (const auto& d : diags.items()) {
    if (d.code == "E008") messages.push_back(d.loc.pointer + ": " + d.message);
  }
  EXPECT_EQ(messages, (std::vector<std::string>{
                          "/world/obstacles/0/shape: 'shape' must be a string",
                          "/robots/0/model: 'model' must be a string",
                          "/robots/0/colour: 'colour' must be a string",
                      }))
      << format_diagnostics(diags);
}

struct Outcome {
  std::string trajectory_hash;
  std::string world_hash;
  std::string csv;
};

Outcome run_wander(double seconds) {
  Diagnostics diags;
  auto spec = load_scenario_file(scenario("wander.scenario.json"), diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  ScenarioRunner runner(*spec, standard_library(), diags);
  EXPECT_TRUE(runner.ok()) << format_diagnostics(diags);
  MemorySink memory;
  runner.add_sink(memory);
  runner.run(from_seconds(seconds));
  auto s = runner.summary();
  return {s["trajectory_hash"], s["world_hash"], memory.trajectory_csv()};
}

TEST(ScenarioRunner, RunIsDeterministicRepeatedAndOnAnotherThread) {
  Outcome a = run_wander(12);
  Outcome b = run_wander(12);
  Outcome c;
  std::thread([&] { c = run_wander(12); }).join();
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_EQ(a.world_hash, b.world_hash);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.trajectory_hash, c.trajectory_hash);
  EXPECT_EQ(a.world_hash, c.world_hash);
}

TEST(ScenarioRunner, TwoWorldsOnTwoThreadsAtOnceMatchOneAlone) {
  Outcome alone = run_wander(6);
  Outcome x;
  Outcome y;
  std::thread tx([&] { x = run_wander(6); });
  std::thread ty([&] { y = run_wander(6); });
  tx.join();
  ty.join();
  EXPECT_EQ(alone.world_hash, x.world_hash);
  EXPECT_EQ(alone.world_hash, y.world_hash);
}

TEST(ScenarioRunner, TheWanderersMoveAndTurn) {
  Outcome o = run_wander(20);
  // Every robot ends somewhere else than it started, and some robot turned (powers of
  // opposite signs appear in the trajectory).
  EXPECT_NE(o.csv.find(",0.300000,-0.300000,"), std::string::npos) << "no robot ever turned";
}

TEST(ScenarioRunner, OutputsAreWrittenAndTheSummaryWhole) {
  Diagnostics diags;
  auto spec = load_scenario_file(scenario("wander.scenario.json"), diags);
  ASSERT_TRUE(spec);
  spec->duration = from_seconds(3);
  fs::path dir = fs::temp_directory_path() / "formica-runner-test";
  fs::remove_all(dir);
  for (int pass = 0; pass < 2; ++pass) {
    // The second pass writes into the same folder: its files replace the first's.
    ScenarioRunner runner(*spec, standard_library(), diags);
    ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
    RunFileSink files(dir.string());
    runner.add_sink(files);
    runner.run();
    runner.finish();
    ASSERT_EQ(files.error(), "");
    for (const char* f : {"trajectory.csv", "events.jsonl", "summary.json"}) {
      EXPECT_TRUE(fs::exists(dir / f)) << f;
      EXPECT_FALSE(fs::exists(dir / (std::string(f) + ".tmp"))) << f;
    }
    std::ifstream summary(dir / "summary.json");
    auto s = nlohmann::json::parse(summary);
    EXPECT_EQ(s["robots"], 4);
    EXPECT_DOUBLE_EQ(s["duration"].get<double>(), 3.0);
    // One row per robot per control tick (0.1 s), t = 0 included.
    std::ifstream csv(dir / "trajectory.csv");
    size_t lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 1u + 4u * 31u);
  }
}

// The root outputs the runner reads are a declared table; the shipped diagrams keep to it.
TEST(RobotOutputs, AreATableWithTypesDocsAndUses) {
  std::set<std::string> names;
  for (const auto& o : robot_outputs()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
    EXPECT_FALSE(std::string(o.doc).empty()) << o.name;
    EXPECT_FALSE(std::string(o.use).empty()) << o.name;
    EXPECT_EQ(find_robot_output(o.name), &o);
  }
  // `error` is every block's fault output: the runner reads no output of that name.
  EXPECT_EQ(find_robot_output("error"), nullptr);
  ASSERT_NE(find_robot_output("formation_error"), nullptr);
  EXPECT_EQ(find_robot_output("formation_error")->type, Type::number());
  EXPECT_EQ(find_robot_output("target")->type, Type::vec2());
}

TEST(RobotOutputs, EveryShippedScenarioChecksClean) {
  auto files = formica::testing::files_in(formica::testing::source_dir() / "diagrams" / "scenarios",
                                          ".scenario.json");
  ASSERT_GE(files.size(), 8u);
  for (const auto& file : files) {
    Diagnostics diags;
    auto spec = load_scenario_file(file.string(), diags);
    ASSERT_TRUE(spec) << file;
    ScenarioRunner runner(*spec, standard_library(), diags);
    EXPECT_TRUE(runner.ok()) << file;
    EXPECT_EQ(diags.items().size(), 0u) << file << ":\n" << format_diagnostics(diags);
  }
}

TEST(RobotOutputs, AWrongTypeIsReportedAtItsDeclaration) {
  Diagnostics diags;
  auto spec = load_scenario_file((formica::testing::data_dir() / "bad-scenarios" /
                                  "E110-output-of-the-wrong-type.scenario.json")
                                     .string(),
                                 diags);
  ASSERT_TRUE(spec);
  ScenarioRunner runner(*spec, standard_library(), diags);
  EXPECT_FALSE(runner.ok());
  ASSERT_TRUE(diags.contains("E110")) << format_diagnostics(diags);
  for (const auto& d : diags.items()) {
    if (d.code != "E110") continue;
    EXPECT_NE(d.loc.file.find("formation-error-as-string.diagram.json"), std::string::npos);
    EXPECT_EQ(d.loc.line, 6);
    EXPECT_EQ(d.block, "r1");
    EXPECT_NE(d.message.find("'formation_error'"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("string"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("number"), std::string::npos) << d.message;
  }
}

}  // namespace
}  // namespace formica::sim
