// flow.latest: the latest message of each input as one record, on a trigger or on every
// arrival (docs/semantics.md, rule 3e, and "Combining independent streams"). Expected records
// are worked out by hand, or, for the clocks, from their periods and phases.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "block_test_util.h"
#include "blocks/services.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"
#include "engine/run/trace.h"
#include "fakes.h"
#include "support/paths.h"

namespace formica {
namespace {

using namespace formica::testing;
using json = nlohmann::ordered_json;

// A field of a record by name, failing the test when the record lacks it.
Value field(const Value& record, const std::string& name) {
  if (!record.is_record()) {
    ADD_FAILURE() << record.str() << " is not a record";
    return Value();
  }
  int k = record.as_record().type.field_index(name);
  if (k < 0) {
    ADD_FAILURE() << record.str() << " has no field '" << name << "'";
    return Value();
  }
  return record.field(static_cast<size_t>(k));
}

bool ready(const Value& record) {
  Value r = field(record, "ready");
  return r.is_bool() && r.as_bool();
}

std::shared_ptr<const Schedule> compile_json(const json& diagram, Diagnostics& diags) {
  auto spec = load_diagram_text(diagram.dump(2), "latest.diagram.json", diags);
  if (!spec || diags.has_errors()) return nullptr;
  return compile(*spec, standard_library(), diags);
}

struct Sent {
  std::string output;
  Time t;
  Value value;
};

// A compiled diagram running on its own, recording what its outputs send.
struct Session {
  Runtime runtime;
  InstanceId id;
  std::vector<Sent> sent;

  explicit Session(std::shared_ptr<const Schedule> schedule)
      : id(runtime.add(std::move(schedule), "main")) {
    runtime.on_output([this](InstanceId, const std::string& output, Instant at, const Value& v) {
      sent.push_back({output, at.t, v});
    });
    runtime.start();
  }
  // One message on a root input: a wave of its own. Returns what was sent in it.
  std::vector<Value> send(double seconds, const std::string& input, Value v) {
    size_t before = sent.size();
    runtime.post_input(id, input, from_seconds(seconds), std::move(v));
    runtime.run_until(from_seconds(seconds));
    std::vector<Value> out;
    for (size_t i = before; i < sent.size(); ++i) out.push_back(sent[i].value);
    return out;
  }
};

// Every value one port of one block sent, read from the trace: a second emit in one wave
// would overwrite the first in its slot, unseen by the outputs, but not by the trace.
struct PortTrace : TraceSink {
  PortTrace(std::string block, std::string port) : block(std::move(block)), port(std::move(port)) {}
  void record(const TraceRecord& r) override {
    if (r.block == block && r.port == port) values.push_back(r.value);
  }
  std::string block;
  std::string port;
  std::vector<Value> values;
};

// Root inputs `a` and `b` (number, string) into a flow.latest without a trigger, whose record
// goes to output `out`.
json change_mode_diagram() {
  return {{"format", "formica-diagram/1"},
          {"name", "latest_on_change"},
          {"inputs", {{"a", {{"type", "number"}}}, {"b", {{"type", "string"}}}}},
          {"outputs", {{"out", {{"type", "{a: number, b: string, ready: bool}"}}}}},
          {"blocks",
           json::array(
               {{{"id", "both"}, {"type", "flow.latest"}, {"params", {{"inputs", {"a", "b"}}}}}})},
          {"wires", json::array({{{"from", "inputs.a"}, {"to", "both.a"}},
                                 {{"from", "inputs.b"}, {"to", "both.b"}},
                                 {{"from", "both.out"}, {"to", "outputs.out"}}})}};
}

TEST(FlowLatest, WithoutATriggerEveryArrivalSendsTheRecord) {
  Diagnostics diags;
  auto schedule = compile_json(change_mode_diagram(), diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  Session run(schedule);
  // a alone: b holds the zero of a string and the record is not ready.
  auto first = run.send(1.0, "a", Value(1.5));
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(field(first[0], "a"), Value(1.5));
  EXPECT_EQ(field(first[0], "b"), Value(""));
  EXPECT_FALSE(ready(first[0]));
  // b arrives in a later wave: a is still 1.5, and every input has now been seen.
  auto second = run.send(2.0, "b", Value("left"));
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(field(second[0], "a"), Value(1.5));
  EXPECT_EQ(field(second[0], "b"), Value("left"));
  EXPECT_TRUE(ready(second[0]));
  // The same value again is an arrival too: the record is sent again, still ready.
  auto third = run.send(3.0, "b", Value("left"));
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(field(third[0], "b"), Value("left"));
  EXPECT_TRUE(ready(third[0]));
  auto fourth = run.send(4.0, "a", Value(-2.0));
  ASSERT_EQ(fourth.size(), 1u);
  EXPECT_EQ(field(fourth[0], "a"), Value(-2.0));
  EXPECT_EQ(field(fourth[0], "b"), Value("left"));
}

TEST(FlowLatest, ReadyTurnsTrueOnlyOnceEveryInputHasBeenSeen) {
  BlockHarness h(standard_library(), "flow.latest", {{"inputs", {"x", "y", "z"}}},
                 {{"x", "number"}, {"y", "number"}, {"z", "number"}, {"trigger", "bool"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_FALSE(ready(h.fire({{"trigger", true}}).at("out")));
  EXPECT_FALSE(ready(h.fire({{"x", 1.0}, {"trigger", true}}).at("out")));
  EXPECT_FALSE(ready(h.fire({{"y", 2.0}, {"trigger", true}}).at("out")));
  // x again is no new input: z is still missing.
  EXPECT_FALSE(ready(h.fire({{"x", 3.0}, {"trigger", true}}).at("out")));
  Value all = h.fire({{"z", 4.0}, {"trigger", true}}).at("out");
  EXPECT_TRUE(ready(all));
  EXPECT_EQ(field(all, "x"), Value(3.0));
  EXPECT_EQ(field(all, "y"), Value(2.0));
  EXPECT_EQ(field(all, "z"), Value(4.0));
  EXPECT_TRUE(ready(h.fire({{"trigger", true}}).at("out")));  // and it stays true
}

TEST(FlowLatest, FieldsHoldTheZeroOfTheirTypeUntilSeen) {
  BlockHarness h(standard_library(), "flow.latest",
                 {{"inputs", {"i", "n", "b", "s", "l", "p", "r"}}},
                 {{"i", "int"},
                  {"n", "number"},
                  {"b", "bool"},
                  {"s", "string"},
                  {"l", "list<number>"},
                  {"p", "pose"},
                  {"r", "{name: string, at: vec2, hits: list<int>}"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  Value rec = h.fire({{"trigger", Value("now")}}).at("out");
  EXPECT_TRUE(field(rec, "i").is_int());
  EXPECT_EQ(field(rec, "i"), Value(0));
  EXPECT_TRUE(field(rec, "n").is_number());
  EXPECT_EQ(field(rec, "n"), Value(0.0));
  EXPECT_EQ(field(rec, "b"), Value(false));
  EXPECT_EQ(field(rec, "s"), Value(""));
  EXPECT_EQ(field(rec, "l"), Value::list({}));
  EXPECT_EQ(field(rec, "p"), Value::pose(0, 0, 0));
  EXPECT_EQ(field(rec, "p").type(), Type::pose());
  // A record of zeros, recursively, of the declared shape.
  Value r = field(rec, "r");
  EXPECT_EQ(r.type(), *Type::parse("{name: string, at: vec2, hits: list<int>}"));
  EXPECT_EQ(field(r, "name"), Value(""));
  EXPECT_EQ(field(r, "at"), Value::vec2(0, 0));
  EXPECT_EQ(field(r, "hits"), Value::list({}));
  EXPECT_FALSE(ready(rec));
  // Once seen, a field holds its message.
  Value later = h.fire({{"p", pose(1, 2, 0.5)}, {"trigger", Value("now")}}).at("out");
  EXPECT_EQ(field(later, "p"), pose(1, 2, 0.5));
  EXPECT_EQ(field(later, "i"), Value(0));
}

TEST(FlowLatest, ZeroValueOfEveryKind) {
  EXPECT_TRUE(zero_value(Type::any()).is_nothing());
  EXPECT_EQ(zero_value(Type::boolean()), Value(false));
  EXPECT_TRUE(zero_value(Type::integer()).is_int());
  EXPECT_TRUE(zero_value(Type::number()).is_number());
  EXPECT_EQ(zero_value(Type::string()), Value(""));
  EXPECT_EQ(zero_value(Type::list(Type::number())), Value::list({}));
  EXPECT_EQ(zero_value(Type::vec2()), Value::vec2(0, 0));
  EXPECT_EQ(zero_value(Type::vec2()).type(), Type::vec2());
}

TEST(FlowLatest, WithATriggerOnlyTheTriggerSends) {
  BlockHarness h(standard_library(), "flow.latest", {{"inputs", {"gps", "laser"}}},
                 {{"gps", "vec2"}, {"laser", "list<number>"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_EQ(h.fire({{"gps", v2(1, 2)}}).count("out"), 0u);
  EXPECT_EQ(h.fire({{"laser", Value::list({Value(3.0), Value(4.0)})}}).count("out"), 0u);
  Value rec = h.fire({{"trigger", true}}).at("out");
  EXPECT_EQ(field(rec, "gps"), v2(1, 2));
  EXPECT_EQ(field(rec, "laser"), Value::list({Value(3.0), Value(4.0)}));
  EXPECT_TRUE(ready(rec));
  // Any message triggers, a bool false too; nothing new: the same record again.
  EXPECT_EQ(h.fire({{"trigger", false}}).at("out"), rec);
  // A message of the trigger's own wave is in the record.
  Value now = h.fire({{"gps", v2(5, 6)}, {"trigger", true}}).at("out");
  EXPECT_EQ(field(now, "gps"), v2(5, 6));
  EXPECT_EQ(field(now, "laser"), Value::list({Value(3.0), Value(4.0)}));
  EXPECT_EQ(h.emissions().size(), 3u);
}

// One root input x, through two calculations, into both inputs of a flow.latest without a
// trigger: a and b arrive in the same wave.
TEST(FlowLatest, TwoInputsInOneWaveAreOneEmission) {
  json d = {
      {"format", "formica-diagram/1"},
      {"name", "latest_one_wave"},
      {"inputs", {{"x", {{"type", "number"}}}}},
      {"outputs", {{"out", {{"type", "any"}}}}},
      {"blocks",
       json::array(
           {{{"id", "twice"},
             {"type", "flow.calculate"},
             {"params", {{"expression", "value * 2"}}}},
            {{"id", "next"}, {"type", "flow.calculate"}, {"params", {{"expression", "value + 1"}}}},
            {{"id", "both"}, {"type", "flow.latest"}, {"params", {{"inputs", {"a", "b"}}}}}})},
      {"wires", json::array({{{"from", "inputs.x"}, {"to", "twice.in"}},
                             {{"from", "inputs.x"}, {"to", "next.in"}},
                             {{"from", "twice.out"}, {"to", "both.a"}},
                             {{"from", "next.out"}, {"to", "both.b"}},
                             {{"from", "both.out"}, {"to", "outputs.out"}}})}};
  Diagnostics diags;
  auto schedule = compile_json(d, diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  Session run(schedule);
  PortTrace trace("both", "out");
  run.runtime.set_trace(&trace);
  for (double x : {3.0, 10.0}) {
    size_t before = trace.values.size();
    auto out = run.send(x, "x", Value(x));
    // One record, with both of the wave's messages: never a half-filled one first.
    ASSERT_EQ(trace.values.size() - before, 1u) << "x = " << x;
    ASSERT_EQ(out.size(), 1u) << "x = " << x;
    EXPECT_EQ(out[0], trace.values.back());
    EXPECT_EQ(field(out[0], "a"), Value(2 * x));
    EXPECT_EQ(field(out[0], "b"), Value(x + 1));
    EXPECT_TRUE(ready(out[0]));
  }
}

// Root inputs gps (pose) and laser (list<number>) into flow.latest, whose record feeds a
// flow.calculate with `expression`.
json record_reader(const std::string& expression) {
  return {
      {"format", "formica-diagram/1"},
      {"name", "latest_record_types"},
      {"inputs", {{"gps", {{"type", "pose"}}}, {"laser", {{"type", "list<number>"}}}}},
      {"outputs", {{"x", {{"type", "number"}}}}},
      {"blocks",
       json::array(
           {{{"id", "fused"}, {"type", "flow.latest"}, {"params", {{"inputs", {"gps", "laser"}}}}},
            {{"id", "read"},
             {"type", "flow.calculate"},
             {"params", {{"expression", expression}}}}})},
      {"wires", json::array({{{"from", "inputs.gps"}, {"to", "fused.gps"}},
                             {{"from", "inputs.laser"}, {"to", "fused.laser"}},
                             {{"from", "fused.out"}, {"to", "read.in"}},
                             {{"from", "read.out"}, {"to", "outputs.x"}}})}};
}

TEST(FlowLatest, RecordInputsKeepTheirTypesInTheOutput) {
  Diagnostics diags;
  auto schedule = compile_json(record_reader("value.gps.x + value.gps.heading"), diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  EXPECT_FALSE(diags.contains("W026")) << format_diagnostics(diags);
  int fused = schedule->find_block("fused");
  ASSERT_GE(fused, 0);
  const Type& t = schedule->meta[static_cast<size_t>(fused)].outputs[0].type;
  EXPECT_EQ(t, *Type::parse("{gps: pose, laser: list<number>, ready: bool}")) << t.str();
  Session run(schedule);
  auto out = run.send(1.0, "gps", pose(1.5, 2.0, 0.25));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], Value(1.75));
}

TEST(FlowLatest, AFieldTheRecordLacksIsAnError) {
  Diagnostics diags;
  EXPECT_EQ(compile_json(record_reader("value.gps.y"), diags), nullptr);
  EXPECT_TRUE(diags.contains("E055")) << format_diagnostics(diags);
  Diagnostics other;
  EXPECT_EQ(compile_json(record_reader("value.speed"), other), nullptr);
  EXPECT_TRUE(other.has_errors()) << format_diagnostics(other);
}

TEST(FlowLatest, BadInputNamesAreLoadErrors) {
  EXPECT_TRUE(rejects_param("flow.latest", {{"inputs", json::array()}}, "E031", "inputs"));
  for (const char* name : {"ready", "trigger", "error", "2fast", "a-b"}) {
    EXPECT_TRUE(rejects_param("flow.latest", {{"inputs", {"gps", name}}}, "E031", "inputs"))
        << name;
  }
  BlockHarness twice(standard_library(), "flow.latest", {{"inputs", {"gps", "gps"}}});
  EXPECT_FALSE(twice.ok());
  EXPECT_TRUE(twice.diagnostics().contains("E025")) << format_diagnostics(twice.diagnostics());
}

TEST(FlowLatest, AnUnwiredInputIsAWarning) {
  json d = change_mode_diagram();
  d["wires"].erase(1);  // inputs.b -> both.b
  d["inputs"].erase("b");
  d["outputs"]["out"]["type"] = "any";  // b is `any` now: the record is {a, b: any, ready}
  Diagnostics diags;
  auto schedule = compile_json(d, diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  ASSERT_TRUE(diags.contains("W026")) << format_diagnostics(diags);
  Session run(schedule);
  auto out = run.send(1.0, "a", Value(2.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(ready(out[0]));
}

// ------------------------------------------------------------------------------------------
// Whole diagrams: clocks of different rates, the case W043 refuses for flow.join.

struct ClockDef {
  std::string id;
  double period;
  double phase;
};

// When a flow.clock ticks, up to and including `until`: the clock's own arithmetic
// (flow.clock, "no accumulated drift").
std::vector<Time> tick_times(const ClockDef& c, Time until) {
  std::vector<Time> out;
  for (Time k = 0;; ++k) {
    Time t = from_seconds(c.phase) + k * from_seconds(c.period);
    if (t > until) break;
    out.push_back(t);
  }
  return out;
}

json clock_block(const ClockDef& c) {
  return {
      {"id", c.id}, {"type", "flow.clock"}, {"params", {{"period", c.period}, {"phase", c.phase}}}};
}

// Clocks `inputs` into a flow.latest named fuse (and `trigger` into its trigger, if given);
// its record on output `fused`, typed as the record the block must make.
json fusion_diagram(const std::vector<ClockDef>& inputs, const ClockDef* trigger) {
  json blocks = json::array();
  json wires = json::array();
  json names = json::array();
  std::string type = "{";
  for (const auto& c : inputs) {
    blocks.push_back(clock_block(c));
    wires.push_back({{"from", c.id + ".tick"}, {"to", "fuse." + c.id}});
    names.push_back(c.id);
    type += c.id + ": number, ";
  }
  type += "ready: bool}";
  if (trigger) {
    blocks.push_back(clock_block(*trigger));
    wires.push_back({{"from", trigger->id + ".tick"}, {"to", "fuse.trigger"}});
  }
  blocks.push_back({{"id", "fuse"}, {"type", "flow.latest"}, {"params", {{"inputs", names}}}});
  wires.push_back({{"from", "fuse.out"}, {"to", "outputs.fused"}});
  return {{"format", "formica-diagram/1"},
          {"name", "fusion"},
          {"outputs", {{"fused", {{"type", type}}}}},
          {"blocks", blocks},
          {"wires", wires}};
}

// The last tick of `times` at or before `t`, in seconds, or 0 (the zero of a number) if none.
double latest_at(const std::vector<Time>& times, Time t, bool& seen) {
  auto after = std::upper_bound(times.begin(), times.end(), t);
  seen = after != times.begin();
  return seen ? to_seconds(*(after - 1)) : 0.0;
}

// Runs the diagram until `until` and checks every record sent at each of `sends` against the
// clocks' own ticks.
void expect_fusion(const json& diagram, const std::vector<ClockDef>& inputs,
                   const std::vector<Time>& sends, Time until) {
  Diagnostics diags;
  auto schedule = compile_json(diagram, diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  EXPECT_FALSE(diags.contains("W043")) << format_diagnostics(diags);
  Session run(schedule);
  run.runtime.run_until(until);
  ASSERT_EQ(run.sent.size(), sends.size());
  std::vector<std::vector<Time>> ticks;
  for (const auto& c : inputs) ticks.push_back(tick_times(c, until));
  bool was_ready = false;
  for (size_t i = 0; i < sends.size(); ++i) {
    const Sent& s = run.sent[i];
    EXPECT_EQ(s.t, sends[i]) << "record " << i;
    bool all_seen = true;
    for (size_t k = 0; k < inputs.size(); ++k) {
      bool seen = false;
      double want = latest_at(ticks[k], s.t, seen);
      all_seen &= seen;
      EXPECT_EQ(field(s.value, inputs[k].id), Value(want))
          << "record " << i << " at " << to_seconds(s.t) << " s, field " << inputs[k].id;
    }
    EXPECT_EQ(ready(s.value), all_seen) << "record " << i;
    was_ready |= all_seen;
  }
  EXPECT_TRUE(was_ready) << "the run is too short to see every clock";
}

// The rates are chosen so that no two clocks tick at one instant (checked): two sources at
// one instant are two waves, which change mode sends as two records.
const ClockDef kGps{"gps", 0.25, 0.03};
const ClockDef kLaser{"laser", 0.1, 0.01};
const ClockDef kControl{"control", 0.5, 0.2};

std::vector<Time> merged(std::vector<std::vector<Time>> lists) {
  std::vector<Time> all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end())
      << "two clocks tick at one instant: choose other phases";
  return all;
}

TEST(FlowLatest, CombinesTwoClocksOfDifferentRatesOnEveryTick) {
  const Time until = from_seconds(2.05);
  // One record per tick of either clock.
  std::vector<Time> sends = merged({tick_times(kGps, until), tick_times(kLaser, until)});
  EXPECT_EQ(sends.size(), tick_times(kGps, until).size() + tick_times(kLaser, until).size());
  expect_fusion(fusion_diagram({kGps, kLaser}, nullptr), {kGps, kLaser}, sends, until);
}

TEST(FlowLatest, ATriggerClockSamplesTheLatestOfTwoOthers) {
  const Time until = from_seconds(3.0);
  // One record per tick of the trigger clock, whatever the others do.
  std::vector<Time> sends = tick_times(kControl, until);
  merged({sends, tick_times(kGps, until), tick_times(kLaser, until)});
  expect_fusion(fusion_diagram({kGps, kLaser}, &kControl), {kGps, kLaser}, sends, until);
}

// The example of docs/semantics.md: three sensors at their own rates, one point per scan
// once every sensor has been heard from.
TEST(FlowLatest, TheObstacleMapExampleSendsOnePointPerScan) {
  Diagnostics diags;
  auto path = source_dir() / "diagrams" / "examples" / "obstacle_map.diagram.json";
  auto schedule = compile_file(path.string(), standard_library(), diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  EXPECT_TRUE(diags.items().empty()) << format_diagnostics(diags);
  int seen = schedule->find_block("seen");
  ASSERT_GE(seen, 0);
  EXPECT_EQ(schedule->meta[static_cast<size_t>(seen)].outputs[0].type,
            *Type::parse("{position: vec2, heading: number, range: number, angle: number, "
                         "ready: bool}"));
  FakeRobot robot;
  LaserScan scan;
  scan.first_angle = -0.5;
  scan.angle_step = 0.25;
  scan.ranges = {8, 8, 8, 2.5, 8};  // the nearest return is ray 3, at -0.5 + 3 * 0.25 = 0.25 rad
  robot.laser.latest = scan;
  Session run(schedule);
  run.runtime.instance(run.id).services = &robot.hub;
  auto notify = [&](double seconds, const char* channel) {
    size_t before = run.sent.size();
    run.runtime.notify(run.id, run.runtime.channel(channel), from_seconds(seconds), Value());
    run.runtime.run_until(from_seconds(seconds));
    return run.sent.size() - before;
  };
  EXPECT_EQ(notify(0.1, kChannelLaser), 0u);  // neither position nor heading yet
  EXPECT_EQ(notify(0.2, kChannelGps), 0u);    // not a scan
  EXPECT_EQ(notify(0.3, kChannelCompass), 0u);
  ASSERT_EQ(notify(0.4, kChannelLaser), 1u);
  const auto [x, z] = *robot.gps.fix;
  const double toward = robot.compass.value + 0.25;
  const Value& point = run.sent.back().value;
  EXPECT_DOUBLE_EQ(field(point, "x").as_number(), x + 2.5 * std::sin(toward));
  EXPECT_DOUBLE_EQ(field(point, "z").as_number(), z + 2.5 * std::cos(toward));
  robot.laser.latest.ranges = {8, 8, 8, 8, 8};  // nothing in sight: no point
  EXPECT_EQ(notify(0.5, kChannelLaser), 0u);
}

// Two clocks ticking at one instant start two waves (docs/semantics.md, rule 1): two records,
// the second with both ticks.
TEST(FlowLatest, TwoSourcesAtOneInstantAreTwoWaves) {
  // From 0.1 s, so that no tick reads like the zero of a field not seen yet.
  const ClockDef fast{"fast", 0.5, 0.1};
  const ClockDef slow{"slow", 1.0, 0.1};
  const Time until = from_seconds(1.1);
  Diagnostics diags;
  auto schedule = compile_json(fusion_diagram({fast, slow}, nullptr), diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  Session run(schedule);
  run.runtime.run_until(until);
  const auto fast_ticks = tick_times(fast, until);
  const auto slow_ticks = tick_times(slow, until);
  ASSERT_EQ(run.sent.size(), fast_ticks.size() + slow_ticks.size());
  for (Time t : slow_ticks) {  // every slow tick is also a fast one
    std::vector<const Sent*> at;
    for (const auto& s : run.sent) {
      if (s.t == t) at.push_back(&s);
    }
    ASSERT_EQ(at.size(), 2u) << to_seconds(t);
    const Value now(to_seconds(t));
    EXPECT_TRUE((field(at[0]->value, "fast") == now) != (field(at[0]->value, "slow") == now))
        << "the first wave of the instant carries one of the two ticks: " << at[0]->value.str();
    EXPECT_EQ(field(at[1]->value, "fast"), now);
    EXPECT_EQ(field(at[1]->value, "slow"), now);
    EXPECT_TRUE(ready(at[1]->value));
  }
}

// W043 tells what to use instead of a Join of independent sources.
TEST(FlowLatest, TheJoinWarningPointsToIt) {
  Diagnostics diags;
  auto path = data_dir() / "bad" / "W043-join-of-independent-clocks.diagram.json";
  compile_file(path.string(), standard_library(), diags);
  bool pointed = false;
  for (const auto& d : diags.items()) {
    pointed |= d.code == "W043" && d.hint.find("flow.latest") != std::string::npos;
  }
  EXPECT_TRUE(pointed) << format_diagnostics(diags);
  const DiagnosticCode* code = find_diagnostic_code("W043");
  ASSERT_NE(code, nullptr);
  EXPECT_NE(code->explanation.find("flow.latest"), std::string_view::npos);
}

}  // namespace
}  // namespace formica
