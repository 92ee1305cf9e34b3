// The logic family. Expected values are truth tables and sequences worked out by hand.
#include <gtest/gtest.h>

#include "block_test_util.h"

namespace formica {
namespace {

using namespace formica::testing;

bool compare(const std::string& op, double a, double b) {
  return flag(once("logic.compare", {{"a", a}, {"b", b}}, {{"op", op}}), "out");
}

TEST(LogicCompare, EveryOperator) {
  // By hand, on 1 vs 2, 2 vs 2 and 3 vs 2.
  struct Row {
    const char* op;
    bool less, equal, greater;
  };
  const Row rows[] = {{"<", true, false, false},  {"<=", true, true, false},
                      {">", false, false, true},  {">=", false, true, true},
                      {"==", false, true, false}, {"!=", true, false, true}};
  for (const Row& r : rows) {
    EXPECT_EQ(compare(r.op, 1, 2), r.less) << r.op;
    EXPECT_EQ(compare(r.op, 2, 2), r.equal) << r.op;
    EXPECT_EQ(compare(r.op, 3, 2), r.greater) << r.op;
  }
}

TEST(LogicCompare, UnknownOperatorIsALoadError) {
  EXPECT_TRUE(rejects_param("logic.compare", {{"op", "=<"}}, "E032", "op"));
}

TEST(LogicCompare, NaNFaults) {
  BlockHarness h(standard_library(), "logic.compare");
  Outputs out = h.fire({{"a", kNaN}, {"b", 1.0}});
  EXPECT_EQ(data_outputs(out), 0u);
  EXPECT_TRUE(is_non_finite_fault(last_fault(h), "logic"));
}

TEST(LogicEqual, ValuesOfOneType) {
  EXPECT_TRUE(flag(once("logic.equal", {{"a", Value("line")}, {"b", Value("line")}}), "out"));
  EXPECT_FALSE(flag(once("logic.equal", {{"a", Value("line")}, {"b", Value("square")}}), "out"));
  EXPECT_TRUE(flag(once("logic.equal", {{"a", v2(1, 2)}, {"b", v2(1, 2)}}), "out"));
  // An int equals the number of the same value.
  EXPECT_TRUE(flag(once("logic.equal", {{"a", Value(2)}, {"b", Value(2.0)}}), "out"));
}

TEST(LogicEqual, DifferentTypesAreALoadError) {
  BlockHarness h(standard_library(), "logic.equal", nlohmann::ordered_json::object(),
                 {{"a", "string"}, {"b", "bool"}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E040")) << format_diagnostics(h.diagnostics());
}

TEST(LogicBoolean, TruthTables) {
  // The four rows of each table, by hand.
  const bool ab[4][2] = {{false, false}, {false, true}, {true, false}, {true, true}};
  const bool want_and[4] = {false, false, false, true};
  const bool want_or[4] = {false, true, true, true};
  const bool want_xor[4] = {false, true, true, false};
  for (int i = 0; i < 4; ++i) {
    std::map<std::string, Value> in{{"a", ab[i][0]}, {"b", ab[i][1]}};
    EXPECT_EQ(flag(once("logic.and", in), "out"), want_and[i]) << i;
    EXPECT_EQ(flag(once("logic.or", in), "out"), want_or[i]) << i;
    EXPECT_EQ(flag(once("logic.xor", in), "out"), want_xor[i]) << i;
  }
  EXPECT_FALSE(flag(once("logic.not", {{"x", true}}), "out"));
  EXPECT_TRUE(flag(once("logic.not", {{"x", false}}), "out"));
}

TEST(LogicThreshold, HysteresisHoldsBetweenTheLevels) {
  BlockHarness h(standard_library(), "logic.threshold", {{"high", 2.0}, {"low", 1.0}});
  ASSERT_TRUE(h.ok());
  // Sequence by hand: starts off; 1.5 is between (hold off); 2.5 above high (on); 1.5 hold
  // on; 1.0 is not below low (hold on); 0.5 below low (off); 2.0 is not above high (off).
  const double xs[] = {1.5, 2.5, 1.5, 1.0, 0.5, 2.0};
  const bool want[] = {false, true, true, true, false, false};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(flag(h.fire({{"x", xs[i]}}), "out"), want[i]) << i;
}

TEST(LogicThreshold, LowAboveHighIsALoadError) {
  EXPECT_TRUE(rejects_param("logic.threshold", {{"high", 1.0}, {"low", 2.0}}, "E032", "low"));
}

TEST(LogicEdges, PulsesOnlyOnChange) {
  BlockHarness rise(standard_library(), "logic.rising_edge");
  BlockHarness fall(standard_library(), "logic.falling_edge");
  // Levels f t t f f t: rising edges at 1 and 5, falling at 3 (the level before the first
  // message is `initial` = false, so index 0 is no edge).
  const bool levels[] = {false, true, true, false, false, true};
  const bool rising[] = {false, true, false, false, false, true};
  const bool falling[] = {false, false, false, true, false, false};
  for (int i = 0; i < 6; ++i) {
    Outputs r = rise.fire({{"x", levels[i]}});
    Outputs f = fall.fire({{"x", levels[i]}});
    EXPECT_EQ(r.count("out") == 1, rising[i]) << i;
    EXPECT_EQ(f.count("out") == 1, falling[i]) << i;
    if (r.count("out")) {
      EXPECT_TRUE(r.at("out").as_bool());
    }
  }
}

TEST(LogicEdges, InitialLevelDecidesTheFirstMessage) {
  BlockHarness rise(standard_library(), "logic.rising_edge", {{"initial", true}});
  EXPECT_EQ(rise.fire({{"x", true}}).count("out"), 0u);  // true after true: no edge
  BlockHarness fall(standard_library(), "logic.falling_edge", {{"initial", true}});
  EXPECT_EQ(fall.fire({{"x", false}}).count("out"), 1u);  // false after true: an edge
}

TEST(LogicLatch, SetResetAndResetWins) {
  BlockHarness h(standard_library(), "logic.latch");
  EXPECT_TRUE(flag(h.fire({{"set", Value("go")}}), "out"));  // any message sets
  EXPECT_TRUE(flag(h.fire({{"set", false}}), "out"));        // a bool false is no trigger
  EXPECT_FALSE(flag(h.fire({{"reset", true}}), "out"));      // reset
  EXPECT_TRUE(flag(h.fire({{"set", 1.0}}), "out"));          // any message sets
  EXPECT_FALSE(flag(h.fire({{"set", true}, {"reset", true}}), "out"));  // reset wins
}

TEST(LogicCounter, CountsAndResets) {
  BlockHarness h(standard_library(), "logic.counter", {{"start", 10}, {"step", 5}});
  ASSERT_TRUE(h.ok());
  auto count = [](const Outputs& o) { return o.at("count").as_int(); };
  EXPECT_EQ(count(h.fire({{"increment", true}})), 15);
  EXPECT_EQ(count(h.fire({{"increment", Value(7)}})), 20);  // any message counts
  EXPECT_EQ(count(h.fire({{"increment", false}})), 20);     // no trigger, still reported
  EXPECT_EQ(count(h.fire({{"reset", true}})), 10);
  EXPECT_EQ(count(h.fire({{"increment", true}, {"reset", true}})), 10);  // reset wins
  EXPECT_TRUE(h.fire({{"increment", true}}).at("count").is_int());
}

TEST(LogicSelect, PassesTheChosenInput) {
  BlockHarness h(standard_library(), "logic.select", nlohmann::ordered_json::object(),
                 {{"a", "number"}, {"b", "number"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_EQ(num(h.fire({{"cond", true}, {"a", 1.0}, {"b", 2.0}}), "out"), 1.0);
  EXPECT_EQ(num(h.fire({{"cond", false}, {"a", 1.0}, {"b", 2.0}}), "out"), 2.0);
  // Only the chosen input needs to be present.
  EXPECT_EQ(num(h.fire({{"cond", false}, {"b", 3.0}}), "out"), 3.0);
  EXPECT_EQ(h.fire({{"cond", true}, {"b", 3.0}}).count("out"), 0u);
  // A NaN on the unchosen input does not matter; on the chosen one it faults.
  EXPECT_EQ(num(h.fire({{"cond", true}, {"a", 1.0}, {"b", kNaN}}), "out"), 1.0);
  EXPECT_EQ(h.fire({{"cond", false}, {"a", 1.0}, {"b", kNaN}}).count("out"), 0u);
  EXPECT_TRUE(is_non_finite_fault(last_fault(h), "logic"));
}

TEST(LogicSelect, OutputTypeIsTheCommonType) {
  BlockHarness h(standard_library(), "logic.select", nlohmann::ordered_json::object(),
                 {{"a", "int"}, {"b", "number"}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  const Schedule* s = h.schedule();
  int dut = s->find_block("dut");
  EXPECT_EQ(s->meta[static_cast<size_t>(dut)].outputs[0].type, Type::number());
  // The int is widened on the way out.
  Value out = h.fire({{"cond", true}, {"a", Value(2)}, {"b", 0.5}}).at("out");
  EXPECT_TRUE(out.is_number());
  EXPECT_EQ(out.as_number(), 2.0);
}

TEST(LogicSelect, IncompatibleTypesAreALoadError) {
  BlockHarness h(standard_library(), "logic.select", nlohmann::ordered_json::object(),
                 {{"a", "string"}, {"b", "vec2"}});
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(h.diagnostics().contains("E040")) << format_diagnostics(h.diagnostics());
}

TEST(LogicNonFinite, EveryLogicBlockRejectsNaN) {
  // logic.select is checked above: it only looks at the chosen input.
  expect_family_rejects_non_finite("logic", {"logic.select"});
}

TEST(LogicCatalog, EveryBlockPortAndParameterIsDocumented) {
  expect_family_documented("logic");
}

}  // namespace
}  // namespace formica
