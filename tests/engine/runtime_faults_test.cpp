// Faults at run time: invalid maths never crashes a run and never sends NaN down a wire.
// It becomes a fault record {block, code, message}, emitted on the block's `error` output
// when that is wired (a diagram can handle it), else recorded on the instance.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

// One root input `x` into a Calculate, its result on output `y` and, when error_wired, its
// faults on output `fault`.
std::shared_ptr<const Schedule> calculator(const std::string& expression, bool error_wired) {
  std::string text = R"({
    "format": "formica-diagram/1",
    "name": "calculator",
    "inputs": { "x": { "type": "number" } },
    "outputs": { "y": { "type": "number" }, "fault": { "type": "fault" } },
    "blocks": [ { "id": "calc", "type": "flow.calculate", "params": { "expression": ")" +
                     expression + R"(" } } ],
    "wires": [
      { "from": "inputs.x", "to": "calc.in" },
      { "from": "calc.out", "to": "outputs.y" })" +
                     std::string(error_wired ? R"(,
      { "from": "calc.error", "to": "outputs.fault" })"
                                             : "") +
                     R"(
    ]
  })";
  if (!error_wired) {  // an undriven declared output is an error: declare only `y`
    text.replace(text.find(R"(, "fault": { "type": "fault" })"),
                 std::string(R"(, "fault": { "type": "fault" })").size(), "");
  }
  Diagnostics diags;
  auto spec = load_diagram_text(text, "calculator.diagram.json", diags);
  EXPECT_TRUE(spec.has_value()) << format_diagnostics(diags);
  if (!spec) return nullptr;
  auto schedule = compile(*spec, standard_library(), diags);
  EXPECT_NE(schedule, nullptr) << format_diagnostics(diags);
  return schedule;
}

struct Emitted {
  std::string output;
  Time t;
  Value value;
};

struct Session {
  Runtime runtime;
  std::vector<Emitted> out;
  std::vector<FaultRecord> faults;  // as reported through on_fault

  explicit Session(std::shared_ptr<const Schedule> schedule) {
    runtime.add(std::move(schedule), "main");
    runtime.on_output([this](InstanceId, const std::string& output, Instant at, const Value& v) {
      out.push_back({output, at.t, v});
    });
    runtime.on_fault([this](InstanceId, const FaultRecord& f) { faults.push_back(f); });
    runtime.start();
  }
  void send(double seconds, double x) {
    runtime.post_input(0, "x", from_seconds(seconds), Value(x));
    runtime.run_until(from_seconds(seconds));
  }
};

TEST(RuntimeFaults, DivisionByZeroReachesAWiredErrorOutput) {
  auto schedule = calculator("10 / value", true);
  ASSERT_NE(schedule, nullptr);
  Session run(schedule);
  run.send(1.0, 0.0);
  ASSERT_EQ(run.out.size(), 1u);
  const Emitted& e = run.out[0];
  EXPECT_EQ(e.output, "fault");
  EXPECT_EQ(e.t, from_seconds(1.0));
  ASSERT_TRUE(e.value.is_record());
  EXPECT_EQ(e.value.type(), Type::fault());
  EXPECT_EQ(e.value.field(0).as_string(), "calc");           // block
  EXPECT_EQ(e.value.field(1).as_string(), "math.div_zero");  // code
  EXPECT_EQ(e.value.field(2).as_string(), "division by zero");
  // Handled by a wire, so not recorded as an unhandled fault.
  EXPECT_TRUE(run.runtime.instance(0).faults.empty());
  EXPECT_TRUE(run.faults.empty());

  // The diagram goes on working.
  run.send(2.0, 4.0);
  ASSERT_EQ(run.out.size(), 2u);
  EXPECT_EQ(run.out[1].output, "y");
  EXPECT_EQ(run.out[1].value.as_number(), 2.5);
}

TEST(RuntimeFaults, UnwiredFaultIsRecordedOnTheInstance) {
  auto schedule = calculator("10 / value", false);
  ASSERT_NE(schedule, nullptr);
  Session run(schedule);
  run.send(1.0, 0.0);
  EXPECT_TRUE(run.out.empty());  // no NaN, no infinity, nothing on `y`
  const auto& faults = run.runtime.instance(0).faults;
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].block, "calc");
  EXPECT_EQ(faults[0].code, "math.div_zero");
  EXPECT_FALSE(faults[0].message.empty());
  EXPECT_EQ(faults[0].at.t, from_seconds(1.0));
  ASSERT_EQ(run.faults.size(), 1u);  // and reported to the host
  EXPECT_EQ(run.faults[0].code, "math.div_zero");

  run.send(2.0, 5.0);
  ASSERT_EQ(run.out.size(), 1u);
  EXPECT_EQ(run.out[0].value.as_number(), 2.0);
  EXPECT_EQ(run.runtime.instance(0).faults.size(), 1u);
}

TEST(RuntimeFaults, InvalidMathsIsADomainFault) {
  for (const char* expression : {"sqrt(value)", "asin(value)", "log(value)"}) {
    auto schedule = calculator(expression, true);
    ASSERT_NE(schedule, nullptr) << expression;
    Session run(schedule);
    run.send(1.0, -2.0);
    ASSERT_EQ(run.out.size(), 1u) << expression;
    EXPECT_EQ(run.out[0].output, "fault") << expression;
    EXPECT_EQ(run.out[0].value.field(1).as_string(), "math.domain") << expression;
    EXPECT_NE(run.out[0].value.field(2).as_string().find('('), std::string::npos)
        << run.out[0].value.field(2).as_string();
  }
}

TEST(RuntimeFaults, IntegerDivisionByZeroIsAFault) {
  auto schedule = calculator("(int)value % 0", false);
  ASSERT_NE(schedule, nullptr);
  Session run(schedule);
  run.send(1.0, 7.0);
  ASSERT_EQ(run.runtime.instance(0).faults.size(), 1u);
  EXPECT_EQ(run.runtime.instance(0).faults[0].code, "math.div_zero");
  EXPECT_EQ(run.runtime.instance(0).faults[0].message, "integer division by zero");
}

TEST(RuntimeFaults, MathBlockDivisionByZeroIsAFault) {
  const char* text = R"({
    "format": "formica-diagram/1",
    "name": "divider",
    "inputs": { "x": { "type": "number" } },
    "blocks": [
      { "id": "zero", "type": "flow.calculate", "params": { "expression": "value * 0" } },
      { "id": "div", "type": "math.div" }
    ],
    "wires": [
      { "from": "inputs.x", "to": "div.a" },
      { "from": "inputs.x", "to": "zero.in" },
      { "from": "zero.out", "to": "div.b" }
    ]
  })";
  Diagnostics diags;
  auto spec = load_diagram_text(text, "divider.diagram.json", diags);
  ASSERT_TRUE(spec.has_value());
  auto schedule = compile(*spec, standard_library(), diags);
  ASSERT_NE(schedule, nullptr) << format_diagnostics(diags);
  Session run(schedule);
  run.send(1.0, 3.0);
  ASSERT_EQ(run.runtime.instance(0).faults.size(), 1u);
  EXPECT_EQ(run.runtime.instance(0).faults[0].block, "div");
  EXPECT_EQ(run.runtime.instance(0).faults[0].code, "math.div_zero");
}

}  // namespace
}  // namespace formica
