// The expression language of the Calculate, If and Switch blocks: VPL's C#-like syntax
// (`=` and `==` compare, AND OR NOT, `^` is XOR, `+` joins strings, casts, `16000f`,
// `@"verbatim"`), plus the maths functions VPL lacked (sqrt, atan2, wrap_angle, ...), the
// diagram's parameters (`param.gain`) and record literals (`{d: hypot(x, z), e: 0.5}`).
//
// An expression is typed once, when the diagram loads, and compiled to a flat typed
// bytecode. Parameters and every operation on constants only are folded then, so
// `value * param.gain / 2` costs one multiplication. Evaluating it looks up no names and, for
// bool/int/number expressions, allocates nothing: a scalar expression such as `a * 2 + b` costs
// tens of nanoseconds.
//
//   expr::Scope scope{Type::pose()};
//   auto program = expr::compile("hypot(x, z) > 1", scope, diags, loc);
//   Value out; expr::Fault fault;
//   if (program && program->eval(Value::pose(1, 1, 0), nullptr, out, fault)) ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica::expr {

/// A diagram parameter as an expression sees it: `param.gain`. Its value is the one of this
/// use of the diagram, so the expression folds it to a constant when it compiles.
struct ScopeParam {
  std::string name;
  Type type;
  Value value;  // nothing when the declaration is invalid (reported where it is written)
};

/// What names mean, at compile time.
struct Scope {
  Type value_type = Type::any();  // type of `value`, the incoming message
  // Fields of a record `value` are also visible by bare name (VPL: `left` for value.left).
  std::vector<std::pair<std::string, Type>> state;  // state.X: the diagram's variables, by index
  std::vector<ScopeParam> params;                   // param.X: the diagram's parameters
};

/// Why an evaluation produced no value. Codes: "math.div_zero", "math.domain",
/// "math.non_finite", "math.overflow", "index.range", "value.type" (a run-time value that
/// does not have the type the expression was compiled for: a bug of the caller).
struct Fault {
  std::string code;
  std::string message;
};

namespace detail {
struct Compiler;
// One bytecode instruction; the opcodes live in engine/expr/expr_internal.h.
struct Instr {
  uint16_t op = 0;
  int32_t a = 0;  // jump target, field index, path start, constant index, ...
  int32_t b = 0;  // path length
  int32_t c = 0;  // path root: -1 for `value`, else a state index
  int64_t i = 0;  // int or bool immediate
  double d = 0;   // number immediate
};
}  // namespace detail

/// A compiled expression: immutable, cheap to evaluate, safe to share between threads.
class Program {
 public:
  /// An empty program, of type any, that evaluates to nothing; compile() makes real ones.
  Program() = default;

  /// Result type, fixed at compile time.
  const Type& type() const { return type_; }

  /// Evaluates against the incoming value and the variables (state[i] matches
  /// Scope::state[i]). Returns false and fills `fault` on invalid maths (division by zero,
  /// sqrt or log of a negative, asin out of [-1, 1], a non-finite number result, integer
  /// overflow, an index out of range); never undefined behaviour.
  bool eval(const Value& value, const Value* state, Value& out, Fault& fault) const;

  /// Indices of the state variables it reads, ascending (for dependency analysis).
  const std::vector<int>& state_reads() const { return state_reads_; }

  /// The bytecode, one instruction per line, for tests (no command prints it; `formica dot`
  /// prints the compiled graph, `formica diagnostics` the diagnostic codes).
  std::string dump() const;

 private:
  friend struct detail::Compiler;
  template <int kObjects>  // object stack depth; 0 = scalars only
  bool run(const Value& value, const Value* state, Value& out, Fault& fault) const;

  Type type_;
  std::vector<detail::Instr> code_;
  std::vector<Value> constants_;  // strings, lists and records known at compile time
  std::vector<Type> types_;       // of record literals (MakeRecord) and Widen targets
  std::vector<int32_t> paths_;    // field indices of path loads (value.a.b, state.x.y)
  std::vector<int> state_reads_;
  bool uses_objects_ = false;  // false: every intermediate is a scalar, no Value is made
  int max_objects_ = 0;        // deepest object stack; shallow programs get a small stack
};

/// Parser limits. Deeper input is rejected with E056, so that neither the parser nor the
/// evaluator can exhaust a stack.
inline constexpr int kMaxNesting = 64;     // parentheses, unary operators, calls, ternaries
inline constexpr int kMaxTreeDepth = 256;  // long operator chains such as 1+1+...+1
inline constexpr int kMaxStack = 256;      // evaluation stack slots

/// Parses and types `text`. On error adds diagnostics (E050..E056) located at `loc` with
/// the column advanced to the offending character, and returns nullopt. `loc.column` is the
/// opening quote of the JSON string, so the character at offset k is at column
/// loc.column + 1 + k, counting UTF-8 code points (a column of 0, unknown, stays 0). Every
/// unknown name and type error is reported, not only the first; a syntax error stops there.
std::optional<Program> compile(std::string_view text, const Scope& scope, Diagnostics& diags,
                               const SourceLoc& loc, const std::string& block = {});

/// Parses without resolving names or types (for imported VPL, whose names refer to .NET
/// types Formica does not know, and for a block that never fires). Returns false after
/// adding E050 or E056. With a scope, `param.X` names are checked too (E051): they do not
/// depend on what arrives.
bool check_syntax(std::string_view text, Diagnostics& diags, const SourceLoc& loc,
                  const std::string& block = {}, const Scope* params = nullptr);

/// The names X of every `param.X` in `text`, in order of appearance, without duplicates;
/// empty when it does not parse. The compiler uses it to know which diagram parameters the
/// expressions of a diagram read (W036), before any block is set up.
std::vector<std::string> params_read(std::string_view text);

/// The functions an expression may call, for catalogs and editors: "sqrt(x)", "atan2(y, x)".
const std::vector<std::string>& function_signatures();

}  // namespace formica::expr
