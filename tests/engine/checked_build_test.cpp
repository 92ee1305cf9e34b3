// In a FORMICA_CHECKED build (test.sh's build-checked), FORMICA_ASSERT is live: a wrong
// kind read from a Value and a corrupt schedule abort with a message instead of reading
// garbage. Elsewhere the assertions cost nothing and these tests have nothing to check.
#include <gtest/gtest.h>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/core/value.h"
#include "engine/load/loader.h"

namespace formica {
namespace {

#if defined(FORMICA_CHECKED) && FORMICA_CHECKED

TEST(CheckedBuildDeathTest, ValueAccessorsCheckTheKind) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH((void)Value(1.0).as_string(), "Value::as_string on a value that is not a string");
  EXPECT_DEATH((void)Value("x").as_number(), "Value::as_number on a value that is not a number");
  EXPECT_DEATH((void)Value(2.5).as_int(), "Value::as_int on a value that is not an int");
  EXPECT_DEATH((void)Value(1).as_bool(), "Value::as_bool on a value that is not a bool");
  EXPECT_DEATH((void)Value(true).as_list(), "Value::as_list on a value that is not a list");
  EXPECT_DEATH((void)Value::list({}).as_record(),
               "Value::as_record on a value that is not a record");
  EXPECT_DEATH((void)Value::vec2(1, 2).field(2), "Value::field past the record's fields");
  EXPECT_EQ(Value(3).as_number(), 3.0) << "an int still widens";
}

TEST(CheckedBuildDeathTest, ACorruptScheduleIsCaught) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Diagnostics diags;
  auto spec = load_diagram_text(R"({
    "format": "formica-diagram/1",
    "name": "doubler",
    "inputs": { "x": { "type": "number" } },
    "outputs": { "y": { "type": "number" } },
    "blocks": [ { "id": "calc", "type": "flow.calculate", "params": { "expression": "value * 2" } } ],
    "wires": [ { "from": "inputs.x", "to": "calc.in" }, { "from": "calc.out", "to": "outputs.y" } ]
  })",
                                "doubler.diagram.json", diags);
  ASSERT_TRUE(spec) << format_diagnostics(diags);
  auto schedule = compile(*spec, standard_library(), diags);
  ASSERT_TRUE(schedule) << format_diagnostics(diags);
  assert_consistent(*schedule);  // as compiled: fine

  const auto calc = static_cast<size_t>(schedule->find_block("calc"));
  const auto x = static_cast<size_t>(schedule->find_input("x"));
  Schedule bad = *schedule;
  bad.input_slots[bad.blocks[calc].in_begin] = static_cast<uint32_t>(bad.slot_count) + 7;
  EXPECT_DEATH(assert_consistent(bad), "an input reads a slot out of range");

  Schedule backwards = *schedule;
  ASSERT_FALSE(backwards.waves[x].empty());
  backwards.waves[x].push_back(backwards.waves[x].front());
  EXPECT_DEATH(assert_consistent(backwards), "not in schedule order");
}

#endif

}  // namespace
}  // namespace formica
