// The formation survives each world fault (diagrams/scenarios/*.scenario.json, docs/world.md
// "Faults"): PaperScenarioExpect.MeetsItsExpectations runs every fault scenario and checks its
// "expect". The tests here break the behaviour each scenario stands for, by a parameter or an
// edited part, and check that the same expectations then fail: they are not met by chance.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "blocks/library.h"
#include "engine/json/json_source.h"
#include "sim/expectations.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;

fs::path scenarios() {
  return formica::testing::source_dir() / "diagrams" / "scenarios";
}
fs::path parts() {
  return formica::testing::source_dir() / "diagrams" / "parts";
}

std::string read_text(const fs::path& path) {
  Diagnostics diags;
  auto text = read_json_text(path.string(), diags);
  EXPECT_TRUE(text) << path;
  return text ? std::string(*text) : std::string();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using Change = std::function<void(ScenarioSpec&)>;
using Edit = std::function<void(ScenarioRunner&)>;

// The names of the expectations a run of `file` fails, after `change` to its spec and `edit`
// to its robots' diagrams.
std::vector<std::string> failed(const std::string& file, const Change& change = {},
                                const Edit& edit = {}) {
  Diagnostics diags;
  auto spec = load_scenario_file((scenarios() / file).string(), diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  if (!spec) return {"(no scenario)"};
  if (change) change(*spec);
  ScenarioRunner runner(*spec, standard_library(), diags);
  EXPECT_TRUE(runner.ok()) << format_diagnostics(diags);
  if (!runner.ok()) return {"(did not build)"};
  ExpectationSink measure(runner.spec());
  runner.add_sink(measure);
  if (edit) edit(runner);
  runner.run();
  runner.finish();
  std::vector<std::string> out;
  for (const auto& r : check_expectations(runner.spec().expect, measure.measures())) {
    if (!r.passed && !r.skipped) out.push_back(r.text());
  }
  return out;
}

bool any_contains(const std::vector<std::string>& list, const std::string& text) {
  return std::any_of(list.begin(), list.end(),
                     [&](const std::string& s) { return s.find(text) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += "\n  " + s;
  return out;
}

// Every robot's dead reckoning holding the last fix through a dropout instead of moving it
// by the odometry: what a robot without odometry would do.
void without_dead_reckoning(ScenarioRunner& runner) {
  const fs::path part = parts() / "dead_reckoning.diagram.json";
  const std::string text =
      replaced(read_text(part), "{x: odo.x + state.offset.x, z: odo.z + state.offset.z}",
               "{x: state.last.fx, z: state.last.fz}");
  for (int r : runner.robots_using(part.string())) {
    try {
      runner.edit_diagram(r, part.string(), text);
    } catch (const EditRefused& e) {
      ADD_FAILURE() << e.what() << "\n" << format_diagnostics(e.diagnostics());
    }
  }
}

TEST(FaultScenario, GpsDropoutFailsWithoutDeadReckoning) {
  const auto fails = failed("gps-dropout.scenario.json", {}, without_dead_reckoning);
  EXPECT_TRUE(any_contains(fails, "during 26-31 s max_formation_error of f1")) << joined(fails);
  EXPECT_TRUE(any_contains(fails, "during 33-38 s max_formation_error")) << joined(fails);
}

TEST(FaultScenario, RadioLossFailsWhenTheFollowerNeverHolds) {
  const auto fails = failed("radio-loss.scenario.json", [](ScenarioSpec& s) {
    for (auto& r : s.robots) {
      if (r.def.name == "f3") r.params["radio_hold"] = Value(1000.0);
    }
  });
  EXPECT_TRUE(any_contains(fails, "during 23-28 s max_speed of f3")) << joined(fails);
}

TEST(FaultScenario, RadioLossFailsWhenTheFollowerNeverReLinks) {
  const auto fails = failed("radio-loss.scenario.json", [](ScenarioSpec& s) {
    // The link never comes back: f3 stays on the leader and never hears f2 again.
    std::erase_if(s.events, [](const ScenarioEvent& e) {
      return e.kind == EventKind::RadioRestore && !e.with.empty();
    });
  });
  EXPECT_TRUE(any_contains(fails, "master 2 heard again")) << joined(fails);
}

TEST(FaultScenario, LaserFailureFailsWhenTheLeaderDoesNotNotice) {
  const auto fails = failed("laser-failure.scenario.json", {}, [](ScenarioRunner& runner) {
    const fs::path health = parts() / "laser_health.diagram.json";
    const std::string text =
        replaced(read_text(health), R"("expression": "true")", R"("expression": "false")");
    for (int r : runner.robots_using(health.string())) {
      runner.edit_diagram(r, health.string(), text);
    }
  });
  EXPECT_TRUE(any_contains(fails, "during 11-20 s max_speed")) << joined(fails);
  EXPECT_TRUE(any_contains(fails, "laser failed")) << joined(fails);
}

// The leader's bumper test never starts: a jammed bumper stops it for good, as the paper's
// "stop and wait" alone would.
TEST(FaultScenario, BumperStuckFailsWithoutTheBumperTest) {
  const auto fails = failed("bumper-stuck.scenario.json", {}, [](ScenarioRunner& runner) {
    const fs::path jam = parts() / "bumper_jam.diagram.json";
    const std::string text =
        replaced(read_text(jam), R"("jam_time": {"type": "number", "default": 3.0)",
                 R"("jam_time": {"type": "number", "default": 1000.0)");
    for (int r : runner.robots_using(jam.string())) runner.edit_diagram(r, jam.string(), text);
  });
  EXPECT_TRUE(any_contains(fails, "min_travel")) << joined(fails);
  EXPECT_TRUE(any_contains(fails, "jammed: going on by the laser")) << joined(fails);
}

// A bumper that never frees: the leader goes on by its laser all the same; only the line
// of its freeing is missing.
TEST(FaultScenario, BumperStuckForGoodStillLetsTheFormationGoOn) {
  const auto fails = failed("bumper-stuck.scenario.json", [](ScenarioSpec& s) {
    std::erase_if(s.events,
                  [](const ScenarioEvent& e) { return e.kind == EventKind::BumperRelease; });
  });
  ASSERT_EQ(fails.size(), 1u) << joined(fails);
  EXPECT_TRUE(any_contains(fails, "free again, trusted")) << joined(fails);
}

TEST(FaultScenario, DriveHangFailsWhenTheDriveStillAnswers) {
  const auto fails = failed("drive-hang.scenario.json", [](ScenarioSpec& s) {
    for (auto& e : s.events) {
      if (e.kind == EventKind::DriveHang) e.kind = EventKind::DriveResume;
    }
  });
  EXPECT_TRUE(any_contains(fails, "max_speed of f2")) << joined(fails);
  EXPECT_TRUE(any_contains(fails, "no_response")) << joined(fails);
}

}  // namespace
}  // namespace formica::sim
