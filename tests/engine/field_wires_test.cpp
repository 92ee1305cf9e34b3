// Wire ends that name a field of a record: "from": "law.out.left" (docs/diagram-format.md,
// "Field wire ends"). The loader parses the field path of a from end; the compiler puts one
// hidden formica.field node per distinct field between the port and the wires that name it,
// checks the field when the producer is typed (E027) and gives the wires the field's type.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"
#include "support/paths.h"

namespace formica {
namespace {

struct Compiled {
  std::shared_ptr<const Schedule> schedule;
  Diagnostics diags;
};

// A diagram written here, as if it were a file in tests/data/sub/ (so that its sub-diagram
// types resolve there).
Compiled compile_text(const std::string& text) {
  Compiled c;
  const std::string file = (testing::data_dir() / "sub" / "field_wires.diagram.json").string();
  auto spec = load_diagram_text(text, file, c.diags);
  if (spec) c.schedule = compile(*spec, standard_library(), c.diags);
  return c;
}

std::string diagram(const std::string& inputs, const std::string& outputs,
                    const std::string& blocks, const std::string& wires) {
  return R"({ "format": "formica-diagram/1", "name": "fields", "inputs": { )" + inputs +
         R"( }, "outputs": { )" + outputs + R"( }, "blocks": [ )" + blocks + R"( ], "wires": [ )" +
         wires + " ] }";
}

// Sends `value` to each input in `inputs` in one wave each, at 1 ms, 2 ms, ...; the last
// value of every root output.
std::map<std::string, Value> run_once(const std::shared_ptr<const Schedule>& s,
                                      const std::vector<std::pair<std::string, Value>>& inputs) {
  Runtime runtime;
  InstanceId id = runtime.add(s, "main");
  std::map<std::string, Value> out;
  runtime.on_output(
      [&](InstanceId, const std::string& name, Instant, const Value& v) { out[name] = v; });
  runtime.start();
  Time at = kMillisecond;
  for (const auto& [input, value] : inputs) {
    runtime.post_input(id, input, at, value);
    at += kMillisecond;
  }
  runtime.run_until(at);
  return out;
}

int field_nodes(const Schedule& s) {
  int n = 0;
  for (const auto& b : s.blocks) n += b.info->type == "formica.field";
  return n;
}

// The one diagnostic of `code`, checked to be the only one.
const Diagnostic& only(const Compiled& c, std::string_view code) {
  static const Diagnostic none;
  EXPECT_EQ(c.schedule, nullptr);
  EXPECT_EQ(c.diags.items().size(), 1u) << format_diagnostics(c.diags);
  for (const auto& d : c.diags.items()) {
    if (d.code == code) return d;
  }
  ADD_FAILURE() << "no " << code << " among:\n" << format_diagnostics(c.diags);
  return none;
}

const std::string kPose = R"("self": { "type": "pose" })";
const Value kSelf = Value::pose(1.5, -2.0, 0.25);

// ------------------------------------------------------------------------------------------
// Loading

TEST(FieldWires, TheFromEndKeepsItsFieldPath) {
  Diagnostics diags;
  auto spec = load_diagram_text(
      R"({ "format": "formica-diagram/1", "wires": [ { "from": "j.out.p.x", "to": "k.in" } ] })",
      "load.diagram.json", diags);
  ASSERT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  ASSERT_EQ(spec->wires.size(), 1u);
  const Endpoint& from = spec->wires[0].from;
  EXPECT_EQ(from.block, "j");
  EXPECT_EQ(from.port, "out");
  EXPECT_EQ(from.fields, (std::vector<std::string>{"p", "x"}));
  EXPECT_TRUE(spec->wires[0].to.fields.empty());
}

TEST(FieldWires, EndpointTextRoundTrips) {
  for (const char* text : {"tick.out", "inputs.self.heading", "j.out.p.x", "nav.pose.x"}) {
    Endpoint e;
    ASSERT_TRUE(parse_endpoint(text, e)) << text;
    EXPECT_EQ(endpoint_text(e), text);
  }
  for (const char* text : {"tick", "a..b", "a.b.", "a.b..c", "a.b.9x", "a.b.c-d", ".a.b"}) {
    Endpoint e;
    EXPECT_FALSE(parse_endpoint(text, e)) << text;
  }
}

TEST(FieldWires, AFieldOnTheToEndIsE023) {
  Compiled c = compile_text(diagram(kPose, R"("x": { "type": "number" })", "",
                                    R"({ "from": "inputs.self", "to": "outputs.x.value" })"));
  const Diagnostic* d = nullptr;
  for (const auto& item : c.diags.items()) {
    if (item.code == "E023") d = &item;
  }
  ASSERT_NE(d, nullptr) << format_diagnostics(c.diags);
  EXPECT_EQ(d->message,
            "wire 0: 'to' 'outputs.x.value' names a field of 'outputs.x'; a wire ends at a whole "
            "port");
  EXPECT_EQ(d->hint,
            "only a wire's \"from\" end may name a field of the record it carries; write "
            "\"outputs.x\"");
  EXPECT_EQ(d->loc.pointer, "/wires/0/to");
}

TEST(FieldWires, AMalformedFieldIsE023NamingIt) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"inputs.self.9x", "wire 0: 'from' 'inputs.self.9x' has an invalid field name '9x'"},
      {"inputs.self.", "wire 0: 'from' 'inputs.self.' has an empty field name"},
      {"inputs.self..x", "wire 0: 'from' 'inputs.self..x' has an empty field name"},
      {"inputs.self.x-y", "wire 0: 'from' 'inputs.self.x-y' has an invalid field name 'x-y'"},
      // A bad block or port is reported as before.
      {"inputs..x", "wire 0: 'from' 'inputs..x' is not block.port"},
      {"inputs", "wire 0: 'from' 'inputs' is not block.port"},
  };
  for (const auto& [from, message] : cases) {
    Compiled c = compile_text(diagram(kPose, R"("x": { "type": "number" })", "",
                                      R"({ "from": ")" + from + R"(", "to": "outputs.x" })"));
    const Diagnostic* d = nullptr;
    for (const auto& item : c.diags.items()) {
      if (item.code == "E023") d = &item;
    }
    ASSERT_NE(d, nullptr) << from << ":\n" << format_diagnostics(c.diags);
    EXPECT_EQ(d->message, message) << from;
    EXPECT_EQ(d->loc.pointer, "/wires/0/from") << from;
  }
}

// ------------------------------------------------------------------------------------------
// Values

TEST(FieldWires, AFieldOfADiagramInputReachesADiagramOutput) {
  Compiled c = compile_text(diagram(
      kPose, R"("heading": { "type": "number" }, "x2": { "type": "number" })",
      R"({ "id": "twice", "type": "flow.calculate", "params": { "expression": "value * 2" } })",
      R"({ "from": "inputs.self.heading", "to": "outputs.heading" },
                 { "from": "inputs.self.x", "to": "twice.in" },
                 { "from": "twice.out", "to": "outputs.x2" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  EXPECT_TRUE(c.diags.items().empty()) << format_diagnostics(c.diags);
  auto out = run_once(c.schedule, {{"self", kSelf}});
  EXPECT_EQ(out["heading"], Value(0.25));
  EXPECT_EQ(out["x2"], Value(3.0));
}

TEST(FieldWires, ANestedFieldOfAJoinArrives) {
  // The join's output is typed in its setup, before the field node's in the order.
  Compiled c = compile_text(
      diagram(kPose, R"("z": { "type": "number" }, "k": { "type": "number" })",
              R"({ "id": "j", "type": "flow.join", "params": { "inputs": ["p", "k"] } },
         { "id": "turn", "type": "flow.calculate", "params": { "expression": "value.heading * 4" } })",
              R"({ "from": "inputs.self", "to": "j.p" },
         { "from": "inputs.self", "to": "turn.in" },
         { "from": "turn.out", "to": "j.k" },
         { "from": "j.out.p.z", "to": "outputs.z" },
         { "from": "j.out.k", "to": "outputs.k" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  auto out = run_once(c.schedule, {{"self", kSelf}});
  EXPECT_EQ(out["z"], Value(-2.0));
  EXPECT_EQ(out["k"], Value(1.0));
  EXPECT_GE(c.schedule->find_block("j.out.p.z"), 0);
}

TEST(FieldWires, AFieldOfASubDiagramOutputArrives) {
  // pose_relay passes its pose on, and names a field inside itself (inputs.self.heading).
  Compiled c =
      compile_text(diagram(kPose, R"("x": { "type": "number" }, "heading": { "type": "number" })",
                           R"({ "id": "nav", "type": "pose_relay" })",
                           R"({ "from": "inputs.self", "to": "nav.self" },
         { "from": "nav.pose.x", "to": "outputs.x" },
         { "from": "nav.heading", "to": "outputs.heading" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  EXPECT_TRUE(c.diags.items().empty()) << format_diagnostics(c.diags);
  auto out = run_once(c.schedule, {{"self", kSelf}});
  EXPECT_EQ(out["x"], Value(1.5));
  EXPECT_EQ(out["heading"], Value(0.25));
  // Paths as elsewhere: the sub-diagram's own field node is prefixed with its block's path.
  EXPECT_GE(c.schedule->find_block("nav.pose.x"), 0);
  EXPECT_GE(c.schedule->find_block("nav/inputs.self.heading"), 0);
}

TEST(FieldWires, AnIntFieldWidensAtANumberInput) {
  // flow.data's record {count: int, gain: number}; count meets number inputs: math.add's,
  // and the number input of the offset sub-diagram, whose boundary widens it.
  Compiled c = compile_text(diagram(
      R"("go": { "type": "bool" })", R"("sum": { "type": "number" }, "y": { "type": "number" })",
      R"({ "id": "d", "type": "flow.data", "params": { "value": { "count": 2, "gain": 0.5 } } },
         { "id": "add", "type": "math.add" },
         { "id": "off", "type": "offset", "params": { "k": 10 } })",
      R"({ "from": "inputs.go", "to": "d.trigger" },
         { "from": "d.out.count", "to": "add.a" },
         { "from": "d.out.gain", "to": "add.b" },
         { "from": "d.out.count", "to": "off.x" },
         { "from": "add.out", "to": "outputs.sum" },
         { "from": "off.y", "to": "outputs.y" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  EXPECT_TRUE(c.diags.items().empty()) << format_diagnostics(c.diags);
  const int count = c.schedule->find_block("d.out.count");
  ASSERT_GE(count, 0);
  EXPECT_EQ(c.schedule->meta[static_cast<size_t>(count)].outputs[0].type, Type::integer());
  auto out = run_once(c.schedule, {{"go", Value(true)}});
  EXPECT_EQ(out["sum"], Value(2.5));
  ASSERT_TRUE(out["y"].is_number()) << out["y"].str();
  EXPECT_EQ(out["y"], Value(12.0));
}

// ------------------------------------------------------------------------------------------
// The hidden node

TEST(FieldWires, OneNodePerDistinctFieldSharedByItsWires) {
  Compiled c = compile_text(diagram(
      kPose, R"("a": { "type": "number" }, "b": { "type": "number" }, "z": { "type": "number" })",
      R"({ "id": "twice", "type": "flow.calculate", "params": { "expression": "value * 2" } },
         { "id": "thrice", "type": "flow.calculate", "params": { "expression": "value * 3" } })",
      R"({ "from": "inputs.self.x", "to": "twice.in" },
         { "from": "inputs.self.x", "to": "thrice.in" },
         { "from": "inputs.self.z", "to": "outputs.z" },
         { "from": "twice.out", "to": "outputs.a" },
         { "from": "thrice.out", "to": "outputs.b" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  const Schedule& s = *c.schedule;
  EXPECT_EQ(field_nodes(s), 2);
  const int x = s.find_block("inputs.self.x");
  ASSERT_GE(x, 0);
  const uint32_t x_slot = s.blocks[static_cast<size_t>(x)].out_begin;
  for (const char* consumer : {"twice", "thrice"}) {
    const int b = s.find_block(consumer);
    ASSERT_GE(b, 0) << consumer;
    EXPECT_EQ(s.input_slots[s.blocks[static_cast<size_t>(b)].in_begin], x_slot) << consumer;
  }
  auto out = run_once(c.schedule, {{"self", kSelf}});
  EXPECT_EQ(out["a"], Value(3.0));
  EXPECT_EQ(out["b"], Value(4.5));
  EXPECT_EQ(out["z"], Value(-2.0));
}

TEST(FieldWires, TheScheduleDoesNotDependOnTheOrderOfWires) {
  const std::string blocks =
      R"({ "id": "twice", "type": "flow.calculate", "params": { "expression": "value * 2" } })";
  const std::string outputs = R"("a": { "type": "number" }, "z": { "type": "number" })";
  const std::vector<std::string> wires = {R"({ "from": "inputs.self.x", "to": "twice.in" })",
                                          R"({ "from": "inputs.self.z", "to": "outputs.z" })",
                                          R"({ "from": "twice.out", "to": "outputs.a" })"};
  Compiled forward =
      compile_text(diagram(kPose, outputs, blocks, wires[0] + ", " + wires[1] + ", " + wires[2]));
  Compiled backward =
      compile_text(diagram(kPose, outputs, blocks, wires[2] + ", " + wires[1] + ", " + wires[0]));
  ASSERT_NE(forward.schedule, nullptr) << format_diagnostics(forward.diags);
  ASSERT_NE(backward.schedule, nullptr) << format_diagnostics(backward.diags);
  std::vector<std::string> a;
  std::vector<std::string> b;
  for (const auto& m : forward.schedule->meta) a.push_back(m.path);
  for (const auto& m : backward.schedule->meta) b.push_back(m.path);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, (std::vector<std::string>{"inputs.self", "inputs.self.x", "inputs.self.z",
                                         "outputs.z", "twice", "outputs.a"}));
}

TEST(FieldWires, WiresThroughTheNodeRaiseNoConnectionWarnings) {
  // Nothing is "never connected" (W026), "never driven" (E062) or "never reached" (W044).
  Compiled c =
      compile_text(diagram(kPose, R"("heading": { "type": "number" }, "v": { "type": "vec2" })",
                           R"({ "id": "place", "type": "math.make_vec2" })",
                           R"({ "from": "inputs.self.x", "to": "place.x" },
         { "from": "inputs.self.z", "to": "place.z" },
         { "from": "place.out", "to": "outputs.v" },
         { "from": "inputs.self.heading", "to": "outputs.heading" })"));
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  EXPECT_TRUE(c.diags.items().empty()) << format_diagnostics(c.diags);
  auto out = run_once(c.schedule, {{"self", kSelf}});
  EXPECT_EQ(out["v"], Value::vec2(1.5, -2.0));
}

TEST(FieldWires, ABlockBeyondAnUnreachedFieldIsStillNeverReached) {
  // The field node itself is the engine's: W044 names the user's block only.
  Compiled c = compile_text(R"({
    "format": "formica-diagram/1", "name": "unreached",
    "variables": { "where": { "type": "pose", "initial": { "x": 0, "z": 0, "heading": 0 } } },
    "blocks": [
      { "id": "store", "type": "flow.variable", "params": { "name": "where" } },
      { "id": "next", "type": "flow.calculate", "params": { "expression": "value + 1" } }
    ],
    "wires": [ { "from": "store.value.x", "to": "next.in" } ]
  })");
  ASSERT_NE(c.schedule, nullptr) << format_diagnostics(c.diags);
  std::vector<std::string> blocks;
  for (const auto& d : c.diags.items()) {
    if (d.code == "W044") blocks.push_back(d.block);
  }
  EXPECT_EQ(blocks, (std::vector<std::string>{"next"})) << format_diagnostics(c.diags);
}

TEST(FieldWires, ABadPortWithAFieldIsReportedOnceAsBefore) {
  // E061 and E022 for the ports; what the wires were meant for is not also reported as
  // never connected (W026) or never driven (E062).
  Compiled c = compile_text(diagram(
      kPose, R"("a": { "type": "number" })",
      R"({ "id": "twice", "type": "flow.calculate", "params": { "expression": "value * 2" } })",
      R"({ "from": "inputs.slf.x", "to": "twice.in" }, { "from": "twice.outt.x", "to": "outputs.a" })"));
  EXPECT_EQ(c.schedule, nullptr);
  std::vector<std::string> codes;
  for (const auto& d : c.diags.items()) codes.push_back(d.code);
  EXPECT_EQ(codes, (std::vector<std::string>{"E061", "E022"})) << format_diagnostics(c.diags);
}

// ------------------------------------------------------------------------------------------
// Errors

TEST(FieldWires, AMissingFieldListsTheFieldsTheRecordHas) {
  Compiled c = compile_text(diagram(kPose, R"("h": { "type": "number" })", "",
                                    R"({ "from": "inputs.self.headng", "to": "outputs.h" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message,
            "wire inputs.self.headng -> outputs.h: inputs.self (pose) has no field "
            "'headng'");
  EXPECT_EQ(d.hint, "its fields are: x, z, heading (did you mean 'heading'?)");
  EXPECT_EQ(d.loc.pointer, "/wires/0/from");
  EXPECT_EQ(d.block, "inputs.self.headng");
}

TEST(FieldWires, AMissingNestedFieldNamesThePartRead) {
  Compiled c = compile_text(
      diagram(kPose, R"("h": { "type": "number" })",
              R"({ "id": "j", "type": "flow.join", "params": { "inputs": ["p", "k"] } })",
              R"({ "from": "inputs.self", "to": "j.p" }, { "from": "inputs.self.x", "to": "j.k" },
         { "from": "j.out.p.speed", "to": "outputs.h" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message, "wire j.out.p.speed -> outputs.h: j.out.p (pose) has no field 'speed'");
  EXPECT_EQ(d.hint, "its fields are: x, z, heading");
}

TEST(FieldWires, AFieldSharedByTwoWiresIsReportedOnce) {
  Compiled c = compile_text(diagram(
      kPose, R"("a": { "type": "number" }, "b": { "type": "number" })", "",
      R"({ "from": "inputs.self.y", "to": "outputs.a" }, { "from": "inputs.self.y", "to": "outputs.b" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message, "wire inputs.self.y -> outputs.a: inputs.self (pose) has no field 'y'");
}

TEST(FieldWires, AFieldOfANumberIsE027) {
  // The calculation's output is a number, known only from its setup.
  Compiled c = compile_text(diagram(
      kPose, R"("h": { "type": "number" })",
      R"({ "id": "turn", "type": "flow.calculate", "params": { "expression": "value.heading" } })",
      R"({ "from": "inputs.self", "to": "turn.in" }, { "from": "turn.out.x", "to": "outputs.h" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message,
            "wire turn.out.x -> outputs.h: turn.out is number, not a record: it has no field 'x'");
  EXPECT_EQ(
      d.hint,
      "only records (pose, vec2, a flow.join's output, ...) have fields; wire \"turn.out\" for "
      "the whole value");
}

TEST(FieldWires, AFieldOfAFieldThatIsNoRecordIsE027) {
  Compiled c = compile_text(diagram(kPose, R"("h": { "type": "number" })", "",
                                    R"({ "from": "inputs.self.x.y", "to": "outputs.h" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message,
            "wire inputs.self.x.y -> outputs.h: inputs.self.x is number, not a "
            "record: it has no field 'y'");
}

TEST(FieldWires, AFieldOfAnyIsE027WithAHintToTypeTheProducer) {
  Compiled c = compile_text(diagram(R"("m": { "type": "any" })", R"("h": { "type": "number" })", "",
                                    R"({ "from": "inputs.m.x", "to": "outputs.h" })"));
  const Diagnostic& d = only(c, "E027");
  EXPECT_EQ(d.message,
            "wire inputs.m.x -> outputs.h: inputs.m has type any, so its field 'x' cannot be "
            "checked");
  EXPECT_NE(d.hint.find("give the value a record type"), std::string::npos) << d.hint;
}

TEST(FieldWires, TheConsumerIsCheckedAgainstTheFieldsType) {
  Compiled c = compile_text(diagram(kPose, R"("b": { "type": "bool" })",
                                    R"({ "id": "no", "type": "logic.not" })",
                                    R"({ "from": "inputs.self.heading", "to": "no.x" },
                                       { "from": "no.out", "to": "outputs.b" })"));
  const Diagnostic& d = only(c, "E040");
  EXPECT_EQ(d.message,
            "type mismatch on wire inputs.self.heading -> no.x: number does not fit input 'x' "
            "(bool)");
  EXPECT_EQ(d.loc.pointer, "/wires/0/to");
}

}  // namespace
}  // namespace formica
