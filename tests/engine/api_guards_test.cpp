// Misuse of the public engine API throws, in every build, with a message that names the
// function, the instance and the block or port (issue 9). Each test here fails if its
// guard is removed: the call would crash, or silently do nothing, instead.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/cases.h"
#include "engine/run/harness.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::shared_ptr<const Schedule> compile_text(const std::string& text) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, "guards.diagram.json", diags);
  EXPECT_TRUE(spec.has_value()) << format_diagnostics(diags);
  if (!spec) return nullptr;
  auto schedule = compile(*spec, standard_library(), diags);
  EXPECT_NE(schedule, nullptr) << format_diagnostics(diags);
  return schedule;
}

// inputs.x (number) -> calc (value * 2) -> outputs.y (number).
std::shared_ptr<const Schedule> doubler() {
  static auto s = compile_text(R"({
    "format": "formica-diagram/1",
    "name": "doubler",
    "inputs": { "x": { "type": "number" } },
    "outputs": { "y": { "type": "number" } },
    "blocks": [ { "id": "calc", "type": "flow.calculate", "params": { "expression": "value * 2" } } ],
    "wires": [ { "from": "inputs.x", "to": "calc.in" }, { "from": "calc.out", "to": "outputs.y" } ]
  })");
  return s;
}

// inputs.s (string) -> outputs.t (string).
std::shared_ptr<const Schedule> echo() {
  static auto s = compile_text(R"({
    "format": "formica-diagram/1",
    "name": "echo",
    "inputs": { "s": { "type": "string" } },
    "outputs": { "t": { "type": "string" } },
    "blocks": [ { "id": "bang", "type": "flow.calculate", "params": { "expression": "value + \"!\"" } } ],
    "wires": [ { "from": "inputs.s", "to": "bang.in" }, { "from": "bang.out", "to": "outputs.t" } ]
  })");
  return s;
}

uint32_t block_of(const Schedule& s, const char* path) {
  int b = s.find_block(path);
  EXPECT_GE(b, 0) << path;
  return static_cast<uint32_t>(b);
}

// A started runtime with one doubler named "main" (id 0).
struct Started {
  Runtime runtime;
  std::vector<Value> out;
  Started() {
    runtime.add(doubler(), "main");
    runtime.on_output(
        [this](InstanceId, const std::string&, Instant, const Value& v) { out.push_back(v); });
    runtime.start();
  }
};

// --- Runtime::post ------------------------------------------------------------------------

TEST(RuntimeGuards, PostToABlockWithoutAnEventFunctionThrows) {
  // It used to call a null event function: SIGSEGV.
  Started r;
  const uint32_t calc = block_of(*doubler(), "calc");
  EXPECT_THAT([&] { r.runtime.post(0, calc, kSecond, Value(1.0)); },
              ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("Runtime::post"), HasSubstr("'calc'"), HasSubstr("flow.calculate"),
                  HasSubstr("instance 'main'"), HasSubstr("no event function"))));
  EXPECT_FALSE(r.runtime.next_event().has_value()) << "nothing was queued";
  r.runtime.run_until(2 * kSecond);  // without the guard: a call through a null pointer
}

TEST(RuntimeGuards, PostToAnUnknownInstanceThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.post(5, 0, kSecond, Value(1.0)); },
              ThrowsMessage<std::out_of_range>(AllOf(
                  HasSubstr("Runtime::post"), HasSubstr("no instance 5"), HasSubstr("has 1"))));
}

TEST(RuntimeGuards, PostToABlockOutOfRangeThrows) {
  Started r;
  EXPECT_THAT(
      [&] { r.runtime.post(0, 99, kSecond, Value(1.0)); },
      ThrowsMessage<std::out_of_range>(AllOf(
          HasSubstr("Runtime::post"), HasSubstr("instance 'main'"), HasSubstr("no block 99"))));
}

TEST(RuntimeGuards, PostInThePastThrows) {
  Started r;
  r.runtime.run_until(2 * kSecond);
  const uint32_t x = static_cast<uint32_t>(doubler()->find_input("x"));
  EXPECT_THAT([&] { r.runtime.post(0, x, kSecond, Value(1.0)); },
              ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("Runtime::post"), HasSubstr("instance 'main'"), HasSubstr("'inputs.x'"),
                  HasSubstr("at 1 s, in the past"), HasSubstr("now is 2 s"))));
  // At now is not the past: it runs in the next microstep.
  r.runtime.post(0, x, 2 * kSecond, Value(1.0));
  r.runtime.run_until(2 * kSecond);
  EXPECT_EQ(r.out, std::vector<Value>{Value(2.0)});
}

TEST(RuntimeGuards, PostBeforeStartThrows) {
  Runtime runtime;
  runtime.add(doubler(), "main");
  const uint32_t x = static_cast<uint32_t>(doubler()->find_input("x"));
  EXPECT_THAT(
      [&] { runtime.post(0, x, kSecond, Value(1.0)); },
      ThrowsMessage<std::logic_error>(AllOf(
          HasSubstr("Runtime::post"), HasSubstr("instance 'main'"), HasSubstr("before start()"))));
}

// --- Runtime::post_input ------------------------------------------------------------------

TEST(RuntimeGuards, PostInputToAnUnknownInputThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.post_input(0, "z", kSecond, Value(1.0)); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::post_input"), HasSubstr("instance 'main'"),
                        HasSubstr("no input 'z'"), HasSubstr("(inputs: x)"))));
}

TEST(RuntimeGuards, PostInputToAnUnknownInstanceThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.post_input(1, "x", kSecond, Value(1.0)); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("Runtime::post_input"), HasSubstr("no instance 1"))));
}

TEST(RuntimeGuards, PostInputOfTheWrongTypeThrows) {
  Started r;
  EXPECT_THAT(
      [&] { r.runtime.post_input(0, "x", kSecond, Value("ten")); },
      ThrowsMessage<std::invalid_argument>(AllOf(
          HasSubstr("Runtime::post_input"), HasSubstr("input 'x'"), HasSubstr("instance 'main'"),
          HasSubstr("takes number"), HasSubstr("\"ten\" (string)"))));
  // An int widens to a number port, as on a wire.
  r.runtime.post_input(0, "x", kSecond, Value(3));
  r.runtime.run_until(kSecond);
  EXPECT_EQ(r.out, std::vector<Value>{Value(6.0)});
}

TEST(RuntimeGuards, PostInputInThePastThrows) {
  Started r;
  r.runtime.run_until(kSecond);
  EXPECT_THAT([&] { r.runtime.post_input(0, "x", kSecond / 2, Value(1.0)); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::post_input"), HasSubstr("input 'x'"),
                        HasSubstr("instance 'main'"), HasSubstr("in the past"))));
}

TEST(RuntimeGuards, PostInputBeforeStartThrows) {
  Runtime runtime;
  runtime.add(doubler(), "main");
  EXPECT_THAT([&] { runtime.post_input(0, "x", kSecond, Value(1.0)); },
              ThrowsMessage<std::logic_error>(
                  AllOf(HasSubstr("Runtime::post_input"), HasSubstr("before start()"))));
}

// --- Runtime::add, start, run_until -------------------------------------------------------

TEST(RuntimeGuards, AddAfterStartThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.add(doubler(), "late"); },
              ThrowsMessage<std::logic_error>(AllOf(HasSubstr("Runtime::add"), HasSubstr("'late'"),
                                                    HasSubstr("after start()"))));
  EXPECT_EQ(r.runtime.instance_count(), 1u);
}

TEST(RuntimeGuards, AddWithoutAScheduleThrows) {
  Runtime runtime;
  EXPECT_THAT([&] { runtime.add(nullptr, "empty"); },
              ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("Runtime::add"), HasSubstr("'empty'"), HasSubstr("no schedule"))));
}

TEST(RuntimeGuards, AddTwiceUnderOneNameThrows) {
  Runtime runtime;
  runtime.add(doubler(), "main");
  EXPECT_THAT([&] { runtime.add(doubler(), "main"); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::add"), HasSubstr("'main' already exists"))));
}

TEST(RuntimeGuards, StartTwiceThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.start(); },
              ThrowsMessage<std::logic_error>(HasSubstr("Runtime::start: already started")));
}

TEST(RuntimeGuards, RunUntilBackwardsThrows) {
  Started r;
  r.runtime.run_until(2 * kSecond);
  EXPECT_THAT([&] { r.runtime.run_until(kSecond); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::run_until"), HasSubstr("1 s is before now (2 s)"))));
  r.runtime.run_until(2 * kSecond);  // standing still is fine
}

// --- Runtime::connect ---------------------------------------------------------------------

struct Two {
  Runtime runtime;
  InstanceId a = runtime.add(doubler(), "a");
  InstanceId b = runtime.add(doubler(), "b");
  InstanceId e = runtime.add(echo(), "e");
};

TEST(RuntimeGuards, ConnectAnUnknownOutputThrows) {
  Two t;
  EXPECT_THAT([&] { t.runtime.connect(t.a, "out", t.b, "x"); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::connect"),
                        HasSubstr("instance 'a' has no output 'out'"), HasSubstr("(outputs: y)"))));
}

TEST(RuntimeGuards, ConnectAnUnknownInputThrows) {
  Two t;
  EXPECT_THAT([&] { t.runtime.connect(t.a, "y", t.b, "in"); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::connect"), HasSubstr("instance 'b' has no input 'in'"),
                        HasSubstr("(inputs: x)"))));
}

TEST(RuntimeGuards, ConnectAnUnknownInstanceThrows) {
  Two t;
  EXPECT_THAT([&] { t.runtime.connect(t.a, "y", 7, "x"); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("Runtime::connect"), HasSubstr("no instance 7"))));
}

TEST(RuntimeGuards, ConnectPortsOfDifferentTypesThrows) {
  Two t;
  EXPECT_THAT([&] { t.runtime.connect(t.a, "y", t.e, "s"); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::connect"), HasSubstr("'a'.y -> 'e'.s"),
                        HasSubstr("carries number"), HasSubstr("takes string"))));
  t.runtime.connect(t.a, "y", t.b, "x");  // number to number is fine
}

TEST(RuntimeGuards, ConnectAfterStartThrows) {
  Two t;
  t.runtime.start();
  EXPECT_THAT(
      [&] { t.runtime.connect(t.a, "y", t.b, "x"); },
      ThrowsMessage<std::logic_error>(AllOf(
          HasSubstr("Runtime::connect"), HasSubstr("'a'.y -> 'b'.x"), HasSubstr("after start()"))));
}

// --- Runtime::notify, subscribed, instance --------------------------------------------------

TEST(RuntimeGuards, NotifyAnUnknownInstanceThrows) {
  Started r;
  int gps = r.runtime.channel("gps");
  EXPECT_THAT([&] { r.runtime.notify(3, gps, kSecond, Value()); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("Runtime::notify"), HasSubstr("no instance 3"))));
}

TEST(RuntimeGuards, NotifyAnUnknownChannelThrows) {
  Started r;
  EXPECT_THAT([&] { r.runtime.notify(0, 42, kSecond, Value()); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::notify"), HasSubstr("no channel 42"))));
  EXPECT_THAT([&] { (void)r.runtime.subscribed(0, -1); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("Runtime::subscribed"), HasSubstr("no channel -1"))));
}

TEST(RuntimeGuards, NotifyInThePastThrows) {
  Started r;
  int gps = r.runtime.channel("gps");
  r.runtime.run_until(kSecond);
  EXPECT_THAT(
      [&] { r.runtime.notify(0, gps, 0, Value()); },
      ThrowsMessage<std::invalid_argument>(AllOf(
          HasSubstr("Runtime::notify"), HasSubstr("instance 'main'"), HasSubstr("in the past"))));
  r.runtime.notify(0, gps, kSecond, Value());  // nobody listens: no wave, no error
}

TEST(RuntimeGuards, NotifyBeforeStartThrows) {
  Runtime runtime;
  runtime.add(doubler(), "main");
  int gps = runtime.channel("gps");
  EXPECT_THAT([&] { runtime.notify(0, gps, kSecond, Value()); },
              ThrowsMessage<std::logic_error>(
                  AllOf(HasSubstr("Runtime::notify"), HasSubstr("before start()"))));
}

TEST(RuntimeGuards, AnUnknownInstanceThrows) {
  Started r;
  EXPECT_THAT([&] { (void)r.runtime.instance(1); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("Runtime::instance"), HasSubstr("no instance 1"))));
  EXPECT_THAT([&] { (void)r.runtime.subscribed(2, r.runtime.channel("gps")); },
              ThrowsMessage<std::out_of_range>(
                  AllOf(HasSubstr("Runtime::subscribed"), HasSubstr("no instance 2"))));
  EXPECT_EQ(r.runtime.find_instance("nobody"), -1);
}

// --- BlockHarness -------------------------------------------------------------------------

TEST(HarnessGuards, FiringAnUnknownInputThrows) {
  BlockHarness h(standard_library(), "math.add");
  ASSERT_TRUE(h.ok());
  EXPECT_THAT(
      [&] {
        h.fire({{"c", 1.0}});
      },
      ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("BlockHarness::fire"),
                                                 HasSubstr("'math.add'"), HasSubstr("no input 'c'"),
                                                 HasSubstr("(inputs: a, b)"))));
}

TEST(HarnessGuards, FiringAValueOfTheWrongTypeThrows) {
  BlockHarness h(standard_library(), "math.add");
  ASSERT_TRUE(h.ok());
  EXPECT_THAT(
      [&] {
        h.fire({{"a", Value("one")}, {"b", 2.0}});
      },
      ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("BlockHarness::fire"),
                                                 HasSubstr("input 'a'"), HasSubstr("'math.add'"),
                                                 HasSubstr("takes number"))));
}

TEST(HarnessGuards, GoingBackInTimeThrows) {
  BlockHarness h(standard_library(), "math.add");
  ASSERT_TRUE(h.ok());
  h.fire({{"a", 1.0}, {"b", 2.0}}, 1.0);
  EXPECT_THAT(
      [&] {
        h.fire({{"a", 1.0}, {"b", 2.0}}, 0.5);
      },
      ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("BlockHarness::fire"),
                                                 HasSubstr("'math.add'"),
                                                 HasSubstr("at 0.5 s, before now (1 s)"))));
  EXPECT_THAT([&] { h.advance(0.5); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("BlockHarness::advance"), HasSubstr("before now"))));
  EXPECT_THAT([&] { h.notify("gps", Value(), 0.5); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("BlockHarness::notify"), HasSubstr("before now"))));
  EXPECT_EQ(h.fire({{"a", 1.0}, {"b", 2.0}}, 1.0).at("out"), Value(3.0)) << "now is fine";
}

TEST(HarnessGuards, RunningABlockThatDidNotCompileThrows) {
  BlockHarness h(standard_library(), "math.nope");
  ASSERT_FALSE(h.ok());
  EXPECT_THAT([&] { h.fire({}); },
              ThrowsMessage<std::logic_error>(AllOf(HasSubstr("BlockHarness::fire"),
                                                    HasSubstr("'math.nope' did not compile"),
                                                    HasSubstr("E010"))));
  EXPECT_THAT([&] { h.advance(1.0); },
              ThrowsMessage<std::logic_error>(HasSubstr("BlockHarness::advance")));
  EXPECT_THAT([&] { h.notify("gps", Value(), 1.0); },
              ThrowsMessage<std::logic_error>(HasSubstr("BlockHarness::notify")));
}

TEST(HarnessGuards, BadInputTypesThrow) {
  EXPECT_THAT(
      [&] {
        BlockHarness(standard_library(), "math.add", {}, {{"c", "number"}});
      },
      ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("BlockHarness"), HasSubstr("'math.add'"),
                                                 HasSubstr("input_types names 'c'"))));
  EXPECT_THAT(
      [&] {
        BlockHarness(standard_library(), "math.add", {}, {{"a", "numbr"}});
      },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("'math.add'"), HasSubstr("unknown type 'numbr'"))));
}

TEST(HarnessGuards, BadParamsAndVariablesThrow) {
  EXPECT_THAT(
      [&] { BlockHarness(standard_library(), "math.add", nlohmann::ordered_json::array()); },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("'math.add'"), HasSubstr("params must be a JSON object"))));
  EXPECT_THAT(
      [&] {
        BlockHarness(standard_library(), "flow.variable", {{"name", "n"}}, {},
                     {{"n", {{"type", "number"}}}});
      },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("'flow.variable'"), HasSubstr("variable 'n' needs"))));
}

// --- Case files: what would misuse the runtime is a failure of the case ---------------------

TEST(CaseGuards, AStepBeforeThePreviousOneFailsTheCase) {
  const auto file = std::filesystem::temp_directory_path() / "formica-guards.cases.json";
  {
    std::ofstream out(file);
    out << R"({
      "format": "formica-cases/1",
      "diagram": {
        "format": "formica-diagram/1",
        "name": "doubler",
        "inputs": { "x": { "type": "number" } },
        "outputs": { "y": { "type": "number" } },
        "blocks": [ { "id": "calc", "type": "flow.calculate", "params": { "expression": "value * 2" } } ],
        "wires": [ { "from": "inputs.x", "to": "calc.in" }, { "from": "calc.out", "to": "outputs.y" } ]
      },
      "cases": [
        { "name": "back in time",
          "steps": [ { "at": 1, "send": { "x": 1 }, "expect": { "y": 2 } },
                     { "at": 0.5, "send": { "x": 2 }, "expect": { "y": 4 } } ] },
        { "name": "wrong type",
          "steps": [ { "at": 0, "send": { "x": "one" } } ] }
      ]
    })";
  }
  Diagnostics diags;
  auto results = run_case_file(file.string(), standard_library(), diags);
  std::filesystem::remove(file);
  ASSERT_EQ(results.size(), 2u) << format_diagnostics(diags);
  EXPECT_FALSE(results[0].passed);
  EXPECT_THAT(results[0].failures,
              ::testing::ElementsAre(HasSubstr("step 2 (t=0.5 s): earlier than the step before")));
  EXPECT_FALSE(results[1].passed);
  EXPECT_THAT(results[1].failures,
              ::testing::ElementsAre(AllOf(HasSubstr("step 1"), HasSubstr("takes number"))));
}

}  // namespace
}  // namespace formica
