// libFuzzer target for the expression language (engine/expr/expr.h): any text must compile
// or give coded diagnostics (E050..E056), and a program that compiles must evaluate to a
// value or a fault, never crash, hang or overflow a stack. The first byte picks what
// `value` is (a number, a bool, a string, a record with a list, a list, any, a pose), so
// that typing and evaluation see every kind; the rest is the expression. Build and run:
// docs/reliability.md, "Fuzzing".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/expr/expr.h"

namespace {

using namespace formica;

struct Subject {
  Type type;
  Value value;
};

Subject subject(uint8_t pick) {
  const Type numbers = Type::list(Type::number());
  const Type robot = Type::record("robot", {{"x", Type::number()},
                                            {"z", Type::number()},
                                            {"name", Type::string()},
                                            {"on", Type::boolean()},
                                            {"slots", Type::list(Type::integer())}});
  switch (pick % 7) {
    case 0:
      return {Type::number(), Value(1.5)};
    case 1:
      return {Type::boolean(), Value(true)};
    case 2:
      return {Type::string(), Value("f1")};
    case 3:
      return {robot, Value::record(robot, {Value(0.25), Value(-3.0), Value("leader"), Value(false),
                                           Value::list({Value(1), Value(2), Value(3)})})};
    case 4:
      return {numbers, Value::list({Value(0.5), Value(-2.0)})};
    case 5:
      return {Type::any(), Value(int64_t{7})};
    default:
      return {Type::pose(), Value::pose(1, 2, 0.5)};
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const Subject s = subject(data[0]);
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  expr::Scope scope;
  scope.value_type = s.type;
  scope.state = {
      {"count", Type::integer()}, {"p", Type::vec2()}, {"names", Type::list(Type::string())}};
  scope.params = {{"gain", Type::number(), Value(2.5)},
                  {"slot", Type::integer(), Value(2)},
                  {"label", Type::string(), Value("follower")},
                  {"on", Type::boolean(), Value(true)}};
  const Value state[] = {Value(int64_t{3}), Value::vec2(0.5, -1),
                         Value::list({Value("a"), Value("bc")})};
  Diagnostics diags;
  const SourceLoc loc{"fuzz.diagram.json", 1, 1};
  (void)expr::check_syntax(text, diags, loc, "fuzz", &scope);
  (void)expr::params_read(text);
  if (auto program = expr::compile(text, scope, diags, loc, "fuzz")) {
    Value out;
    expr::Fault fault;
    (void)program->eval(s.value, state, out, fault);
    (void)program->dump();
  }
  return 0;
}
