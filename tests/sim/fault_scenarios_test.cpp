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
#include "sim/run_sink.h"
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

// While its front segment is jammed, the leader drives on by its laser into a crate too low
// for the laser (0.1 m; the laser is at 0.2 m) that meets the ring's left side: that segment
// is still felt, so the leader stops at the contact, as it would with a sound ring. With the
// ring read as one switch the jam would deafen it, and it would push on into the crate.
TEST(FaultScenario, AJammedSegmentLeavesTheOtherSegmentsFelt) {
  const fs::path file = scenarios() / "bumper-stuck.scenario.json";
  const std::string text = replaced(read_text(file), R"("obstacles": [])",
                                    R"("obstacles": [{"name": "low crate", "length": 0.4,
      "width": 0.4, "height": 0.1, "pose": {"x": 0.3, "z": 9.0}}])");
  Diagnostics diags;
  auto spec = load_scenario_text(text, file.string(), diags);
  ASSERT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  ScenarioRunner runner(*spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  MemorySink run;
  runner.add_sink(run);
  runner.run();
  runner.finish();
  auto first = [&](auto&& matches) -> const RunEvent* {
    for (const auto& e : run.events) {
      if (e.json.value("robot", "") == "leader" && matches(e)) return &e;
    }
    return nullptr;
  };
  const RunEvent* jammed = first([](const RunEvent& e) {
    return e.json.value("message", "").find("jammed: going on by the laser") != std::string::npos;
  });
  ASSERT_TRUE(jammed) << run.events_jsonl();
  const Time since = jammed->t;
  const RunEvent* side = first([&](const RunEvent& e) {
    return e.kind() == "bumper_pressed" && e.json.value("segment", -1) != 2 && e.t >= since;
  });
  ASSERT_TRUE(side) << "the leader never met the crate\n" << run.events_jsonl();
  const RunEvent* stopped = first([&](const RunEvent& e) {
    return e.json.value("message", "") == "safety: stopped by the bumper" && e.t >= side->t;
  });
  ASSERT_TRUE(stopped) << "the contact on segment " << side->json.value("segment", -1)
                       << " was not felt\n"
                       << run.events_jsonl();
  EXPECT_LE(to_seconds(stopped->t - side->t), 0.2) << run.events_jsonl();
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
