// Private to engine/expr_*.cpp: the syntax tree shared by the parser and the compiler, and
// the bytecode shared by the compiler and the evaluator.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica::expr::detail {

// Two stacks: scalars (bool as 0/1, int, number) in 8-byte slots, and Values for strings,
// lists, records and `any`. Suffixes: I int (and bool), N number, B bool, O object.
// clang-format off
#define FORMICA_EXPR_OPS(X)                                                                 \
  X(PushI) X(PushN) X(PushO)              /* immediate i or d; constant a */                \
  X(LoadI) X(LoadN) X(LoadB) X(LoadO)     /* path: start a, length b, root c; kind i */     \
  X(FieldI) X(FieldN) X(FieldB) X(FieldO) /* field a of the record on top; kind i */        \
  X(IndexI) X(IndexN) X(IndexB) X(IndexO) /* list (object) [int (scalar)]; kind i */        \
  X(LenS) X(LenL)                                                                           \
  X(I2N) X(N2I) X(S2I) X(S2N)             /* S2: a string's text read as a number */        \
  X(AddI) X(SubI) X(MulI) X(DivI) X(ModI) X(NegI)                                           \
  X(AddN) X(SubN) X(MulN) X(DivN) X(ModN) X(NegN)                                           \
  X(AndI) X(OrI) X(XorI) X(NotB)                                                            \
  X(EqI) X(NeI) X(LtI) X(LeI) X(GtI) X(GeI)                                                 \
  X(EqN) X(NeN) X(LtN) X(LeN) X(GtN) X(GeN)                                                 \
  X(EqO) X(NeO)                                                                             \
  X(Jmp) X(Jf) X(Jt)                      /* target a; Jf and Jt pop the condition */       \
  X(Sqrt) X(Pow) X(Sin) X(Cos) X(Tan) X(Asin) X(Acos) X(Atan) X(Atan2) X(Hypot) X(Exp)      \
  X(Log) X(Floor) X(Ceil) X(Round) X(Deg) X(Rad) X(WrapAngle)                               \
  X(AbsI) X(MinI) X(MaxI) X(ClampI) X(SignI)                                                \
  X(AbsN) X(MinN) X(MaxN) X(ClampN) X(SignN)                                                \
  X(StrI) X(StrN) X(StrB) X(StrO) X(Concat) /* string joining */                            \
  X(BoxI) X(BoxN) X(BoxB)                 /* scalar to object, for == with any */          \
  X(MakeRecord)                           /* b objects into a record of type types_[a] */ \
  X(MakeList)                             /* b objects into a list */                      \
  X(Widen)                                /* object to type types_[a] (int to number) */   \
  X(Expect)                               /* an `any` object must be of kind i */          \
  X(ListAppend) X(ListInsert) X(ListRemoveAt) X(ListConcat) /* list first, index scalar */ \
  X(ListReverse) X(ListSort) X(ListClear) /* ListSort: items of kind i */
// clang-format on

enum class Op : uint16_t {
#define FORMICA_EXPR_ENUM(name) name,
  FORMICA_EXPR_OPS(FORMICA_EXPR_ENUM)
#undef FORMICA_EXPR_ENUM
};

/// Object stack depth (each slot is a Value); deeper expressions are rejected with E056.
inline constexpr int kMaxObjectStack = 64;

/// Diagnostics at a character of the expression.
class Reporter {
 public:
  Reporter(std::string_view text, Diagnostics& diags, const SourceLoc& loc,
           const std::string& block)
      : text_(text), diags_(diags), loc_(loc), block_(block) {}

  /// Adds a diagnostic at a byte offset of the text.
  void error(std::string_view code, int offset, std::string message, std::string hint = {});
  int errors() const { return errors_; }

 private:
  std::string_view text_;
  Diagnostics& diags_;
  const SourceLoc& loc_;
  const std::string& block_;
  int errors_ = 0;
};

// clang-format off
enum class Tok : uint8_t {
  End, Int, Number, String, Ident, True, False, Null,
  LParen, RParen, LBracket, RBracket, LBrace, RBrace, Dot, Comma, Question, Colon,
  OrOr, AndAnd, Or, Xor, And, Eq, Ne, Lt, Le, Gt, Ge,
  Plus, Minus, Star, Slash, Percent, Not,
};
// clang-format on

/// The syntax tree is a flat array of nodes; children are indices into it.
// clang-format off
enum class NodeKind : uint8_t {
  Int, Number, Bool, String, Null, Name, Member, Index, Call, Unary, Binary, Ternary, Cast,
  Record,  // {name: args[0], ...}: field names in `names`
  List,    // [args...], or list<T>(args...) with T's text in `text`
};
// clang-format on
enum class CastTo : uint8_t { Int, Number, Bool };

struct Node {
  NodeKind kind = NodeKind::Int;
  Tok op = Tok::End;
  CastTo cast = CastTo::Int;
  int start = 0;  // offset of the first character
  int pos = 0;    // offset of what an error points at: operator, name, member, function
  int len = 0;    // length of that token, for spelling operators as written (AND, =)
  int a = -1, b = -1, c = -1;
  std::vector<int> args;
  std::vector<std::string> names;  // a record literal's field names
  int64_t int_value = 0;
  double number = 0;
  std::string text;
  int depth = 1;

  // Set by the checker.
  Type type;
  bool bad = false;
  int root = -2;  // -1: a path from `value`; >= 0: from state[root]; -2: not a path
  std::vector<int32_t> path;
  // Known at compile time: a literal, a parameter, or an operation on those (folded).
  bool is_const = false;
  Value constant;
};

/// Lexes and parses `text` into `nodes`; returns the root, or -1 after reporting E050/E056.
int parse_text(std::string_view text, Reporter& rep, std::vector<Node>& nodes);

}  // namespace formica::expr::detail
