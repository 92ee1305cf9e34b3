// Expressions that read the diagram's parameters (`param.X`, folded to constants when they
// compile) and build records (`{d: hypot(x, z), e: atan2(x, z)}`).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "engine/expr/expr.h"

namespace formica::expr {
namespace {

const SourceLoc kLoc{"d.diagram.json", 3, 10, "/blocks/0/params/expression"};

// `value` is a message {a, b, i}; the diagram has five parameters.
Scope make_scope() {
  Scope scope;
  scope.value_type =
      Type::record("", {{"a", Type::number()}, {"b", Type::number()}, {"i", Type::integer()}});
  scope.state = {{"count", Type::integer()}};
  scope.params = {{"gain", Type::number(), Value(2.5)},
                  {"n", Type::integer(), Value(3)},
                  {"label", Type::string(), Value("ada")},
                  {"origin", Type::vec2(), Value::vec2(1.0, -2.0)},
                  {"d", Type::number(), Value(0.0)}};
  return scope;
}
Value message(double a, double b, int64_t i) {
  return Value::record(make_scope().value_type, {a, b, i});
}

std::optional<Program> compile_ok(const std::string& text, const Scope& scope = make_scope()) {
  Diagnostics diags;
  auto program = compile(text, scope, diags, kLoc, "calc");
  EXPECT_TRUE(program.has_value()) << text << "\n" << format_diagnostics(diags);
  return program;
}

Value eval_ok(const std::string& text, const Value& value = message(1.5, 4.0, 7)) {
  auto program = compile_ok(text);
  if (!program) return {};
  Value out;
  Fault fault;
  const Value state[] = {Value(4)};
  EXPECT_TRUE(program->eval(value, state, out, fault)) << text << ": " << fault.message;
  EXPECT_EQ(out.type(), program->type()) << text << " gave " << out.str();
  return out;
}

// The first diagnostic of an expression that must not compile.
Diagnostic first_error(const std::string& text, const Scope& scope = make_scope()) {
  Diagnostics diags;
  EXPECT_FALSE(compile(text, scope, diags, kLoc, "calc")) << text;
  EXPECT_FALSE(diags.items().empty()) << text;
  return diags.items().empty() ? Diagnostic{} : diags.items().front();
}

TEST(ExprParams, ReadTheValuesOfThisUseWithTheirDeclaredTypes) {
  EXPECT_EQ(eval_ok("a * param.gain"), Value(1.5 * 2.5));
  EXPECT_EQ(eval_ok("param.n + i"), Value(int64_t{10}));  // int stays int
  EXPECT_EQ(eval_ok("param.label + \"!\""), Value("ada!"));
  EXPECT_EQ(eval_ok("param.origin.z"), Value(-2.0));
  EXPECT_EQ(eval_ok("hypot(a - param.origin.x, b - param.origin.z)"),
            Value(std::hypot(1.5 - 1.0, 4.0 + 2.0)));
  EXPECT_EQ(compile_ok("param.origin")->type(), Type::vec2());
  // Another use of the diagram, other values: the same text folds to another constant.
  Scope other = make_scope();
  other.params[0].value = Value(-1.0);
  Diagnostics diags;
  auto program = compile("param.gain * 2", other, diags, kLoc);
  ASSERT_TRUE(program);
  EXPECT_EQ(program->dump(), "0: PushN -2\n");
}

TEST(ExprParams, FoldedAtCompileTimeSoTheProgramLooksNothingUp) {
  // A parameter is an immediate operand: no load, no name, no per-wave cost.
  EXPECT_EQ(compile_ok("a * param.gain")->dump(), "0: LoadN value.0\n1: PushN 2.5\n2: MulN\n");
  // Operations on constants only are computed once: 2.5 / 2 + 3 is one immediate.
  EXPECT_EQ(compile_ok("a * (param.gain / 2 + param.n)")->dump(),
            "0: LoadN value.0\n1: PushN 4.25\n2: MulN\n");
  EXPECT_EQ(compile_ok("sqrt(param.gain * 10) > 4 && i > param.n")->dump(),
            "0: PushI 1\n1: Jf 6\n2: LoadI value.2\n3: PushI 3\n4: GtI\n5: Jmp 7\n6: PushI 0\n");
  EXPECT_EQ(compile_ok("param.label + param.n")->dump(), "0: PushO \"ada3\"\n");
}

TEST(ExprFolding, GivesTheBitsTheRunWouldHaveComputed) {
  // The same expression over the same numbers, once from parameters (folded) and once from
  // the message (evaluated per wave): identical to the last bit.
  const double x = 0.7853981633974483, y = 1e-3;
  Scope folded = make_scope();
  folded.params = {{"x", Type::number(), Value(x)}, {"y", Type::number(), Value(y)}};
  Scope live = make_scope();
  live.value_type = Type::record("", {{"x", Type::number()}, {"y", Type::number()}});
  const Value xy = Value::record(live.value_type, {x, y});
  for (const char* body :
       {"sin(X) * Y + sqrt(X) / 3", "atan2(Y, X) - wrap_angle(X * 7)", "pow(X, Y) % 0.3"}) {
    std::string from_params = body, from_value = body;
    for (auto* s : {&from_params, &from_value}) {
      for (size_t p; (p = s->find('X')) != std::string::npos;) {
        s->replace(p, 1, s == &from_params ? "param.x" : "x");
      }
      for (size_t p; (p = s->find('Y')) != std::string::npos;) {
        s->replace(p, 1, s == &from_params ? "param.y" : "y");
      }
    }
    Diagnostics diags;
    auto a = compile(from_params, folded, diags, kLoc);
    auto b = compile(from_value, live, diags, kLoc);
    ASSERT_TRUE(a && b) << format_diagnostics(diags);
    EXPECT_EQ(a->dump().find("Load"), std::string::npos) << a->dump();
    Value va, vb;
    Fault fault;
    ASSERT_TRUE(a->eval(Value(), nullptr, va, fault));
    ASSERT_TRUE(b->eval(xy, nullptr, vb, fault));
    EXPECT_EQ(std::bit_cast<uint64_t>(va.as_number()), std::bit_cast<uint64_t>(vb.as_number()))
        << body;
  }
}

TEST(ExprFolding, AConstantThatFaultsIsLeftForTheRun) {
  // d is 0: the guarded division must compile and yield 0, the unguarded one fault when run.
  EXPECT_EQ(eval_ok("param.d == 0 ? 0.0 : 1 / param.d"), Value(0.0));
  auto program = compile_ok("a + 1 / param.d");
  ASSERT_TRUE(program);
  Value out;
  Fault fault;
  EXPECT_FALSE(program->eval(message(1, 2, 3), nullptr, out, fault));
  EXPECT_EQ(fault.code, "math.div_zero");
}

TEST(ExprParams, ErrorsNameWhatExists) {
  Diagnostic d = first_error("a * param.gian");
  EXPECT_EQ(d.code, "E051");
  EXPECT_EQ(d.loc.column, 10 + 1 + 10);  // at the name after `param.`
  EXPECT_NE(d.message.find("param.gian"), std::string::npos) << d.message;
  EXPECT_EQ(d.hint, "did you mean 'gain'?");

  d = first_error("param * 2");
  EXPECT_EQ(d.code, "E051");
  EXPECT_NE(d.hint.find("gain, n, label, origin, d"), std::string::npos) << d.hint;

  d = first_error("gian * a");  // a bare name close to a parameter
  EXPECT_EQ(d.hint, "did you mean 'param.gain'?");

  d = first_error("param.label * 2");  // a type error keeps its code
  EXPECT_EQ(d.code, "E052");
  EXPECT_NE(d.message.find("string and int"), std::string::npos) << d.message;

  d = first_error("param.origin.y");
  EXPECT_EQ(d.code, "E055");

  Scope none = make_scope();
  none.params.clear();
  d = first_error("param.gain", none);
  EXPECT_EQ(d.code, "E051");
  EXPECT_EQ(d.hint, "the diagram declares no parameters");
}

TEST(ExprParams, AnInvalidDeclarationIsNotReportedTwice) {
  Scope scope = make_scope();
  scope.params[0].value = Value();  // E035 where it is declared
  Diagnostics diags;
  EXPECT_FALSE(compile("a * param.gain", scope, diags, kLoc));
  EXPECT_TRUE(diags.items().empty()) << format_diagnostics(diags);
}

TEST(ExprParams, SyntaxOnlyChecksStillCheckParameterNames) {
  Scope scope = make_scope();
  Diagnostics diags;
  EXPECT_TRUE(check_syntax("unknown_field * param.gain", diags, kLoc, "calc", &scope));
  EXPECT_FALSE(check_syntax("unknown_field * param.gian", diags, kLoc, "calc", &scope));
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].code, "E051");
  EXPECT_TRUE(check_syntax("param.gian", diags, kLoc)) << "without a scope, syntax only";
}

TEST(ExprParams, ParamsReadListsEachNameOnceInOrder) {
  EXPECT_EQ(params_read("param.b * x + param.a - param.b.c"), (std::vector<std::string>{"b", "a"}));
  EXPECT_TRUE(params_read("state.a + value.param").empty());
  EXPECT_TRUE(params_read("param.a +").empty()) << "nothing from an expression that fails";
}

TEST(ExprRecords, LiteralsAreTypedFieldByField) {
  auto program = compile_ok("{d: hypot(a, b), e: atan2(a, b) - 1, k: i * 2, tag: \"x\"}");
  ASSERT_TRUE(program);
  EXPECT_EQ(program->type().str(), "{d: number, e: number, k: int, tag: string}");
  Value out = eval_ok("{d: hypot(a, b), e: atan2(a, b) - 1, k: i * 2, tag: \"x\"}");
  ASSERT_TRUE(out.is_record());
  EXPECT_EQ(out.field(0), Value(std::hypot(1.5, 4.0)));
  EXPECT_EQ(out.field(1), Value(std::atan2(1.5, 4.0) - 1));
  EXPECT_EQ(out.field(2), Value(int64_t{14}));
  EXPECT_EQ(out.field(3), Value("x"));
  // Records compare by shape, so {x, z} of numbers is a vec2 and goes where a vec2 goes.
  EXPECT_EQ(compile_ok("{x: a, z: b}")->type(), Type::vec2());
  EXPECT_EQ(eval_ok("{x: a, z: b}"), Value::vec2(1.5, 4.0));
  // Nested, with a trailing comma.
  EXPECT_EQ(compile_ok("{p: {x: a, z: b}, n: i,}")->type().str(),
            "{p: {x: number, z: number}, n: int}");
}

TEST(ExprRecords, FieldsOfAnyRecordExpression) {
  EXPECT_EQ(eval_ok("{d: a * 2, e: b}.d"), Value(3.0));
  EXPECT_EQ(eval_ok("(i > 3 ? {x: a, z: b} : param.origin).z"), Value(4.0));
  EXPECT_EQ(eval_ok("{p: {x: a, z: b}}.p.x + 1"), Value(2.5));
  EXPECT_EQ(eval_ok("{x: 1.5, z: 4.0} == {x: a, z: b}"), Value(true));
  // A record of constants is one constant.
  EXPECT_EQ(compile_ok("{x: param.gain, z: 1.0}")->dump(), "0: PushO {x: 2.5, z: 1}\n");
}

TEST(ExprRecords, AMissingFieldNamesTheFieldsThatExist) {
  Diagnostic d = first_error("{dist: a, bearing: b}.distance");
  EXPECT_EQ(d.code, "E055");
  EXPECT_NE(d.message.find("has no field 'distance' (its fields: dist, bearing)"),
            std::string::npos)
      << d.message;
  d = first_error("{dist: a, bearing: b}.bearng");
  EXPECT_EQ(d.hint, "did you mean 'bearing'?");
}

TEST(ExprRecords, SyntaxErrors) {
  struct Case {
    const char* text;
    const char* has;
  };
  for (const Case& c : {Case{"{}", "at least one field"}, Case{"{a: 1, a: 2}", "appears twice"},
                        Case{"{1: 2}", "field name"}, Case{"{a 1}", "':'"}, Case{"{a: 1", "'}'"},
                        Case{"{a: 1; b: 2}", "';'"}}) {
    Diagnostic d = first_error(c.text);
    EXPECT_EQ(d.code, "E050") << c.text;
    EXPECT_NE(d.message.find(c.has), std::string::npos) << c.text << ": " << d.message;
  }
}

}  // namespace
}  // namespace formica::expr
