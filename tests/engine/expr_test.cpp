#include "engine/expr/expr.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <new>
#include <numbers>

// Counting allocations during eval: the global operator new is replaced for the whole test
// program, but it only counts while a test switches the counter on, and otherwise behaves
// like the default. Sanitizers replace operator new themselves, so they go without it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FORMICA_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define FORMICA_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef FORMICA_COUNT_ALLOCATIONS
#define FORMICA_COUNT_ALLOCATIONS 1
#endif

#if FORMICA_COUNT_ALLOCATIONS
namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace

// GCC sees malloc/free behind new/delete and would call them mismatched; they match here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return ::operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace formica::expr {
namespace {

// A test scope: a record `value` whose fields are visible by bare name, and three variables.
struct Env {
  Scope scope;
  Value value;
  std::vector<Value> state;
};

Env make_env() {
  Type point = Type::record("point", {{"x", Type::number()}, {"y", Type::number()}});
  Type message = Type::record("message", {{"a", Type::number()},
                                          {"b", Type::number()},
                                          {"i", Type::integer()},
                                          {"j", Type::integer()},
                                          {"flag", Type::boolean()},
                                          {"name", Type::string()},
                                          {"list", Type::list(Type::number())},
                                          {"ints", Type::list(Type::integer())},
                                          {"points", Type::list(point)},
                                          {"pose", Type::pose()},
                                          {"speed", Type::number()}});
  Env env;
  env.scope.value_type = message;
  env.scope.state = {
      {"count", Type::integer()}, {"gain", Type::number()}, {"mode", Type::string()}};
  env.value = Value::record(
      message, {1.5, 2.5, 7, -3, true, "Ada", Value::list({1.0, 2.0, 3.0}),
                Value::list({Value(10), Value(20), Value(30)}),
                Value::list({Value::record(point, {1.0, 2.0}), Value::record(point, {3.0, 4.0})}),
                Value::pose(1.0, 2.0, 0.5), 0.8});
  env.state = {Value(4), Value(0.25), Value("auto")};
  return env;
}

const SourceLoc kLoc{"d.diagram.json", 3, 10, "/blocks/0/params/expression"};

std::string dump_diags(const Diagnostics& d) {
  return format_diagnostics(d);
}

// Compiles and evaluates; a compile error or a fault fails the test.
Value eval_ok(const std::string& text, const Env& env = make_env()) {
  Diagnostics diags;
  auto program = compile(text, env.scope, diags, kLoc);
  EXPECT_TRUE(program.has_value()) << text << "\n" << dump_diags(diags);
  if (!program) return {};
  EXPECT_FALSE(diags.has_errors()) << text;
  Value out;
  Fault fault;
  bool ok = program->eval(env.value, env.state.data(), out, fault);
  EXPECT_TRUE(ok) << text << ": " << fault.code << " " << fault.message;
  if (ok) {
    EXPECT_EQ(out.type(), program->type()) << text << " gave " << out.str();
  }
  return out;
}

struct ValueCase {
  std::string text;
  Value expected;
};

// Compares value and kind: 3 (int) and 3.0 (number) are different results.
void expect_values(const std::vector<ValueCase>& cases) {
  for (const auto& c : cases) {
    Value out = eval_ok(c.text);
    EXPECT_EQ(out.type().str(), c.expected.type().str()) << c.text << " gave " << out.str();
    if (c.expected.is_number() && out.is_number()) {
      EXPECT_DOUBLE_EQ(out.as_number(), c.expected.as_number()) << c.text;
    } else {
      EXPECT_EQ(out, c.expected) << c.text << " gave " << out.str();
    }
  }
}

TEST(ExprArithmetic, IntegersStayIntegersAndDivisionTruncates) {
  expect_values({
      {"1 + 2", Value(3)},
      {"10 - 4 - 3", Value(3)},  // left-associative
      {"6 * 7", Value(42)},
      {"7 / 2", Value(3)},
      {"-7 / 2", Value(-3)},  // C# truncates toward zero
      {"7 % 3", Value(1)},
      {"-7 % 3", Value(-1)},  // the sign follows the dividend, as in C#
      {"2 * 3 % 4", Value(2)},
      {"i + j", Value(4)},
      {"i / 2", Value(3)},
      {"state.count / 3", Value(1)},
      {"0x10 + 5L", Value(21)},
      {"-9223372036854775808", Value(std::numeric_limits<int64_t>::min())},
  });
}

TEST(ExprArithmetic, AnyNumberWidensTheResult) {
  expect_values({
      {"7.0 / 2", Value(3.5)},
      {"7 / 2.0", Value(3.5)},
      {"i / 2.0", Value(3.5)},
      {"i + a", Value(8.5)},
      {"a * 2 + b", Value(5.5)},
      {"1.5 * 2", Value(3.0)},
      {"7.5 % 2", Value(1.5)},
      {"state.gain * state.count", Value(1.0)},
      {"true ? 1 : 2.5", Value(1.0)},
  });
}

TEST(ExprLiterals, NumbersStringsAndBools) {
  expect_values({
      {".5 + .25", Value(0.75)},
      {"1e3", Value(1000.0)},
      {"1E-3", Value(0.001)},
      {"2.5e+1", Value(25.0)},
      {"16000f", Value(16000.0)},  // C# float, double and decimal suffixes: all number
      {"16000F", Value(16000.0)},
      {"2.5d", Value(2.5)},
      {"2.5D", Value(2.5)},
      {"10m", Value(10.0)},
      {"10M", Value(10.0)},
      {"-0.15", Value(-0.15)},
      {"true", Value(true)},
      {"false", Value(false)},
      {"\"text\"", Value("text")},
      {"\"a\\tb\\n\"", Value("a\tb\n")},
      {"\"\\\"q\\\" \\\\ \\u0041\\x42\"", Value("\"q\" \\ AB")},
      {"\"\\uD83D\\uDE00\"", Value("\xF0\x9F\x98\x80")},  // a surrogate pair becomes UTF-8
      {"@\"C:\\dir\\file\"", Value("C:\\dir\\file")},     // verbatim: no escapes
      {"@\"say \"\"hi\"\"\"", Value("say \"hi\"")},       // doubled quotes
      {"\"Größe\".Length", Value(5)},                     // characters, not bytes
  });
}

TEST(ExprComparison, BothSpellingsAndWidening) {
  expect_values({
      {"1 < 2", Value(true)},
      {"2 <= 2", Value(true)},
      {"3 > 4", Value(false)},
      {"3 >= 3", Value(true)},
      {"1 == 1", Value(true)},
      {"1 = 1", Value(true)},  // VPL: `=` compares
      {"1 != 2", Value(true)},
      {"1 = 1.0", Value(true)},
      {"2 > 1.5", Value(true)},
      {"i = 7", Value(true)},
      {"name = \"Ada\"", Value(true)},
      {"name == \"Bob\"", Value(false)},
      {"name != \"Bob\"", Value(true)},
      {"flag = true", Value(true)},
      {"flag != false", Value(true)},
      {"state.mode = \"auto\"", Value(true)},
      {"pose = pose", Value(true)},
  });
}

TEST(ExprLogic, WordsAndSymbolsXorAndBitwise) {
  expect_values({
      {"true && false", Value(false)},
      {"true AND true", Value(true)},
      {"false || true", Value(true)},
      {"false OR false", Value(false)},
      {"!true", Value(false)},
      {"NOT false", Value(true)},
      {"true ^ true", Value(false)},
      {"true ^ false", Value(true)},
      {"true & false", Value(false)},
      {"false | true", Value(true)},
      {"6 ^ 3", Value(5)},
      {"6 & 3", Value(2)},
      {"6 | 3", Value(7)},
  });
}

TEST(ExprPrecedence, FollowsCSharp) {
  expect_values({
      {"1 + 2 * 3", Value(7)},
      {"(1 + 2) * 3", Value(9)},
      {"-2 * 3", Value(-6)},
      {"-(2 + 3)", Value(-5)},
      {"- -3", Value(3)},
      {"+i", Value(7)},
      {"-i", Value(-7)},
      {"1 + 2 = 3", Value(true)},
      {"1 < 2 = true", Value(true)},
      {"true || false && false", Value(true)},  // && binds tighter than ||
      {"false && true || true", Value(true)},
      {"NOT true = false", Value(true)},  // (NOT true) = false
      {"1 + 2 * 3 > 6 AND 4 % 3 = 1", Value(true)},
      {"6 & 3 ^ 1", Value(3)},   // (6 & 3) ^ 1
      {"6 ^ 3 | 8", Value(13)},  // (6 ^ 3) | 8
      {"true | false & false", Value(true)},
      {"true ? 1 : 2", Value(1)},
      {"false ? 1 : 2 + 3", Value(5)},
      {"true ? false ? 1 : 2 : 3", Value(2)},
      {"false ? 1 : true ? 2 : 3", Value(2)},  // right-associative
      {"i > 5 ? \"big\" : \"small\"", Value("big")},
      {"(double)7 / 2", Value(3.5)},  // a cast binds tighter than /
  });
}

TEST(ExprStrings, PlusJoinsAnythingWithAString) {
  expect_values({
      {"\"a\" + \"b\"", Value("ab")},
      {"\"n=\" + 3", Value("n=3")},
      {"\"x\" + 1.5", Value("x1.5")},
      {"1 + \"x\"", Value("1x")},
      {"\"a\" + 1 + 2", Value("a12")},  // left to right, as in C#
      {"1 + 2 + \"a\"", Value("3a")},
      {"\"b\" + true", Value("btrue")},
      {"name + \"!\"", Value("Ada!")},
      {"\"l=\" + list", Value("l=[1, 2, 3]")},
      {"\"mode \" + state.mode", Value("mode auto")},
      {"\"p \" + pose", Value("p " + Value::pose(1.0, 2.0, 0.5).str())},
  });
}

TEST(ExprCasts, TruncateAndWiden) {
  expect_values({
      {"(int)3.9", Value(3)},
      {"(int)-3.9", Value(-3)},
      {"(int)a", Value(1)},
      {"(int)(7.0 / 2)", Value(3)},
      {"(long)5", Value(5)},
      {"(float)1", Value(1.0)},
      {"(double)i", Value(7.0)},
      {"(decimal)i", Value(7.0)},
      {"(number)i / 2", Value(3.5)},
      {"(bool)flag", Value(true)},
  });
}

TEST(ExprNames, ValueFieldsStateMembersAndIndexing) {
  expect_values({
      {"value.a", Value(1.5)},
      {"a", Value(1.5)},  // bare field names, as VPL writes them
      {"pose.x", Value(1.0)},
      {"value.pose.heading", Value(0.5)},
      {"list[1]", Value(2.0)},
      {"list.Length", Value(3)},
      {"list.Count", Value(3)},
      {"name.Length", Value(3)},
      {"ints[ints.Count - 1]", Value(30)},
      {"points[1].y", Value(4.0)},
      {"points[0]",
       Value::record(make_env().scope.value_type.fields()[8].type->element(), {1.0, 2.0})},
      {"state.count + 1", Value(5)},
      {"state.gain * 2", Value(0.5)},
      {"state.mode", Value("auto")},
  });
}

// Expected values come from <cmath>, the same library the evaluator calls.
TEST(ExprFunctions, EveryFunctionAtACoupleOfPoints) {
  const double pi = std::numbers::pi;
  expect_values({
      {"sqrt(2)", Value(std::sqrt(2.0))},
      {"sqrt(a)", Value(std::sqrt(1.5))},
      {"pow(2, 10)", Value(1024.0)},
      {"pow(2, 0.5)", Value(std::pow(2.0, 0.5))},
      {"abs(-3)", Value(3)},
      {"abs(-2.5)", Value(2.5)},
      {"sin(0.5)", Value(std::sin(0.5))},
      {"sin(-2)", Value(std::sin(-2.0))},
      {"cos(0.5)", Value(std::cos(0.5))},
      {"cos(3)", Value(std::cos(3.0))},
      {"tan(0.5)", Value(std::tan(0.5))},
      {"tan(-1)", Value(std::tan(-1.0))},
      {"asin(0.5)", Value(std::asin(0.5))},
      {"asin(-1)", Value(std::asin(-1.0))},
      {"acos(0.5)", Value(std::acos(0.5))},
      {"acos(1)", Value(0.0)},
      {"atan(2)", Value(std::atan(2.0))},
      {"atan(-0.5)", Value(std::atan(-0.5))},
      {"atan2(1, -1)", Value(std::atan2(1.0, -1.0))},
      {"atan2(-2, 3)", Value(std::atan2(-2.0, 3.0))},
      {"hypot(3, 4)", Value(5.0)},
      {"hypot(pose.x, pose.z)", Value(std::hypot(1.0, 2.0))},
      {"exp(1)", Value(std::exp(1.0))},
      {"exp(-2)", Value(std::exp(-2.0))},
      {"log(10)", Value(std::log(10.0))},
      {"log(0.5)", Value(std::log(0.5))},
      {"min(3, 1)", Value(1)},
      {"min(3, 1.5)", Value(1.5)},
      {"min(5, 2, 8)", Value(2)},
      {"max(3, 1)", Value(3)},
      {"max(1, 2, 3.5)", Value(3.5)},
      {"clamp(5, 0, 3)", Value(3)},
      {"clamp(-1.5, -1, 1)", Value(-1.0)},
      {"clamp(0.5, 0, 1)", Value(0.5)},
      {"floor(-2.5)", Value(-3.0)},
      {"floor(3)", Value(3.0)},  // floor, ceil and round return numbers
      {"ceil(2.1)", Value(3.0)},
      {"ceil(-2.1)", Value(-2.0)},
      {"round(2.5)", Value(3.0)},  // half away from zero, not banker's rounding
      {"round(-2.5)", Value(-3.0)},
      {"round(2.4)", Value(2.0)},
      {"sign(-4)", Value(-1)},
      {"sign(0)", Value(0)},
      {"sign(2.5)", Value(1.0)},
      {"sign(-0.1)", Value(-1.0)},
      {"deg(1)", Value(180.0 / pi)},
      {"deg(-0.5)", Value(-0.5 * 180.0 / pi)},
      {"rad(180)", Value(pi)},
      {"rad(90)", Value(pi / 2)},
      {"wrap_angle(4)", Value(4.0 - 2 * pi)},
      {"wrap_angle(-4)", Value(-4.0 + 2 * pi)},
      {"wrap_angle(0.5)", Value(0.5)},
      {"wrap_angle(3.141592653589793)", Value(pi)},   // the interval is (-pi, pi]
      {"wrap_angle(-3.141592653589793)", Value(pi)},  // so -pi maps to pi
  });
}

TEST(ExprFunctions, WrapAngleStaysInHalfOpenInterval) {
  Env env = make_env();
  Diagnostics diags;
  auto program = compile("wrap_angle(a)", env.scope, diags, kLoc);
  ASSERT_TRUE(program) << dump_diags(diags);
  Type t = env.scope.value_type;
  for (double x = -50; x <= 50; x += 0.37) {
    std::vector<Value> fields = env.value.as_record().fields;
    fields[0] = x;
    Value out;
    Fault fault;
    ASSERT_TRUE(program->eval(Value::record(t, fields), nullptr, out, fault));
    double r = out.as_number();
    EXPECT_GT(r, -std::numbers::pi) << x;
    EXPECT_LE(r, std::numbers::pi) << x;
    EXPECT_NEAR(std::cos(r), std::cos(x), 1e-9) << x;
    EXPECT_NEAR(std::sin(r), std::sin(x), 1e-9) << x;
  }
}

struct FaultCase {
  std::string text;
  std::string code;
};

TEST(ExprFaults, InvalidMathsFaultsInsteadOfUndefinedBehaviour) {
  std::vector<FaultCase> cases = {
      {"1 / 0", "math.div_zero"},
      {"i % 0", "math.div_zero"},
      {"1.0 / 0", "math.div_zero"},
      {"a / 0.0", "math.div_zero"},
      {"5.0 % 0", "math.div_zero"},
      {"sqrt(-1)", "math.domain"},
      {"log(0)", "math.domain"},
      {"log(-1)", "math.domain"},
      {"asin(2)", "math.domain"},
      {"acos(-1.5)", "math.domain"},
      {"pow(-8, 0.5)", "math.domain"},
      {"clamp(1, 2, 0)", "math.domain"},
      {"clamp(1.5, 2, 0)", "math.domain"},
      {"exp(1000)", "math.non_finite"},
      {"1e308 * 10", "math.non_finite"},
      {"-1e308 - 1e308", "math.non_finite"},
      {"(1e308 * 10) > 0", "math.non_finite"},  // caught where it happens, not at the end
      {"9223372036854775807 + 1", "math.overflow"},
      {"-9223372036854775807 - 2", "math.overflow"},
      {"4611686018427387904 * 2", "math.overflow"},
      {"-9223372036854775808 / -1", "math.overflow"},
      {"-(-9223372036854775808)", "math.overflow"},
      {"abs(-9223372036854775808)", "math.overflow"},
      {"(int)1e19", "math.overflow"},
      {"(int)-1e19", "math.overflow"},
      {"list[3]", "index.range"},
      {"list[-1]", "index.range"},
      {"ints[i]", "index.range"},
  };
  Env env = make_env();
  for (const auto& c : cases) {
    Diagnostics diags;
    auto program = compile(c.text, env.scope, diags, kLoc);
    ASSERT_TRUE(program) << c.text << "\n" << dump_diags(diags);
    Value out;
    Fault fault;
    EXPECT_FALSE(program->eval(env.value, env.state.data(), out, fault)) << c.text;
    EXPECT_EQ(fault.code, c.code) << c.text << ": " << fault.message;
    EXPECT_FALSE(fault.message.empty()) << c.text;
  }
  // -9223372036854775808 % -1 is undefined in C++; mathematically it is 0.
  EXPECT_EQ(eval_ok("-9223372036854775808 % -1"), Value(0));
}

TEST(ExprFaults, NonFiniteInputsFault) {
  Type t = Type::record("m", {{"x", Type::number()}});
  Env env;
  env.scope.value_type = t;
  env.value = Value::record(t, {std::numeric_limits<double>::quiet_NaN()});
  for (std::string text : {"(int)x", "x + 1", "sqrt(x)", "min(x, 1)"}) {
    Diagnostics diags;
    auto program = compile(text, env.scope, diags, kLoc);
    ASSERT_TRUE(program) << dump_diags(diags);
    Value out;
    Fault fault;
    EXPECT_FALSE(program->eval(env.value, nullptr, out, fault)) << text;
    EXPECT_FALSE(fault.code.empty()) << text;
  }
}

TEST(ExprFaults, ShortCircuitAvoidsFaults) {
  expect_values({
      {"i == 0 && 1 / 0 > 0", Value(false)},
      {"i != 0 || 1 / 0 > 0", Value(true)},
      {"flag OR 1 / 0 > 0", Value(true)},
      {"true ? 1 : 1 / 0", Value(1)},
      {"false ? 1 / 0 : 2", Value(2)},
  });
}

TEST(ExprFaults, RunTimeValueOfTheWrongKind) {
  Scope scope;
  scope.value_type = Type::number();
  scope.state = {{"n", Type::integer()}};
  Diagnostics diags;
  auto program = compile("value * 2 + state.n", scope, diags, kLoc);
  ASSERT_TRUE(program) << dump_diags(diags);
  Value out;
  Fault fault;
  Value state[] = {Value(1)};
  EXPECT_FALSE(program->eval(Value("not a number"), state, out, fault));
  EXPECT_EQ(fault.code, "value.type");
  EXPECT_FALSE(program->eval(Value(1.0), nullptr, out, fault));  // state not given
  EXPECT_EQ(fault.code, "value.type");
  EXPECT_TRUE(program->eval(Value(1.0), state, out, fault));
  EXPECT_EQ(out, Value(3.0));
  // A record lacking a field it was compiled for is a fault too, not a crash.
  Env env = make_env();
  auto field = compile("points[0].y + pose.heading", env.scope, diags, kLoc);
  ASSERT_TRUE(field) << dump_diags(diags);
  EXPECT_FALSE(field->eval(Value(3), nullptr, out, fault));
  EXPECT_EQ(fault.code, "value.type");
}

TEST(ExprTypes, ResultTypeIsFixedAtCompileTime) {
  Env env = make_env();
  struct Case {
    std::string text;
    std::string type;
  };
  std::vector<Case> cases = {
      {"1 + 2", "int"},       {"1 + 2.0", "number"},      {"\"a\" + 1", "string"},
      {"i > 1", "bool"},      {"list", "list<number>"},   {"pose", "pose"},
      {"points[0]", "point"}, {"floor(i)", "number"},     {"abs(i)", "int"},
      {"(int)a", "int"},      {"flag ? i : a", "number"}, {"state.mode", "string"},
  };
  for (const auto& c : cases) {
    Diagnostics diags;
    auto program = compile(c.text, env.scope, diags, kLoc);
    ASSERT_TRUE(program) << c.text << "\n" << dump_diags(diags);
    EXPECT_EQ(program->type().short_str(), c.type) << c.text;
  }
}

TEST(ExprTypes, AnyValuePassesThroughAndCompares) {
  Scope scope;  // value: any
  Diagnostics diags;
  auto same = compile("value", scope, diags, kLoc);
  auto is_three = compile("value = 3", scope, diags, kLoc);
  auto joined = compile("\"got \" + value", scope, diags, kLoc);
  ASSERT_TRUE(same && is_three && joined) << dump_diags(diags);
  EXPECT_TRUE(same->type().is_any());
  Value out;
  Fault fault;
  ASSERT_TRUE(same->eval(Value("x"), nullptr, out, fault));
  EXPECT_EQ(out, Value("x"));
  ASSERT_TRUE(is_three->eval(Value(3), nullptr, out, fault));
  EXPECT_EQ(out, Value(true));
  ASSERT_TRUE(is_three->eval(Value("3"), nullptr, out, fault));
  EXPECT_EQ(out, Value(false));
  ASSERT_TRUE(joined->eval(Value(2.5), nullptr, out, fault));
  EXPECT_EQ(out, Value("got 2.5"));
  EXPECT_FALSE(compile("value + 1", scope, diags, kLoc));
  EXPECT_TRUE(diags.contains("E052"));
}

TEST(ExprStateReads, ListsEachVariableOnceInOrder) {
  Env env = make_env();
  Diagnostics diags;
  auto program =
      compile("state.mode + state.gain * state.count + state.gain", env.scope, diags, kLoc);
  ASSERT_TRUE(program) << dump_diags(diags);
  EXPECT_EQ(program->state_reads(), (std::vector<int>{0, 1, 2}));
  auto none = compile("a + 1", env.scope, diags, kLoc);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->state_reads().empty());
}

struct ErrorCase {
  std::string text;
  std::string code;
  int offset;                 // character offset of the reported position in the text
  std::string hint_has = {};  // a substring of message + hint, if any
};

// Each code E050-E056, with its column: loc.column + 1 + offset.
TEST(ExprDiagnostics, CodesAndColumns) {
  std::vector<ErrorCase> cases = {
      {"", "E050", 0, "empty"},
      {"1 +", "E050", 3},
      {"(1 + 2", "E050", 6, "')'"},
      {"1 2", "E050", 2, "'2'"},
      {"\"abc", "E050", 0, "unterminated"},
      {"@\"abc", "E050", 0, "unterminated"},
      {"a # b", "E050", 2, "'#'"},
      {"1e", "E050", 1, "exponent"},
      {"3abc", "E050", 0, "number"},
      {"\"\\q\"", "E050", 1, "escape"},
      {"'c'", "E050", 0, "character"},
      {"99999999999999999999", "E050", 0, "too large"},
      {"9223372036854775808", "E050", 0, "too large"},
      {"1e999", "E050", 0, "range"},
      {"a.", "E050", 2, "member"},
      {"true ? 1", "E050", 8, "':'"},
      {"speeed * 2", "E051", 0, "did you mean 'speed'?"},
      {"a + bogus", "E051", 4, "bogus"},
      {"count + 1", "E051", 0, "did you mean 'state.count'?"},
      {"state.cont", "E051", 6, "did you mean 'count'?"},
      {"state", "E051", 0, "state.X"},
      {"sqrt + 1", "E051", 0, "function"},
      {"True", "E051", 0, "did you mean 'true'?"},
      {"true + 1", "E052", 5, "bool and int"},
      {"\"a\" < 1", "E052", 4, "string and int"},
      {"!3", "E052", 0, "int"},
      {"NOT a", "E052", 0, "'NOT'"},
      {"-flag", "E052", 0, "bool"},
      {"null", "E052", 0, "no null"},
      {"1 ? 2 : 3", "E052", 2, "bool"},
      {"true ? 1 : \"x\"", "E052", 5, "int and string"},
      {"list[1.5]", "E052", 4, "(int)"},
      {"i[0]", "E052", 1, "index"},
      {"(int)flag", "E052", 0, "bool"},
      {"sqrt(flag)", "E052", 5, "bool"},
      {"i && flag", "E052", 2, "int and bool"},
      {"1.5 & 2", "E052", 4, "number and int"},
      {"a.x", "E052", 2, "number"},
      {"name == 1", "E052", 5, "string and int"},
      {"sqr(2)", "E053", 0, "did you mean 'sqrt'?"},
      {"Math.Sqrt(2)", "E053", 5, "functions"},
      {"1 + sqrt(1, 2)", "E054", 4, "1 argument"},
      {"atan2(1)", "E054", 0, "2 arguments"},
      {"min(1)", "E054", 0, "at least 2"},
      {"clamp(1, 2)", "E054", 0, "3 arguments"},
      {"pose.y", "E055", 5, "did you mean 'x'?"},
      {"points[0].w", "E055", 10, "point has no field 'w'"},
      {"list.Size", "E055", 5, "Length"},
      {"name.Count", "E055", 5, "Length"},
      {std::string(65, '(') + "1" + std::string(65, ')'), "E056", 64, "64"},
      {"\"Größe\" + bogus", "E051", 10},  // columns count characters, not UTF-8 bytes
  };
  Env env = make_env();
  for (const auto& c : cases) {
    Diagnostics diags;
    auto program = compile(c.text, env.scope, diags, kLoc, "calc");
    EXPECT_FALSE(program.has_value()) << c.text;
    ASSERT_FALSE(diags.items().empty()) << c.text;
    const Diagnostic& d = diags.items().front();
    EXPECT_EQ(d.code, c.code) << c.text << "\n" << dump_diags(diags);
    EXPECT_EQ(d.loc.line, 3) << c.text;
    EXPECT_EQ(d.loc.column, 10 + 1 + c.offset) << c.text << "\n" << dump_diags(diags);
    EXPECT_EQ(d.loc.file, kLoc.file);
    EXPECT_EQ(d.loc.pointer, kLoc.pointer);
    EXPECT_EQ(d.block, "calc");
    EXPECT_NE((d.message + " " + d.hint).find(c.hint_has), std::string::npos) << c.text << "\n"
                                                                              << dump_diags(diags);
  }
}

// A message of no known type (an imported VPL service with no Formica equivalent): the hint
// says the type is what is missing, not which names are close.
TEST(ExprDiagnostics, AnUntypedMessageSaysSoInTheHint) {
  Scope untyped;  // value: any
  untyped.state = {{"LeftSpeed", Type::number()}};
  auto first = [&](const char* text) {
    Diagnostics diags;
    EXPECT_FALSE(compile(text, untyped, diags, kLoc, "calc")) << text;
    return diags.items().empty() ? Diagnostic{} : diags.items().front();
  };
  const Diagnostic field = first("Confidence > 0.7");
  EXPECT_EQ(field.code, "E051");
  EXPECT_NE(field.hint.find("'Confidence' is a field of the incoming message"), std::string::npos)
      << field.hint;
  EXPECT_NE(field.hint.find("no known type (any)"), std::string::npos) << field.hint;
  EXPECT_NE(field.hint.find("state.LeftSpeed"), std::string::npos) << field.hint;
  const Diagnostic compared = first("value > 0.7");
  EXPECT_EQ(compared.code, "E052");
  EXPECT_NE(compared.hint.find("the left operand has no known type (any)"), std::string::npos)
      << compared.hint;
  EXPECT_NE(first("1 + value").hint.find("the right operand"), std::string::npos);
  // A close name is still the better hint, and a typed message keeps the old one.
  EXPECT_EQ(first("LeftSped > 1").hint, "did you mean 'state.LeftSpeed'?");
  Env env = make_env();
  Diagnostics typed;
  EXPECT_FALSE(compile("bogus", env.scope, typed, kLoc, "calc"));
  EXPECT_EQ(typed.items().front().hint.find("no known type"), std::string::npos);
}

TEST(ExprDiagnostics, CollectsEveryUnknownName) {
  Env env = make_env();
  Diagnostics diags;
  EXPECT_FALSE(compile("bogus1 + pose.q * state.nope - sqr(flag + 1)", env.scope, diags, kLoc));
  std::vector<std::string> codes;
  for (const auto& d : diags.items()) codes.push_back(d.code);
  EXPECT_EQ(codes, (std::vector<std::string>{"E051", "E055", "E051", "E052", "E053"}))
      << dump_diags(diags);
}

TEST(ExprDiagnostics, NestingLimits) {
  Env env = make_env();
  auto errors_of = [&](const std::string& text) {
    Diagnostics diags;
    EXPECT_FALSE(compile(text, env.scope, diags, kLoc)) << text.substr(0, 40);
    return diags;
  };
  std::string nested_index = "list[";
  for (int k = 0; k < 5000; ++k) nested_index += "ints[";
  nested_index += "0";
  // 10,000 parentheses: one E056, no stack overflow.
  Diagnostics deep = errors_of(std::string(10000, '(') + "1" + std::string(10000, ')'));
  ASSERT_EQ(deep.items().size(), 1u) << dump_diags(deep);
  EXPECT_EQ(deep.items()[0].code, "E056");
  for (std::string text :
       {std::string(10000, '-') + "1", std::string(10000, '!') + "true",
        std::string(10000, '(') + "1", "sqrt(" + std::string(10000, '('), nested_index,
        std::string(5000, '(') + "(int)" + std::string(5000, '(')}) {
    Diagnostics d = errors_of(text);
    ASSERT_EQ(d.items().size(), 1u) << text.substr(0, 20) << dump_diags(d);
    EXPECT_EQ(d.items()[0].code, "E056") << text.substr(0, 20);
  }
  // A long flat chain is limited by tree depth, not by recursion.
  std::string chain = "1";
  for (int k = 0; k < 10000; ++k) chain += " + 1";
  EXPECT_EQ(errors_of(chain).items().at(0).code, "E056");
  // Just inside the limits works.
  std::string ok = std::string(kMaxNesting - 1, '(') + "1" + std::string(kMaxNesting - 1, ')');
  EXPECT_EQ(eval_ok(ok), Value(1));
  std::string sum = "1";
  for (int k = 0; k < 200; ++k) sum += " + 1";
  EXPECT_EQ(eval_ok(sum), Value(201));
}

TEST(ExprSyntaxOnly, AcceptsUnresolvedNamesAndNull) {
  for (std::string text : {"Sensor.Readings[\"front\"].Value", "Gear.Low", "(int)Gear.Low * 2",
                           "null", "value = Gear.High", "Items[0].Name + Items.Count"}) {
    Diagnostics diags;
    EXPECT_TRUE(check_syntax(text, diags, kLoc)) << text << dump_diags(diags);
    EXPECT_TRUE(diags.items().empty());
  }
  Diagnostics diags;
  EXPECT_FALSE(check_syntax("1 +", diags, kLoc));
  EXPECT_TRUE(diags.contains("E050"));
  EXPECT_FALSE(check_syntax(std::string(10000, '('), diags, kLoc));
  EXPECT_TRUE(diags.contains("E056"));
}

TEST(ExprPerformance, ScalarEvalDoesNotAllocate) {
#if FORMICA_COUNT_ALLOCATIONS
  Env env = make_env();
  Diagnostics diags;
  for (std::string text : {"a * 2 + b", "i > 3 AND flag ? hypot(pose.x, pose.z) : -1",
                           "state.count * 2 + wrap_angle(state.gain)", "list[1] + ints.Count"}) {
    auto program = compile(text, env.scope, diags, kLoc);
    ASSERT_TRUE(program) << dump_diags(diags);
    Value out;
    Fault fault;
    g_allocations = 0;
    g_counting = true;
    bool ok = program->eval(env.value, env.state.data(), out, fault);
    g_counting = false;
    EXPECT_TRUE(ok);
    EXPECT_EQ(g_allocations, 0) << text;
  }
  // The counter is live: joining strings does allocate.
  auto join = compile("name + \"!\"", env.scope, diags, kLoc);
  ASSERT_TRUE(join);
  Value out;
  Fault fault;
  g_allocations = 0;
  g_counting = true;
  join->eval(env.value, env.state.data(), out, fault);
  g_counting = false;
  EXPECT_GT(g_allocations, 0);
#else
  GTEST_SKIP() << "allocation counting is off under sanitizers";
#endif
}

TEST(ExprPerformance, ScalarEvalTiming) {
  Env env = make_env();
  Diagnostics diags;
  auto program = compile("a * 2 + b", env.scope, diags, kLoc);
  ASSERT_TRUE(program);
  Value out;
  Fault fault;
  constexpr int kRuns = 200'000;
  double best = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 5; ++round) {  // the best of five rounds: others share the CPU
    double sum = 0;
    auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kRuns; ++k) {
      program->eval(env.value, env.state.data(), out, fault);
      sum += out.as_number();
    }
    auto ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start);
    EXPECT_DOUBLE_EQ(sum, 5.5 * kRuns);
    best = std::min(best, ns.count() / kRuns);
  }
  // Reported, not asserted: timing depends on the machine and on sanitizers.
  RecordProperty("ns_per_eval", std::to_string(best));
  std::cout << "a * 2 + b: " << best << " ns per eval\n";
}

TEST(ExprProgram, DumpShowsTheBytecode) {
  Env env = make_env();
  Diagnostics diags;
  auto program = compile("a * 2 + b", env.scope, diags, kLoc);
  ASSERT_TRUE(program);
  EXPECT_EQ(program->dump(), "0: LoadN value.0\n1: PushN 2\n2: MulN\n3: LoadN value.1\n4: AddN\n");
  EXPECT_FALSE(function_signatures().empty());
}

TEST(ExprProgram, DefaultProgramYieldsNothing) {
  Program empty;
  Value out = 1.5;
  Fault fault;
  EXPECT_TRUE(empty.eval(Value(3), nullptr, out, fault));
  EXPECT_TRUE(out.is_nothing());
  EXPECT_TRUE(empty.type().is_any());
}

}  // namespace
}  // namespace formica::expr
