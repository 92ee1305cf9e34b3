// Waves one at a time (ScenarioRunner::step_wave, set_wave_watch) and breakpoints on wires
// (sim/breakpoints.h). A run stepped wave by wave, or stopped between waves and resumed, is
// the run itself: the same hashes. A breakpoint stops at the wave the trace of a plain run
// shows its condition first holding.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "blocks/library.h"
#include "engine/compile/wire_probe.h"
#include "engine/load/loader.h"
#include "sim/breakpoints.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

const ScenarioSpec& paper() {
  static const ScenarioSpec spec = [] {
    Diagnostics diags;
    auto s = load_scenario_file(
        (formica::testing::source_dir() / "diagrams/scenarios/paper.scenario.json").string(),
        diags);
    EXPECT_TRUE(s && !diags.has_errors()) << format_diagnostics(diags);
    return s ? *s : ScenarioSpec{};
  }();
  return spec;
}

struct PaperRun {
  Diagnostics diags;
  ScenarioRunner runner{paper(), standard_library(), diags};
};

std::pair<std::string, std::string> hashes(const ScenarioRunner& r) {
  const auto s = r.summary();
  return {s["trajectory_hash"], s["world_hash"]};
}

constexpr Time kTwo = 2 * kSecond;

TEST(WaveStepping, WaveByWaveGivesTheUninterruptedRun) {
  PaperRun plain;
  ASSERT_TRUE(plain.runner.ok()) << format_diagnostics(plain.diags);
  plain.runner.run(kTwo);

  PaperRun stepped;
  uint64_t waves = 0;
  Instant last;
  while (true) {
    const auto w = stepped.runner.step_wave();
    ASSERT_TRUE(w);
    ++waves;
    EXPECT_GE(w->at, last) << "waves in time order";
    last = w->at;
    EXPECT_EQ(w->wave, stepped.runner.runtime().waves());
    EXPECT_EQ(stepped.runner.spec().robots[static_cast<size_t>(w->robot)].def.name,
              stepped.runner.runtime().instance(w->instance).name);
    EXPECT_LE(w->at.t, stepped.runner.world().now()) << "the world stepped first";
    const auto next = stepped.runner.runtime().next_event();
    if (stepped.runner.world().now() >= kTwo && (!next || next->t > kTwo)) break;
  }
  stepped.runner.run(kTwo);  // the rows of the 2 s step
  EXPECT_FALSE(stepped.runner.mid_step());
  EXPECT_EQ(waves, plain.runner.runtime().waves());
  EXPECT_EQ(stepped.runner.runtime().waves(), plain.runner.runtime().waves());
  EXPECT_EQ(stepped.runner.rows_recorded(), plain.runner.rows_recorded());
  EXPECT_EQ(hashes(stepped.runner), hashes(plain.runner));
}

TEST(WaveStepping, AWatchStopsBetweenWavesAndTheRunGoesOnAsIfUninterrupted) {
  PaperRun plain;
  plain.runner.run(kTwo);
  PaperRun watched;
  uint64_t seen = 0;
  watched.runner.set_wave_watch([&](InstanceId) { return ++seen % 97 == 0; });
  int stops = 0;
  bool mid_step = false;
  do {
    watched.runner.run(kTwo);
    stops += watched.runner.watch_hit();
    mid_step |= watched.runner.watch_hit() && watched.runner.mid_step();
  } while (watched.runner.watch_hit());
  EXPECT_EQ(seen, plain.runner.runtime().waves()) << "the watch saw every wave";
  EXPECT_EQ(stops, static_cast<int>(seen / 97));
  EXPECT_TRUE(mid_step) << "some stop fell between two waves of one physics step";
  EXPECT_EQ(hashes(watched.runner), hashes(plain.runner));
  watched.runner.set_wave_watch(nullptr);
  watched.runner.run(4 * kSecond);
  plain.runner.run(4 * kSecond);
  EXPECT_EQ(hashes(watched.runner), hashes(plain.runner)) << "and on, without a watch";
}

// The first emission of a robot's port in a plain (traced) run for which `hit(before, now)`
// holds; `before` is the port's previous emission, or nothing.
struct FirstEmission : TraceSink {
  std::string instance, block, port;
  std::function<bool(const Value* before, const Value& now)> hit;
  std::optional<Value> before;
  std::optional<Instant> at;
  uint64_t wave = 0;
  void record(const TraceRecord& r) override {
    if (at || r.instance != instance || r.block != block || r.port != port) return;
    if (hit(before ? &*before : nullptr, r.value)) {
      at = r.at;
      wave = r.wave;
    }
    before = r.value;
  }
};

void trace_until_found(FirstEmission& first) {
  PaperRun plain;
  plain.runner.runtime().set_trace(&first);
  while (!first.at && plain.runner.world().now() < paper().duration) {
    plain.runner.run(plain.runner.world().now() + kSecond);
  }
  plain.runner.runtime().set_trace(nullptr);
  ASSERT_TRUE(first.at) << first.block << "." << first.port << " never hit";
}

TEST(Breakpoints, BecomesTrueStopsAtTheFirstWaveTheLeaderSeesTheObstacle) {
  FirstEmission first;
  first.instance = "leader";
  first.block = "look/corridor";
  first.port = "ahead";
  first.hit = [](const Value* before, const Value& now) {
    return now.as_bool() && !(before && before->as_bool());
  };
  trace_until_found(first);

  PaperRun run;
  Breakpoints breakpoints(run.runner);
  EXPECT_FALSE(run.runner.has_wave_watch()) << "no breakpoints: the fast path";
  breakpoints.add({"leader", "look.ahead", BreakCondition::BecomesTrue, {}});
  EXPECT_TRUE(run.runner.has_wave_watch());
  run.runner.run();
  ASSERT_TRUE(run.runner.watch_hit());
  ASSERT_TRUE(breakpoints.hit());
  const BreakpointHit& hit = *breakpoints.hit();
  std::printf("look.ahead becomes true at %.6f s (microstep %u), wave %llu\n", to_seconds(hit.at.t),
              hit.at.microstep, static_cast<unsigned long long>(hit.wave));
  EXPECT_EQ(hit.at, *first.at);
  EXPECT_EQ(hit.wave, first.wave);
  EXPECT_EQ(run.runner.runtime().waves(), first.wave) << "stopped at the end of that wave";
  EXPECT_EQ(hit.value, Value(true));
  EXPECT_EQ(hit.wires["look.ahead"], true);
  EXPECT_EQ(hit.wires["look/corridor.ahead"], true);
  EXPECT_NE(std::find(hit.emitted.begin(), hit.emitted.end(), "look/laser.scan"), hit.emitted.end())
      << "the laser's wave";
  const auto j = hit.to_json();
  EXPECT_EQ(j["robot"], "leader");
  EXPECT_EQ(j["condition"], "becomes_true");
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), to_seconds(first.at->t));
  // The world is at that wave's physics step; the run goes on from there.
  EXPECT_GE(run.runner.world().now(), hit.at.t);
  EXPECT_LT(run.runner.world().now(), hit.at.t + from_seconds(paper().world.step));
  const Time stopped = run.runner.world().now();
  breakpoints.clear();
  run.runner.run(stopped + kSecond);
  EXPECT_FALSE(run.runner.watch_hit());
  EXPECT_EQ(run.runner.world().now(), stopped + kSecond);
}

TEST(Breakpoints, ChangesOnANumberStopsWhereTheTraceShowsTheFirstChange) {
  FirstEmission first;
  first.instance = "leader";
  first.block = "look/corridor";
  first.port = "closest";
  first.hit = [](const Value* before, const Value& now) { return before && *before != now; };
  trace_until_found(first);

  PaperRun run;
  Breakpoints breakpoints(run.runner);
  breakpoints.add({"leader", "look.closest", BreakCondition::Changes, {}});
  run.runner.run();
  ASSERT_TRUE(breakpoints.hit());
  std::printf("look.closest changes at %.6f s to %s\n", to_seconds(breakpoints.hit()->at.t),
              breakpoints.hit()->value.str().c_str());
  EXPECT_EQ(breakpoints.hit()->at, *first.at);
  EXPECT_EQ(breakpoints.hit()->wave, first.wave);
  EXPECT_EQ(breakpoints.hit()->wires["look.closest"], value_to_json(breakpoints.hit()->value));
}

TEST(Breakpoints, BelowHitsWhereTheNumberFirstCrosses) {
  FirstEmission first;
  first.instance = "leader";
  first.block = "look/corridor";
  first.port = "closest";
  first.hit = [](const Value*, const Value& now) { return now.as_number() < 4.0; };
  trace_until_found(first);
  PaperRun run;
  Breakpoints breakpoints(run.runner);
  breakpoints.add({"leader", "look/corridor.closest", BreakCondition::Below, Value(4)});
  run.runner.run();
  ASSERT_TRUE(breakpoints.hit());
  EXPECT_EQ(breakpoints.hit()->wave, first.wave);
  EXPECT_LT(breakpoints.hit()->value.as_number(), 4.0);
}

std::string add_error(Breakpoint b) {
  PaperRun run;
  Breakpoints breakpoints(run.runner);
  try {
    breakpoints.add(std::move(b));
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(breakpoints.list().empty());
    EXPECT_FALSE(run.runner.has_wave_watch());
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

void expect_has(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(message.find(p), std::string::npos) << p << ": " << message;
}

TEST(Breakpoints, AConditionThatDoesNotFitTheWireNamesTheWireAndItsType) {
  expect_has(add_error({"leader", "look.closest", BreakCondition::BecomesTrue, {}}),
             {"'look.closest'", "number", "bool", "leader"});
  expect_has(add_error({"leader", "look.ahead", BreakCondition::Above, Value(1.0)}),
             {"'look.ahead'", "is bool", "number"});
  expect_has(add_error({"leader", "look.ahead", BreakCondition::Equals, Value("yes")}),
             {"'look.ahead'", "is bool", "string"});
  expect_has(add_error({"leader", "look.closest", BreakCondition::Above, {}}),
             {"'look.closest'", "needs a value"});
  expect_has(add_error({"leader", "look.ahed", BreakCondition::Changes, {}}),
             {"no wire 'look.ahed'", "look.ahead"});
  expect_has(add_error({"nobody", "look.ahead", BreakCondition::Changes, {}}),
             {"robot 'nobody'", "no such robot"});
}

TEST(Breakpoints, ConditionsReadTheirNames) {
  for (auto c : {BreakCondition::BecomesTrue, BreakCondition::Changes, BreakCondition::Above,
                 BreakCondition::Below, BreakCondition::Equals}) {
    EXPECT_EQ(parse_break_condition(to_string(c)), c);
  }
  EXPECT_FALSE(parse_break_condition("becomes-true"));
}

}  // namespace
}  // namespace formica::sim
