// Lists in expressions (docs/expressions.md, "Lists"): literals, list<T>(), the list
// functions, their type errors at load and their faults at run time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/expr/expr.h"

namespace formica::expr {
namespace {

const SourceLoc kLoc{"d.diagram.json", 3, 10, "/blocks/0/params/expression"};

// `value` is {nums: list<number>, ints: list<int>, words: list<string>, i: int, x: number,
// poses: list<pose>, anything: any}.
struct Env {
  Scope scope;
  Value value;
};

Env make_env() {
  Type message = Type::record("m", {{"nums", Type::list(Type::number())},
                                    {"ints", Type::list(Type::integer())},
                                    {"words", Type::list(Type::string())},
                                    {"i", Type::integer()},
                                    {"x", Type::number()},
                                    {"poses", Type::list(Type::pose())},
                                    {"anything", Type::any()}});
  Env env;
  env.scope.value_type = message;
  env.value =
      Value::record(message, {Value::list({3.5, 1.0, 2.0}), Value::list({Value(10), Value(20)}),
                              Value::list({"pear", "apple", "fig"}), Value(1), Value(0.5),
                              Value::list({Value::pose(1, 2, 0)}), Value(7)});
  return env;
}

std::optional<Program> compiled(const std::string& text, const Env& env, Diagnostics& diags) {
  return compile(text, env.scope, diags, kLoc, "calc");
}

Value eval_ok(const std::string& text, const Env& env = make_env()) {
  Diagnostics diags;
  auto program = compiled(text, env, diags);
  EXPECT_TRUE(program.has_value()) << text << "\n" << format_diagnostics(diags);
  if (!program) return {};
  Value out;
  Fault fault;
  EXPECT_TRUE(program->eval(env.value, nullptr, out, fault))
      << text << ": " << fault.code << " " << fault.message;
  return out;
}

std::string type_of(const std::string& text) {
  Diagnostics diags;
  auto program = compiled(text, make_env(), diags);
  EXPECT_TRUE(program.has_value()) << text << "\n" << format_diagnostics(diags);
  return program ? program->type().str() : "";
}

Value nums(std::vector<double> items) {
  ValueList out;
  for (double d : items) out.push_back(d);
  return Value::list(out);
}
Value ints(std::vector<int64_t> items) {
  ValueList out;
  for (int64_t i : items) out.push_back(Value(i));
  return Value::list(out);
}

TEST(ExprLists, LiteralsTakeTheirItemsTypeAndTypedListsMayBeEmpty) {
  EXPECT_EQ(type_of("[1, 2, 3]"), "list<int>");
  EXPECT_EQ(type_of("[1, 2.5]"), "list<number>");  // int and number meet in number
  EXPECT_EQ(type_of("[\"a\", \"b\",]"), "list<string>");
  EXPECT_EQ(type_of("[[1], [2, 3]]"), "list<list<int>>");
  EXPECT_EQ(type_of("[x, i]"), "list<number>");
  EXPECT_EQ(type_of("list<number>()"), "list<number>");
  EXPECT_EQ(type_of("list<pose>()"), "list<pose{x: number, z: number, heading: number}>");
  EXPECT_EQ(type_of("list<list<int>>()"), "list<list<int>>");
  EXPECT_EQ(type_of("list<{a: int, b: string}>()"), "list<{a: int, b: string}>");
  EXPECT_EQ(type_of("list<number>(1, 2)"), "list<number>");
  EXPECT_EQ(type_of("[anything, 1]"), "list<any>");

  EXPECT_EQ(eval_ok("[1, 2, 3]"), ints({1, 2, 3}));
  Value widened = eval_ok("[i, 2.5]");  // the int item becomes a number
  ASSERT_TRUE(widened.is_list());
  EXPECT_TRUE(widened.as_list()[0].is_number());
  EXPECT_EQ(widened, nums({1, 2.5}));
  EXPECT_TRUE(eval_ok("list<int>(1, 2)").as_list()[0].is_int());
  EXPECT_TRUE(eval_ok("list<number>(1, 2)").as_list()[0].is_number());
  EXPECT_EQ(eval_ok("list<string>()"), Value::list({}));
  EXPECT_EQ(eval_ok("[x * 2, x + 1]"), nums({1.0, 1.5}));
  EXPECT_EQ(eval_ok("[1, 2, 3].Count"), Value(3));
  EXPECT_EQ(eval_ok("[10, 20, 30][i]"), Value(20));
  EXPECT_EQ(eval_ok("[1, 2] == ints"), Value(false));
  EXPECT_EQ(eval_ok("[10, 20] == ints"), Value(true));
  EXPECT_EQ(eval_ok("[{d: x}, {d: 2.0}][1].d"), Value(2.0));
}

TEST(ExprLists, ANameCalledListIsStillAField) {
  Scope scope;
  scope.value_type =
      Type::record("m", {{"list", Type::list(Type::number())}, {"a", Type::integer()}});
  Value value = Value::record(scope.value_type, {Value::list({1.0, 2.0}), Value(1)});
  for (std::string text : {"list[a]", "list.Count < a", "list.Count < a && a > (0)"}) {
    Diagnostics diags;
    auto program = compile(text, scope, diags, kLoc);
    ASSERT_TRUE(program) << text << "\n" << format_diagnostics(diags);
    Value out;
    Fault fault;
    EXPECT_TRUE(program->eval(value, nullptr, out, fault)) << text;
  }
}

TEST(ExprLists, EachFunctionGivesANewListAndLeavesItsArgumentsAlone) {
  struct Case {
    std::string text;
    Value expected;
  };
  std::vector<Case> cases = {
      {"append(nums, 4.0)", nums({3.5, 1, 2, 4})},
      {"append(nums, i)", nums({3.5, 1, 2, 1})},  // an int goes into a list of numbers
      {"append(list<int>(), 5)", ints({5})},
      {"append(append(append(list<int>(), 1), 2), 3)", ints({1, 2, 3})},
      {"insert(nums, 0, 9.0)", nums({9, 3.5, 1, 2})},
      {"insert(nums, 3, 9.0)", nums({3.5, 1, 2, 9})},  // at the end: the list's Count
      {"insert(ints, i, 15)", ints({10, 15, 20})},
      {"remove_at(nums, 0)", nums({1, 2})},
      {"remove_at(nums, nums.Count - 1)", nums({3.5, 1})},
      {"concat(ints, [30, 40])", ints({10, 20, 30, 40})},
      {"concat(nums, ints)", nums({3.5, 1, 2, 10, 20})},
      {"concat(ints, nums)", nums({10, 20, 3.5, 1, 2})},
      {"concat(list<int>(), list<int>())", ints({})},
      {"reverse(nums)", nums({2, 1, 3.5})},
      {"reverse(list<int>())", ints({})},
      {"sort(nums)", nums({1, 2, 3.5})},
      {"sort([3, -1, 2, -1])", ints({-1, -1, 2, 3})},
      {"sort(words)", Value::list({"apple", "fig", "pear"})},
      {"sort([true, false])", Value::list({false, true})},
      {"clear(nums)", Value::list({})},
      {"sort(append(nums, 0.0))[0]", Value(0.0)},
      {"append(poses, {x: 1.0, z: 2.0, heading: 3.0}).Count", Value(2)},
      {"append(nums, 1.0).Count + nums.Count", Value(7)},
  };
  Env env = make_env();
  Value before = env.value;
  for (const auto& c : cases) {
    Value out = eval_ok(c.text, env);
    EXPECT_EQ(out, c.expected) << c.text << " gave " << out.str();
    if (c.expected.is_list() && !c.expected.as_list().empty()) {
      EXPECT_EQ(out.as_list()[0].type(), c.expected.as_list()[0].type()) << c.text;
    }
  }
  // The message the lists came from is as it was: a list is never changed where it is shared.
  EXPECT_EQ(env.value, before);
  EXPECT_EQ(env.value.field(0), nums({3.5, 1, 2}));
  EXPECT_EQ(type_of("concat(ints, nums)"), "list<number>");
  EXPECT_EQ(type_of("append(ints, 1)"), "list<int>");
  EXPECT_EQ(type_of("sort(words)"), "list<string>");
}

TEST(ExprLists, AConstantListIsNotChangedByTheFunctionsThatReadIt) {
  // The literal is one constant of the program; every evaluation starts from it again.
  Env env = make_env();
  Diagnostics diags;
  auto program = compiled("append(append([1, 2], i), i)", env, diags);
  ASSERT_TRUE(program) << format_diagnostics(diags);
  for (int k = 0; k < 3; ++k) {
    Value out;
    Fault fault;
    ASSERT_TRUE(program->eval(env.value, nullptr, out, fault));
    EXPECT_EQ(out, ints({1, 2, 1, 1}));
  }
}

TEST(ExprLists, AnItemOfUnknownTypeIsCheckedWhenItArrives) {
  Env env = make_env();
  EXPECT_EQ(eval_ok("append(ints, anything)", env), ints({10, 20, 7}));
  Value widened = eval_ok("append(nums, anything)", env);
  EXPECT_TRUE(widened.as_list().back().is_number());
  Diagnostics diags;
  auto program = compiled("append(words, anything)", env, diags);
  ASSERT_TRUE(program) << format_diagnostics(diags);
  Value out;
  Fault fault;
  EXPECT_FALSE(program->eval(env.value, nullptr, out, fault));
  EXPECT_EQ(fault.code, "value.type");
}

TEST(ExprLists, AnIndexOutOfRangeFaults) {
  struct Case {
    std::string text;
    std::string message;
  };
  std::vector<Case> cases = {
      {"remove_at(nums, 3)", "index 3 is out of range for a list of 3"},
      {"remove_at(nums, -1)", "index -1"},
      {"remove_at(list<int>(), 0)", "list of 0"},
      {"insert(nums, 4, 1.0)", "index 4"},
      {"insert(ints, i - 2, 1)", "index -1"},
      {"[1, 2][i + 1]", "index 2"},
  };
  Env env = make_env();
  for (const auto& c : cases) {
    Diagnostics diags;
    auto program = compiled(c.text, env, diags);
    ASSERT_TRUE(program) << c.text << "\n" << format_diagnostics(diags);
    Value out;
    Fault fault;
    EXPECT_FALSE(program->eval(env.value, nullptr, out, fault)) << c.text;
    EXPECT_EQ(fault.code, "index.range") << c.text;
    EXPECT_NE(fault.message.find(c.message), std::string::npos) << c.text << ": " << fault.message;
  }
}

TEST(ExprLists, TypeErrorsAreFoundAtLoadWithTheirColumn) {
  struct Case {
    std::string text;
    std::string code;
    int offset;
    std::string has;
  };
  std::vector<Case> cases = {
      {"[]", "E052", 0, "list<number>()"},
      {"[1, \"a\"]", "E052", 4, "int and string"},
      {"list<number>(\"a\")", "E052", 13, "cannot go into a list<number>"},
      {"list<numbr>()", "E050", 5, "'numbr' is not a type"},
      {"[1, 2", "E050", 5, "']'"},
      {"append(x, 1)", "E052", 7, "needs a list, not number"},
      {"append(anything, 1)", "E052", 7, "type is known"},
      {"append(ints, 1.5)", "E052", 13, "number cannot go into a list<int>"},
      {"append(words, 1)", "E052", 14, "int cannot go into a list<string>"},
      {"insert(nums, x, 1.0)", "E052", 13, "(int)"},
      {"remove_at(nums, \"0\")", "E052", 16, "must be an int"},
      {"concat(nums, words)", "E052", 13, "one item type"},
      {"concat(nums, 1.0)", "E052", 13, "one item type"},
      {"sort(poses)", "E052", 5, "sort orders"},
      {"append(nums)", "E054", 0, "2 arguments, not 1"},
      {"insert(nums, 0)", "E054", 0, "insert(list, index, item)"},
      {"reverse(nums, nums)", "E054", 0, "1 argument"},
      {"apend(nums, 1.0)", "E053", 0, "did you mean 'append'?"},
      {"sort + 1", "E051", 0, "sort(list)"},
      {std::string(65, '[') + "1" + std::string(65, ']'), "E056", 64, "64"},
      {"list" + std::string(65, '<') + "int" + std::string(65, '>') + "()", "E056", 67, "64"},
  };
  Env env = make_env();
  for (const auto& c : cases) {
    Diagnostics diags;
    EXPECT_FALSE(compiled(c.text, env, diags).has_value()) << c.text;
    ASSERT_FALSE(diags.items().empty()) << c.text;
    const Diagnostic& d = diags.items().front();
    EXPECT_EQ(d.code, c.code) << c.text << "\n" << format_diagnostics(diags);
    EXPECT_EQ(d.loc.column, 10 + 1 + c.offset) << c.text << "\n" << format_diagnostics(diags);
    EXPECT_NE((d.message + " " + d.hint).find(c.has), std::string::npos)
        << c.text << "\n"
        << format_diagnostics(diags);
  }
}

TEST(ExprLists, ConstantListsAreFoldedAndTheFunctionsAreListed) {
  Env env = make_env();
  Diagnostics diags;
  auto folded = compiled("sort(reverse(append([3, 1], 2)))", env, diags);
  ASSERT_TRUE(folded) << format_diagnostics(diags);
  EXPECT_EQ(folded->dump(), "0: PushO [1, 2, 3]\n");
  // A fault is left for the run: it is not folded away.
  auto faulting = compiled("remove_at([1], 5)", env, diags);
  ASSERT_TRUE(faulting) << format_diagnostics(diags);
  EXPECT_NE(faulting->dump().find("ListRemoveAt"), std::string::npos) << faulting->dump();
  std::vector<std::string> want = {"append(list, item)",
                                   "insert(list, index, item)",
                                   "remove_at(list, index)",
                                   "concat(list, list)",
                                   "reverse(list)",
                                   "sort(list)",
                                   "clear(list)"};
  for (const auto& w : want) {
    EXPECT_NE(std::find(function_signatures().begin(), function_signatures().end(), w),
              function_signatures().end())
        << w;
  }
}

}  // namespace
}  // namespace formica::expr
