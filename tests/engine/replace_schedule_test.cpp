// Runtime::replace_schedule (docs/semantics.md, "Replacing a running diagram"): a running
// instance given a new schedule between two waves keeps, by block path, what still fits.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

// A clock into a counter, an integrator of 1 (the time since start), a variable counting
// ticks through a cycle, and the count scaled by the parameter `gain`; `extra` blocks,
// wires and outputs are added as JSON text.
std::string diagram_text(const std::string& extra_blocks = "", const std::string& extra_wires = "",
                         const std::string& extra_outputs = "",
                         const std::string& extra_variables = "") {
  return R"({
    "format": "formica-diagram/1",
    "name": "tuned",
    "params": { "gain": { "type": "number", "default": 1.0 } },
    "outputs": { "count": { "type": "int" }, "area": { "type": "number" },
                 "steps": { "type": "int" }, "scaled": { "type": "number" })" +
         extra_outputs + R"( },
    "variables": { "steps": { "type": "int", "initial": 0 })" +
         extra_variables + R"( },
    "blocks": [
      { "id": "tick", "type": "flow.clock", "params": { "period": 0.1 } },
      { "id": "count", "type": "logic.counter" },
      { "id": "one", "type": "flow.calculate", "params": { "expression": "1.0" } },
      { "id": "area", "type": "control.integrator" },
      { "id": "store", "type": "flow.variable", "params": { "name": "steps" } },
      { "id": "next", "type": "flow.calculate", "params": { "expression": "value + 1" } },
      { "id": "scale", "type": "flow.calculate", "params": { "expression": "value * param.gain" } })" +
         extra_blocks + R"(
    ],
    "wires": [
      { "from": "tick.tick", "to": "count.increment" },
      { "from": "count.count", "to": "outputs.count" },
      { "from": "tick.tick", "to": "one.in" },
      { "from": "one.out", "to": "area.in" },
      { "from": "area.out", "to": "outputs.area" },
      { "from": "tick.tick", "to": "store.get" },
      { "from": "store.value", "to": "next.in" },
      { "from": "next.out", "to": "store.set" },
      { "from": "next.out", "to": "outputs.steps" },
      { "from": "count.count", "to": "scale.in" },
      { "from": "scale.out", "to": "outputs.scaled" })" +
         extra_wires + R"(
    ]
  })";
}

std::shared_ptr<const Schedule> compiled(const std::string& text,
                                         const CompileOptions& options = {}) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, "tuned.diagram.json", diags);
  EXPECT_TRUE(spec.has_value()) << format_diagnostics(diags);
  if (!spec) return nullptr;
  auto schedule = compile(*spec, standard_library(), diags, options);
  EXPECT_NE(schedule, nullptr) << format_diagnostics(diags);
  return schedule;
}

CompileOptions gain(double g) {
  CompileOptions o;
  o.params["gain"] = Value(g);
  return o;
}

struct Emitted {
  Time t;
  Value value;
};

// One instance, every root output recorded by name.
struct Session {
  Runtime runtime;
  std::map<std::string, std::vector<Emitted>> out;

  explicit Session(std::shared_ptr<const Schedule> schedule) {
    runtime.add(std::move(schedule), "main");
    runtime.on_output([this](InstanceId, const std::string& name, Instant at, const Value& v) {
      out[name].push_back({at.t, v});
    });
    runtime.start();
  }
  // The value of `name` emitted at time t (the last one then), or nothing.
  Value at(const std::string& name, Time t) const {
    Value v;
    auto it = out.find(name);
    if (it == out.end()) return v;
    for (const auto& e : it->second) {
      if (e.t == t) v = e.value;
    }
    return v;
  }
  std::vector<Time> times(const std::string& name) const {
    std::vector<Time> ts;
    auto it = out.find(name);
    if (it != out.end()) {
      for (const auto& e : it->second) ts.push_back(e.t);
    }
    return ts;
  }
};

bool has(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

const Time kTick = 100 * kMillisecond;

TEST(ReplaceSchedule, KeepsACountersAndAnIntegratorsStateAndTheClocksPendingTick) {
  Session reference(compiled(diagram_text()));
  reference.runtime.run_until(2 * kSecond);
  Session edited(compiled(diagram_text()));
  edited.runtime.run_until(kSecond);
  ScheduleReplacement r = edited.runtime.replace_schedule(0, compiled(diagram_text(), gain(2)));
  edited.runtime.run_until(2 * kSecond);
  for (const char* block : {"tick", "count", "area"}) {
    EXPECT_TRUE(has(r.kept, block)) << block;
  }
  EXPECT_TRUE(r.dropped.empty());
  EXPECT_TRUE(r.added.empty());
  EXPECT_TRUE(r.retuned.empty());  // `param.gain` is folded into scale's expression, no parameter
  EXPECT_EQ(r.events_kept, 1u);    // the clock's tick at 1.1 s
  // The clock ticked on its grid (no tick again at 1 s), and the counter, the integrator
  // and the variable went on from where they were.
  EXPECT_EQ(edited.times("count"), reference.times("count"));
  for (Time t = kSecond + kTick; t <= 2 * kSecond; t += kTick) {
    EXPECT_EQ(edited.at("count", t), reference.at("count", t)) << to_seconds(t);
    EXPECT_EQ(edited.at("area", t), reference.at("area", t)) << to_seconds(t);
    EXPECT_EQ(edited.at("steps", t), reference.at("steps", t)) << to_seconds(t);
  }
  EXPECT_TRUE(has(r.variables_kept, "steps"));
}

TEST(ReplaceSchedule, AParamEditChangesTheOutputFromTheNextWaveOn) {
  Session run(compiled(diagram_text()));
  run.runtime.run_until(kSecond);
  run.runtime.replace_schedule(0, compiled(diagram_text(), gain(3)));
  run.runtime.run_until(2 * kSecond);
  for (Time t = 0; t <= 2 * kSecond; t += kTick) {
    const double count = run.at("count", t).as_number();
    const double factor = t <= kSecond ? 1.0 : 3.0;
    EXPECT_DOUBLE_EQ(run.at("scaled", t).as_number(), count * factor) << to_seconds(t);
  }
}

TEST(ReplaceSchedule, DropsARemovedBlocksEventsAndStartsANewClockOnItsGridFromNow) {
  const std::string slow = R"(,
      { "id": "slow", "type": "flow.clock", "params": { "period": 0.25 } },
      { "id": "slow_count", "type": "logic.counter" })";
  const std::string slow_wires = R"(,
      { "from": "slow.tick", "to": "slow_count.increment" },
      { "from": "slow_count.count", "to": "outputs.slow" })";
  const std::string fresh = R"(,
      { "id": "fresh", "type": "flow.clock", "params": { "period": 0.3 } },
      { "id": "fresh_count", "type": "logic.counter" })";
  const std::string fresh_wires = R"(,
      { "from": "fresh.tick", "to": "fresh_count.increment" },
      { "from": "fresh_count.count", "to": "outputs.fresh" })";
  Session run(compiled(diagram_text(slow, slow_wires, R"(, "slow": { "type": "int" })")));
  run.runtime.run_until(kSecond);
  ASSERT_FALSE(run.times("slow").empty());
  ScheduleReplacement r = run.runtime.replace_schedule(
      0, compiled(diagram_text(fresh, fresh_wires, R"(, "fresh": { "type": "int" })",
                               R"(, "other": { "type": "string", "initial": "x" })")));
  run.runtime.run_until(2 * kSecond);
  EXPECT_TRUE(has(r.dropped, "slow"));
  EXPECT_TRUE(has(r.dropped, "slow_count"));
  EXPECT_TRUE(has(r.added, "fresh"));
  EXPECT_TRUE(has(r.added, "fresh_count"));
  EXPECT_EQ(r.events_dropped, 1u);  // slow's tick at 1.25 s
  EXPECT_LE(run.times("slow").back(), kSecond);
  // The new clock ticks at phase + n * period from now on, with nothing to catch up.
  std::vector<Time> expected;
  for (int n = 0; n * 300 * kMillisecond <= 2 * kSecond; ++n) {
    if (n * 300 * kMillisecond >= kSecond) expected.push_back(n * 300 * kMillisecond);
  }
  EXPECT_EQ(run.times("fresh"), expected);
  EXPECT_EQ(run.at("fresh", expected.front()).as_number(), 1.0);  // a counter from its start
  EXPECT_TRUE(has(r.variables_kept, "steps"));
  EXPECT_TRUE(has(r.variables_reset, "other"));
}

TEST(ReplaceSchedule, AVariableWhoseTypeNoLongerFitsTakesItsInitialValue) {
  Session run(compiled(diagram_text()));
  run.runtime.run_until(kSecond);
  std::string text = diagram_text();
  text.replace(text.find(R"("steps": { "type": "int", "initial": 0 })"),
               std::string(R"("steps": { "type": "int", "initial": 0 })").size(),
               R"("steps": { "type": "string", "initial": "a" })");
  text.replace(text.find(R"("expression": "value + 1")"),
               std::string(R"("expression": "value + 1")").size(),
               R"("expression": "value + \"a\"")");
  text.replace(text.find(R"("steps": { "type": "int" })"),
               std::string(R"("steps": { "type": "int" })").size(),
               R"("steps": { "type": "string" })");
  ScheduleReplacement r = run.runtime.replace_schedule(0, compiled(text));
  EXPECT_TRUE(has(r.variables_reset, "steps"));
  run.runtime.run_until(kSecond + kTick);
  EXPECT_EQ(run.at("steps", kSecond + kTick), Value(std::string("aa")));
}

TEST(ReplaceSchedule, ARetunedClockKeepsItsPendingTickAndFollowsTheNewPeriodFromThere) {
  Session run(compiled(diagram_text()));
  run.runtime.run_until(kSecond);
  std::string text = diagram_text();
  text.replace(text.find(R"("period": 0.1)"), std::string(R"("period": 0.1)").size(),
               R"("period": 0.2)");
  ScheduleReplacement r = run.runtime.replace_schedule(0, compiled(text));
  EXPECT_TRUE(has(r.retuned, "tick"));
  run.runtime.run_until(2 * kSecond);
  std::vector<Time> after;
  for (Time t : run.times("count")) {
    if (t > kSecond) after.push_back(t);
  }
  std::vector<Time> expected;
  for (Time t = kSecond + kTick; t <= 2 * kSecond; t += 2 * kTick) expected.push_back(t);
  EXPECT_EQ(after, expected);
}

// A clock's tick times into a moving average of `window` samples, and a constant sent at
// start.
std::string average_text(int window, int constant) {
  return R"({
    "format": "formica-diagram/1", "name": "average",
    "outputs": { "mean": { "type": "number" }, "constant": { "type": "int" } },
    "blocks": [
      { "id": "tick", "type": "flow.clock", "params": { "period": 0.1 } },
      { "id": "mean", "type": "control.moving_average", "params": { "window": )" +
         std::to_string(window) + R"( } },
      { "id": "constant", "type": "flow.data", "params": { "value": )" +
         std::to_string(constant) + R"( } }
    ],
    "wires": [
      { "from": "tick.tick", "to": "mean.in" },
      { "from": "mean.out", "to": "outputs.mean" },
      { "from": "constant.out", "to": "outputs.constant" }
    ]
  })";
}

TEST(ReplaceSchedule, ARetunedMovingAverageKeepsTheLatestSamplesThatFitItsNewWindow) {
  Session run(compiled(average_text(4, 1)));
  run.runtime.run_until(kSecond);
  ScheduleReplacement r = run.runtime.replace_schedule(0, compiled(average_text(2, 1)));
  EXPECT_TRUE(has(r.retuned, "mean"));
  EXPECT_TRUE(has(r.kept, "mean"));
  run.runtime.run_until(kSecond + 2 * kTick);
  // Each mean after the edit is of the last two ticks' times: the one before and its own.
  for (Time t : {kSecond + kTick, kSecond + 2 * kTick}) {
    const double expected = (to_seconds(t - kTick) + to_seconds(t)) / 2;
    EXPECT_DOUBLE_EQ(run.at("mean", t).as_number(), expected) << to_seconds(t);
  }
  // Before it, the mean was of four.
  EXPECT_DOUBLE_EQ(run.at("mean", kSecond).as_number(), (0.7 + 0.8 + 0.9 + 1.0) / 4);
}

TEST(ReplaceSchedule, ARestartOnRetuneBlockStartsAgainWithItsNewParameters) {
  Session run(compiled(average_text(4, 1)));
  run.runtime.run_until(kSecond);
  ASSERT_EQ(run.times("constant"), std::vector<Time>{0});
  ScheduleReplacement same = run.runtime.replace_schedule(0, compiled(average_text(4, 1)));
  EXPECT_TRUE(same.restarted.empty());  // unchanged: kept, its start not run again
  ScheduleReplacement r = run.runtime.replace_schedule(0, compiled(average_text(4, 7)));
  EXPECT_TRUE(has(r.restarted, "constant"));
  run.runtime.run_until(2 * kSecond);
  ASSERT_EQ(run.times("constant"), (std::vector<Time>{0, kSecond}));
  EXPECT_EQ(run.at("constant", kSecond), Value(int64_t{7}));
}

TEST(ReplaceSchedule, OtherInstancesKeepTheirSharedSchedule) {
  auto shared = compiled(diagram_text());
  Runtime runtime;
  runtime.add(shared, "a");
  runtime.add(shared, "b");
  std::map<InstanceId, std::vector<Value>> counts;
  runtime.on_output([&](InstanceId id, const std::string& name, Instant, const Value& v) {
    if (name == "count") counts[id].push_back(v);
  });
  runtime.run_until(kSecond);
  runtime.replace_schedule(0, compiled(diagram_text(), gain(2)));
  runtime.run_until(2 * kSecond);
  EXPECT_NE(runtime.instance(0).schedule, shared.get());
  EXPECT_EQ(runtime.instance(1).schedule, shared.get());
  EXPECT_EQ(counts[0], counts[1]);
}

TEST(ReplaceSchedule, IsRefusedBeforeStartAndDuringAWave) {
  Runtime runtime;
  runtime.add(compiled(diagram_text()), "main");
  EXPECT_THROW(runtime.replace_schedule(0, compiled(diagram_text())), std::logic_error);
  bool refused = false;
  auto next = compiled(diagram_text());
  runtime.on_output([&](InstanceId, const std::string&, Instant, const Value&) {
    try {
      runtime.replace_schedule(0, next);
    } catch (const std::logic_error&) {
      refused = true;
    }
  });
  runtime.run_until(kTick);
  EXPECT_TRUE(refused);
  EXPECT_THROW(runtime.replace_schedule(0, nullptr), std::invalid_argument);
}

// CompileOptions: what an edit needs without touching files.

TEST(CompileOptions, BlockParamsOverTheFilesAreCheckedLikeTheFilesOwn) {
  Diagnostics diags;
  auto spec = load_diagram_text(diagram_text(), "tuned.diagram.json", diags);
  ASSERT_TRUE(spec);
  CompileOptions ok;
  ok.block_params["tick"]["period"] = Value(0.5);
  auto schedule = compile(*spec, standard_library(), diags, ok);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  const int tick = schedule->find_block("tick");
  EXPECT_EQ(schedule->params[schedule->blocks[size_t(tick)].param_begin], Value(0.5));
  struct Case {
    const char* block;
    const char* param;
    Value value;
    const char* code;
  };
  const Case cases[] = {
      {"nothing", "period", Value(0.5), "E030"},
      {"tick", "periodd", Value(0.5), "E030"},
      {"tick", "period", Value(-1.0), "E032"},
      {"tick", "period", Value(std::string("fast")), "E031"},
  };
  for (const Case& c : cases) {
    Diagnostics d;
    CompileOptions o;
    o.block_params[c.block][c.param] = c.value;
    EXPECT_EQ(compile(*spec, standard_library(), d, o), nullptr) << c.block << "." << c.param;
    ASSERT_FALSE(d.items().empty());
    EXPECT_EQ(d.items()[0].code, c.code) << format_diagnostics(d);
  }
}

TEST(CompileOptions, FilesOverlayTheDiskForTheRootAndItsSubDiagrams) {
  const std::string dir = std::filesystem::temp_directory_path() / "formica-overlay-test";
  const std::string part = R"({
    "format": "formica-diagram/1", "name": "part",
    "params": { "k": { "type": "number", "default": 2.0 } },
    "inputs": { "x": { "type": "number" } }, "outputs": { "y": { "type": "number" } },
    "blocks": [ { "id": "times", "type": "flow.calculate", "params": { "expression": "value * param.k" } } ],
    "wires": [ { "from": "inputs.x", "to": "times.in" }, { "from": "times.out", "to": "outputs.y" } ]
  })";
  const std::string root = R"({
    "format": "formica-diagram/1", "name": "root",
    "inputs": { "x": { "type": "number" } }, "outputs": { "y": { "type": "number" } },
    "blocks": [ { "id": "p", "type": "part" } ],
    "wires": [ { "from": "inputs.x", "to": "p.x" }, { "from": "p.y", "to": "outputs.y" } ]
  })";
  CompileOptions o;
  o.files[dir + "/root.diagram.json"] = root;
  o.files[dir + "/part.diagram.json"] = part;
  o.block_params["p"]["k"] = Value(5.0);  // a sub-diagram block's own parameters
  Diagnostics diags;
  auto schedule = compile_file(dir + "/root.diagram.json", standard_library(), diags, o);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  Runtime runtime;
  runtime.add(schedule, "main");
  std::vector<Value> out;
  runtime.on_output(
      [&](InstanceId, const std::string&, Instant, const Value& v) { out.push_back(v); });
  runtime.start();
  runtime.post_input(0, "x", kSecond, Value(3.0));
  runtime.run_until(kSecond);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], Value(15.0));
  // Without the overlay the files do not exist.
  Diagnostics none;
  EXPECT_EQ(compile_file(dir + "/root.diagram.json", standard_library(), none), nullptr);
}

}  // namespace
}  // namespace formica
