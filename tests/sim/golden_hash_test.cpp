// Golden hashes of whole multi-robot runs (issue 4; docs/world.md, "Determinism and
// threads"): the exact bits of every trajectory row (time, pose, wheel powers) and of the
// final world state, against constants kept in this file, for runs on the main thread, on
// another thread, and on two and on eight threads at once. The run-to-run and thread-to-thread
// tests (Determinism.*, ScenarioRunner.RunIsDeterministic...) say a run repeats; these say it still
// gives the very numbers it gave when the constants were written, in every build (RelWithDebInfo
// and the ASan/UBSan one alike).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "blocks/library.h"
#include "sim/layouts.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

struct Golden {
  const char* scenario;  // in diagrams/scenarios/
  const char* trajectory_hash;
  const char* world_hash;
};

// The flagship (formations, radio, operator timeline), a bumper stop that pushes a crate
// (contacts, a movable body) and noisy GPS through Kalman filters (seeded noise).
// Issue 15 moved all three on purpose: the liveness of docs/paper.md (parts/way_out, the
// leader pacing itself by its followers' lag and its turn, follow_law backing up only onto a
// target that stands still, a safety path 0.25 m either side, noisy-gps-kalman's min_share),
// then the look-out that knows its followers and parts/keep_apart (seed 9 of the layouts),
// then parts/bumper_jam (f1 of the bumper scenario backs off to test its bumper).
constexpr Golden kGolden[] = {
    {"paper.scenario.json", "fb7d1f8f5ae50e3c", "ed1efbb4e6426c72"},
    {"bumper.scenario.json", "f225a53ba629c50f", "20955f63e561cbec"},
    {"noisy-gps-kalman.scenario.json", "765aabc2b4a2a1de", "752eff048d1c708c"},
};

struct Hashes {
  std::string trajectory;
  std::string world;
};

// A scenario's text and where it lies (beside the shipped scenarios, whose diagrams it names).
Hashes run_text(const std::string& text, const std::string& file) {
  Diagnostics diags;
  auto spec = load_scenario_text(text, file, diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  if (!spec) return {};
  ScenarioRunner runner(*spec, standard_library(), diags);
  EXPECT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.run();
  const auto s = runner.summary();
  return {s["trajectory_hash"], s["world_hash"]};
}

std::string scenario_path(const std::string& name) {
  return (formica::testing::source_dir() / "diagrams" / "scenarios" / name).string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Hashes run(const char* name) {
  const std::string file = scenario_path(name);
  return run_text(read_file(file), file);
}

void expect_golden(const Golden& g, const Hashes& got, const char* where) {
  const std::string how =
      std::string("\n") + g.scenario + " " + where + ": trajectory " + got.trajectory + ", world " +
      got.world + ".\nIf you changed physics, sensors, blocks, the runner, a " +
      "diagram or this scenario on purpose, check the run still tells its story (formica run " +
      "diagrams/scenarios/" + g.scenario + " --out DIR; tests/sim/paper_scenarios_test.cpp), " +
      "then put these two hashes into kGolden in tests/sim/golden_hash_test.cpp and say why " +
      "in the commit. If you did not, runs are no longer reproducible: find what changed " +
      "(an unordered container, an unseeded or shared random source, uninitialised memory, " +
      "a different compiler or libm).";
  EXPECT_EQ(got.trajectory, g.trajectory_hash) << how;
  EXPECT_EQ(got.world, g.world_hash) << how;
}

TEST(GoldenHash, WholeRunsGiveTheStoredHashes) {
  for (const Golden& g : kGolden) expect_golden(g, run(g.scenario), "on the main thread");
}

TEST(GoldenHash, TheFlagshipGivesTheStoredHashesRepeatedAndOnTwoThreadsAtOnce) {
  const Golden& g = kGolden[0];
  expect_golden(g, run(g.scenario), "repeated");
  Hashes a;
  Hashes b;
  std::thread ta([&] { a = run(g.scenario); });
  std::thread tb([&] { b = run(g.scenario); });
  ta.join();
  tb.join();
  expect_golden(g, a, "on thread A of two");
  expect_golden(g, b, "on thread B of two");
}

// Eight runs at once, each golden scenario on several threads: nothing is shared between
// worlds that could make one run's numbers depend on another's.
TEST(GoldenHash, EightRunsAtOnceGiveTheStoredHashes) {
  constexpr size_t kThreads = 8;
  std::vector<Hashes> got(kThreads);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] { got[i] = run(kGolden[i % std::size(kGolden)].scenario); });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < kThreads; ++i) {
    const std::string where = "on thread " + std::to_string(i + 1) + " of 8";
    expect_golden(kGolden[i % std::size(kGolden)], got[i], where.c_str());
  }
}

// The fault scenarios and two of the property test's layouts (issue 15) have no stored
// hashes (they change with the diagrams); each must give the same hashes on one thread and
// eight at once, in every build, the sanitizer one included.
TEST(GoldenHash, FaultsAndLayoutsGiveTheSameHashesAloneAndEightAtOnce) {
  std::vector<std::pair<std::string, std::string>> runs;  // text, path
  for (const char* name :
       {"gps-dropout.scenario.json", "radio-loss.scenario.json", "laser-failure.scenario.json",
        "bumper-stuck.scenario.json", "wheel-slip.scenario.json", "drive-hang.scenario.json"}) {
    runs.emplace_back(read_file(scenario_path(name)), scenario_path(name));
  }
  for (uint64_t seed : {3u, 17u}) {
    runs.emplace_back(random_layout(seed, {}).dump(2),
                      scenario_path("layout-" + std::to_string(seed) + ".scenario.json"));
  }
  std::vector<Hashes> alone;
  for (const auto& [text, path] : runs) alone.push_back(run_text(text, path));
  std::vector<Hashes> together(runs.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < runs.size(); ++i) {
    threads.emplace_back([&, i] { together[i] = run_text(runs[i].first, runs[i].second); });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_FALSE(alone[i].trajectory.empty()) << runs[i].second;
    EXPECT_EQ(together[i].trajectory, alone[i].trajectory) << runs[i].second;
    EXPECT_EQ(together[i].world, alone[i].world) << runs[i].second;
  }
}

}  // namespace
}  // namespace formica::sim
