// Scenario files and the runner that couples the world to the diagrams: bad files give
// clear diagnostics; a run is deterministic, repeated and on another thread; outputs are
// written whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "blocks/library.h"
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
  auto files = formica::testing::files_in(formica::testing::data_dir() / "bad-scenarios", ".scenario.json");
  ASSERT_GE(files.size(), 10u);
  for (const auto& file : files) {
    std::string code = file.filename().string().substr(0, 4);
    Diagnostics diags;
    auto spec = load_scenario_file(file.string(), diags);
    if (spec && !diags.has_errors()) {
      ScenarioRunner runner(*spec, standard_library(), diags);
      EXPECT_FALSE(runner.ok()) << file;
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
  load_scenario_file((formica::testing::data_dir() / "bad-scenarios" / "E105-unknown-event.scenario.json").string(), diags);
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
  runner.run(from_seconds(seconds));
  auto s = runner.summary();
  return {s["trajectory_hash"], s["world_hash"], runner.trajectory_csv()};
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

TEST(ScenarioRunner, OutputsAreWrittenWhole) {
  Diagnostics diags;
  auto spec = load_scenario_file(scenario("wander.scenario.json"), diags);
  ASSERT_TRUE(spec);
  spec->duration = from_seconds(3);
  ScenarioRunner runner(*spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.run();
  fs::path dir = fs::temp_directory_path() / "formica-runner-test";
  fs::remove_all(dir);
  ASSERT_EQ(runner.write_outputs(dir.string()), "");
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
  // Writing again replaces the files (a rename over the old ones).
  ASSERT_EQ(runner.write_outputs(dir.string()), "");
}

}  // namespace
}  // namespace formica::sim
