// Evaluating a compiled expression: a switch over flat bytecode with two fixed-size stacks.
// Scalar programs never create a Value until the result, so they never allocate. Every
// operation that could be undefined in C++ (overflow, division by zero, a run-time value of
// the wrong kind) is checked and becomes a Fault.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>

#include "engine/core/geometry.h"
#include "engine/expr/expr.h"
#include "engine/expr/expr_internal.h"

namespace formica::expr {

using detail::Instr;
using detail::Op;

namespace {

union Slot {
  int64_t i;  // ints, and bools as 0 or 1
  double d;
};

// Fault paths are cold and out of line, so the loop stays small.
[[gnu::cold, gnu::noinline]] bool fail(Fault& fault, const char* code, std::string message) {
  fault.code = code;
  fault.message = std::move(message);
  return false;
}
std::string show(double d) {
  return Value(d).str();
}

[[gnu::cold, gnu::noinline]] bool not_a_number(Fault& fault, const Value& text) {
  return fail(fault, "value.parse", "cannot read \"" + text.as_string() + "\" as a number");
}
// A string's text as a number, as C#'s Convert read it: surrounding spaces allowed, nothing
// else; an int takes only whole numbers.
bool parse_number(const std::string& text, bool integer, double& d, int64_t& i) {
  size_t b = text.find_first_not_of(" \t"), e = text.find_last_not_of(" \t");
  if (b == std::string::npos) return false;
  std::string t = text.substr(b, e - b + 1);
  char* end = nullptr;
  errno = 0;
  if (integer) {
    long long v = std::strtoll(t.c_str(), &end, 10);
    i = v;
    return errno == 0 && end == t.c_str() + t.size();
  }
  d = std::strtod(t.c_str(), &end);
  return errno == 0 && end == t.c_str() + t.size() && std::isfinite(d);
}
[[gnu::cold, gnu::noinline]] bool wrong_value(Fault& fault) {
  return fail(fault, "value.type",
              "an input does not have the type the expression was compiled for");
}
[[gnu::cold, gnu::noinline]] bool div_zero(Fault& fault, bool ints) {
  return fail(fault, "math.div_zero", ints ? "integer division by zero" : "division by zero");
}
[[gnu::cold, gnu::noinline]] bool int_overflow(Fault& fault, const char* what) {
  return fail(fault, "math.overflow", std::string("int overflow in ") + what);
}
[[gnu::cold, gnu::noinline]] bool not_finite(Fault& fault, const char* what) {
  return fail(fault, "math.non_finite", std::string("the result of ") + what + " is not finite");
}
[[gnu::cold, gnu::noinline]] bool domain(Fault& fault, const char* what, double x) {
  return fail(fault, "math.domain", std::string(what) + "(" + show(x) + ") is undefined");
}
[[gnu::cold, gnu::noinline]] bool clamp_order(Fault& fault, double lo, double hi) {
  return fail(fault, "math.domain", "clamp(x, " + show(lo) + ", " + show(hi) + "): lo > hi");
}
[[gnu::cold, gnu::noinline]] bool out_of_range(Fault& fault, int64_t index, size_t size) {
  return fail(
      fault, "index.range",
      "index " + std::to_string(index) + " is out of range for a list of " + std::to_string(size));
}

// The result of an operator: a non-finite number means invalid maths (inf - inf, 1e308 * 10).
inline bool arith(Slot& slot, double r, Fault& fault, const char* what) {
  if (!std::isfinite(r)) [[unlikely]]
    return not_finite(fault, what);
  slot.d = r;
  return true;
}
// The result of a function: NaN means outside its domain, infinity an overflow.
inline bool func(Slot& slot, double r, Fault& fault, const char* name, double x) {
  if (!std::isfinite(r)) [[unlikely]] {
    return std::isnan(r) ? domain(fault, name, x) : not_finite(fault, name);
  }
  slot.d = r;
  return true;
}

[[gnu::always_inline]] inline const Value* walk(const Value& value, const Value* state,
                                                const int32_t* path, int len, int root) {
  const Value* v = &value;
  if (root >= 0) {
    if (!state) return nullptr;
    v = &state[root];
  }
  for (int k = 0; k < len; ++k) {
    if (!v->is_record()) return nullptr;
    const auto& fields = v->as_record().fields;
    if (static_cast<size_t>(path[k]) >= fields.size()) return nullptr;
    v = &fields[path[k]];
  }
  return v;
}

const Value* field(const Value& record, int32_t index) {
  if (!record.is_record()) return nullptr;
  const auto& fields = record.as_record().fields;
  return static_cast<size_t>(index) < fields.size() ? &fields[index] : nullptr;
}

// Does a run-time object have the kind its static type promises (Instr::i holds the Kind)?
bool has_kind(const Value& v, int64_t kind) {
  switch (static_cast<Kind>(kind)) {
    case Kind::String:
      return v.is_string();
    case Kind::List:
      return v.is_list();
    case Kind::Record:
      return v.is_record();
    default:
      return true;
  }
}

// Characters, not bytes, so that "Größe".Length is 5.
int64_t utf8_length(const std::string& s) {
  int64_t n = 0;
  for (char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

using geometry::wrap_angle;

// Is an `any` item of the kind a list's items have? An int counts as a number, and becomes one.
bool expect_kind(Value& v, int64_t kind) {
  switch (static_cast<Kind>(kind)) {
    case Kind::Bool:
      return v.is_bool();
    case Kind::Int:
      return v.is_int();
    case Kind::Number:
      if (v.is_int()) v = Value(v.as_number());
      return v.is_number();
    default:
      return has_kind(v, kind);
  }
}

// Ascending; NaN last, so that the order is strict and weak whatever the items.
bool item_less(const Value& a, const Value& b) {
  if (a.is_string()) return a.as_string() < b.as_string();
  if (a.is_bool()) return !a.as_bool() && b.as_bool();
  double x = a.as_number(), y = b.as_number();
  return x < y || (std::isnan(y) && !std::isnan(x));
}

bool sortable(const Value& v, int64_t kind) {
  switch (static_cast<Kind>(kind)) {
    case Kind::Bool:
      return v.is_bool();
    case Kind::String:
      return v.is_string();
    default:
      return v.is_numeric();
  }
}

// The list operations, out of the loop: they allocate anyway. `o` is the object stack and
// `op` its next free slot; a list is changed in place when the stack holds its only copy
// (Value::mutable_list), so append(append(l, a), b) copies l once.
bool list_op(const Instr& in, const std::vector<Type>& types, Slot* s, int& sp, Value* o, int& op,
             Fault& fault) {
  switch (static_cast<Op>(in.op)) {
    case Op::MakeList: {
      ValueList items(static_cast<size_t>(in.b));
      for (int k = in.b - 1; k >= 0; --k) items[static_cast<size_t>(k)] = std::move(o[--op]);
      o[op++] = Value::list(std::move(items));
      return true;
    }
    case Op::Widen:
      o[op - 1] = widen(o[op - 1], types[static_cast<size_t>(in.a)]);
      return true;
    case Op::Expect:
      return expect_kind(o[op - 1], in.i) || wrong_value(fault);
    case Op::ListAppend: {
      Value item = std::move(o[--op]);
      o[op - 1].mutable_list().push_back(std::move(item));
      return true;
    }
    case Op::ListInsert: {
      Value item = std::move(o[--op]);
      int64_t index = s[--sp].i;
      size_t size = o[op - 1].as_list().size();
      if (index < 0 || static_cast<uint64_t>(index) > size) return out_of_range(fault, index, size);
      ValueList& items = o[op - 1].mutable_list();
      items.insert(items.begin() + index, std::move(item));
      return true;
    }
    case Op::ListRemoveAt: {
      int64_t index = s[--sp].i;
      size_t size = o[op - 1].as_list().size();
      if (index < 0 || static_cast<uint64_t>(index) >= size)
        return out_of_range(fault, index, size);
      ValueList& items = o[op - 1].mutable_list();
      items.erase(items.begin() + index);
      return true;
    }
    case Op::ListConcat: {
      Value tail = std::move(o[--op]);
      const ValueList& more = tail.as_list();
      if (more.empty()) return true;
      ValueList& items = o[op - 1].mutable_list();
      items.insert(items.end(), more.begin(), more.end());
      return true;
    }
    case Op::ListReverse: {
      ValueList& items = o[op - 1].mutable_list();
      std::reverse(items.begin(), items.end());
      return true;
    }
    case Op::ListSort: {
      for (const Value& v : o[op - 1].as_list()) {
        if (!sortable(v, in.i)) return wrong_value(fault);
      }
      ValueList& items = o[op - 1].mutable_list();
      std::stable_sort(items.begin(), items.end(), item_less);
      return true;
    }
    case Op::ListClear:
      o[op - 1] = Value::list({});
      return true;
    default:
      return wrong_value(fault);
  }
}

}  // namespace

bool Program::eval(const Value& value, const Value* state, Value& out, Fault& fault) const {
  // The object stack is made and destroyed on every evaluation, so its size matters:
  // most expressions (a field, a string join) need one to four slots.
  if (!uses_objects_) return run<0>(value, state, out, fault);
  if (max_objects_ <= 4) return run<4>(value, state, out, fault);
  return run<detail::kMaxObjectStack>(value, state, out, fault);
}

template <int kObjects>
bool Program::run(const Value& value, const Value* state, Value& out, Fault& fault) const {
  Slot s[kMaxStack];
  int sp = 0;  // next free scalar slot
  struct NoObjects {};
  // Only programs that touch strings, lists or records pay for constructing Values.
  [[maybe_unused]] std::conditional_t<(kObjects > 0),
                                      std::array<Value, static_cast<size_t>(kObjects)>, NoObjects>
      o;
  [[maybe_unused]] int op = 0;  // next free object slot
  const Instr* code = code_.data();
  const int n = static_cast<int>(code_.size());

  for (int pc = 0; pc < n; ++pc) {
    const Instr& in = code[pc];
    switch (static_cast<Op>(in.op)) {
      case Op::PushI:
        s[sp++].i = in.i;
        break;
      case Op::PushN:
        s[sp++].d = in.d;
        break;
      case Op::PushO:
        if constexpr (kObjects > 0) o[op++] = constants_[in.a];
        break;

      case Op::LoadI: {
        const Value* v = walk(value, state, paths_.data() + in.a, in.b, in.c);
        if (!v || !v->is_int()) return wrong_value(fault);
        s[sp++].i = v->as_int();
        break;
      }
      case Op::LoadN: {
        const Value* v = walk(value, state, paths_.data() + in.a, in.b, in.c);
        if (!v || !v->is_numeric()) return wrong_value(fault);
        s[sp++].d = v->as_number();
        break;
      }
      case Op::LoadB: {
        const Value* v = walk(value, state, paths_.data() + in.a, in.b, in.c);
        if (!v || !v->is_bool()) return wrong_value(fault);
        s[sp++].i = v->as_bool();
        break;
      }
      case Op::LoadO: {
        const Value* v = walk(value, state, paths_.data() + in.a, in.b, in.c);
        if (!v || !has_kind(*v, in.i)) return wrong_value(fault);
        if constexpr (kObjects > 0) o[op++] = *v;
        break;
      }

      case Op::FieldI:
      case Op::FieldN:
      case Op::FieldB:
      case Op::FieldO:
      case Op::IndexI:
      case Op::IndexN:
      case Op::IndexB:
      case Op::IndexO:
        if constexpr (kObjects > 0) {
          const Value* v;
          Op kind;
          if (in.op >= static_cast<uint16_t>(Op::IndexI)) {
            int64_t index = s[--sp].i;
            const ValueList& items = o[op - 1].as_list();
            if (index < 0 || static_cast<uint64_t>(index) >= items.size()) {
              return out_of_range(fault, index, items.size());
            }
            v = &items[static_cast<size_t>(index)];
            kind = static_cast<Op>(in.op - static_cast<uint16_t>(Op::IndexI) +
                                   static_cast<uint16_t>(Op::FieldI));
          } else {
            v = field(o[op - 1], in.a);
            if (!v) return wrong_value(fault);
            kind = static_cast<Op>(in.op);
          }
          if (kind == Op::FieldI) {
            if (!v->is_int()) return wrong_value(fault);
            s[sp++].i = v->as_int();
            --op;
          } else if (kind == Op::FieldN) {
            if (!v->is_numeric()) return wrong_value(fault);
            s[sp++].d = v->as_number();
            --op;
          } else if (kind == Op::FieldB) {
            if (!v->is_bool()) return wrong_value(fault);
            s[sp++].i = v->as_bool();
            --op;
          } else {
            if (!has_kind(*v, in.i)) return wrong_value(fault);
            Value element = *v;  // copy first: v points into the slot being replaced
            o[op - 1] = std::move(element);
          }
        }
        break;

      case Op::LenS:
        if constexpr (kObjects > 0) s[sp++].i = utf8_length(o[--op].as_string());
        break;
      case Op::LenL:
        if constexpr (kObjects > 0) s[sp++].i = static_cast<int64_t>(o[--op].as_list().size());
        break;

      case Op::I2N:
        s[sp - 1].d = static_cast<double>(s[sp - 1].i);
        break;
      case Op::N2I: {
        double d = s[sp - 1].d;
        if (!std::isfinite(d)) return not_finite(fault, "(int)");
        // The open upper bound is 2^63 exactly; the lower bound -2^63 is representable.
        if (d >= 9223372036854775808.0 || d < -9223372036854775808.0) {
          return int_overflow(fault, "(int)");
        }
        s[sp - 1].i = static_cast<int64_t>(d);  // truncates toward zero, like C#
        break;
      }

      case Op::S2I:
      case Op::S2N:
        if constexpr (kObjects > 0) {
          double d = 0;
          int64_t i = 0;
          const Value& text = o[--op];
          if (!parse_number(text.as_string(), static_cast<Op>(in.op) == Op::S2I, d, i))
            return not_a_number(fault, text);
          if (static_cast<Op>(in.op) == Op::S2I) {
            s[sp++].i = i;
          } else {
            s[sp++].d = d;
          }
        }
        break;

      case Op::AddI:
        --sp;
        if (__builtin_add_overflow(s[sp - 1].i, s[sp].i, &s[sp - 1].i)) {
          return int_overflow(fault, "+");
        }
        break;
      case Op::SubI:
        --sp;
        if (__builtin_sub_overflow(s[sp - 1].i, s[sp].i, &s[sp - 1].i)) {
          return int_overflow(fault, "-");
        }
        break;
      case Op::MulI:
        --sp;
        if (__builtin_mul_overflow(s[sp - 1].i, s[sp].i, &s[sp - 1].i)) {
          return int_overflow(fault, "*");
        }
        break;
      case Op::DivI: {
        int64_t b = s[--sp].i;
        int64_t a = s[sp - 1].i;
        if (b == 0) return div_zero(fault, true);
        if (a == std::numeric_limits<int64_t>::min() && b == -1) return int_overflow(fault, "/");
        s[sp - 1].i = a / b;  // truncates toward zero, like C#
        break;
      }
      case Op::ModI: {
        int64_t b = s[--sp].i;
        if (b == 0) return div_zero(fault, true);
        s[sp - 1].i = b == -1 ? 0 : s[sp - 1].i % b;  // INT64_MIN % -1 is UB in C++
        break;
      }
      case Op::NegI:
        if (s[sp - 1].i == std::numeric_limits<int64_t>::min()) return int_overflow(fault, "-");
        s[sp - 1].i = -s[sp - 1].i;
        break;

      case Op::AddN:
        --sp;
        if (!arith(s[sp - 1], s[sp - 1].d + s[sp].d, fault, "+")) return false;
        break;
      case Op::SubN:
        --sp;
        if (!arith(s[sp - 1], s[sp - 1].d - s[sp].d, fault, "-")) return false;
        break;
      case Op::MulN:
        --sp;
        if (!arith(s[sp - 1], s[sp - 1].d * s[sp].d, fault, "*")) return false;
        break;
      case Op::DivN:
        --sp;
        if (s[sp].d == 0) return div_zero(fault, false);
        if (!arith(s[sp - 1], s[sp - 1].d / s[sp].d, fault, "/")) return false;
        break;
      case Op::ModN:
        --sp;
        if (s[sp].d == 0) return div_zero(fault, false);
        if (!arith(s[sp - 1], std::fmod(s[sp - 1].d, s[sp].d), fault, "%")) return false;
        break;
      case Op::NegN:
        if (!arith(s[sp - 1], -s[sp - 1].d, fault, "-")) return false;
        break;

      case Op::AndI:
        --sp;
        s[sp - 1].i &= s[sp].i;
        break;
      case Op::OrI:
        --sp;
        s[sp - 1].i |= s[sp].i;
        break;
      case Op::XorI:
        --sp;
        s[sp - 1].i ^= s[sp].i;
        break;
      case Op::NotB:
        s[sp - 1].i = !s[sp - 1].i;
        break;

#define FORMICA_EXPR_COMPARE(name, member, cmp) \
  case Op::name: {                              \
    --sp;                                       \
    bool r = s[sp - 1].member cmp s[sp].member; \
    s[sp - 1].i = r;                            \
    break;                                      \
  }
        FORMICA_EXPR_COMPARE(EqI, i, ==)
        FORMICA_EXPR_COMPARE(NeI, i, !=)
        FORMICA_EXPR_COMPARE(LtI, i, <)
        FORMICA_EXPR_COMPARE(LeI, i, <=)
        FORMICA_EXPR_COMPARE(GtI, i, >)
        FORMICA_EXPR_COMPARE(GeI, i, >=)
        FORMICA_EXPR_COMPARE(EqN, d, ==)
        FORMICA_EXPR_COMPARE(NeN, d, !=)
        FORMICA_EXPR_COMPARE(LtN, d, <)
        FORMICA_EXPR_COMPARE(LeN, d, <=)
        FORMICA_EXPR_COMPARE(GtN, d, >)
        FORMICA_EXPR_COMPARE(GeN, d, >=)
#undef FORMICA_EXPR_COMPARE

      case Op::EqO:
      case Op::NeO:
        if constexpr (kObjects > 0) {
          op -= 2;
          bool equal = o[op] == o[op + 1];
          s[sp++].i = (in.op == static_cast<uint16_t>(Op::EqO)) == equal;
        }
        break;

      case Op::Jmp:
        pc = in.a - 1;
        break;
      case Op::Jf:
        if (s[--sp].i == 0) pc = in.a - 1;
        break;
      case Op::Jt:
        if (s[--sp].i != 0) pc = in.a - 1;
        break;

      case Op::Sqrt: {
        double x = s[sp - 1].d;
        if (x < 0) return domain(fault, "sqrt", x);
        if (!func(s[sp - 1], std::sqrt(x), fault, "sqrt", x)) return false;
        break;
      }
      case Op::Log: {
        double x = s[sp - 1].d;
        if (x <= 0) return domain(fault, "log", x);
        if (!func(s[sp - 1], std::log(x), fault, "log", x)) return false;
        break;
      }
      case Op::Asin:
      case Op::Acos: {
        double x = s[sp - 1].d;
        const char* name = in.op == static_cast<uint16_t>(Op::Asin) ? "asin" : "acos";
        if (!(x >= -1 && x <= 1)) return domain(fault, name, x);
        double r = in.op == static_cast<uint16_t>(Op::Asin) ? std::asin(x) : std::acos(x);
        if (!func(s[sp - 1], r, fault, name, x)) return false;
        break;
      }
#define FORMICA_EXPR_FUNC1(name, text, expr)                    \
  case Op::name: {                                              \
    double x = s[sp - 1].d;                                     \
    if (!func(s[sp - 1], (expr), fault, text, x)) return false; \
    break;                                                      \
  }
        FORMICA_EXPR_FUNC1(Sin, "sin", std::sin(x))
        FORMICA_EXPR_FUNC1(Cos, "cos", std::cos(x))
        FORMICA_EXPR_FUNC1(Tan, "tan", std::tan(x))
        FORMICA_EXPR_FUNC1(Atan, "atan", std::atan(x))
        FORMICA_EXPR_FUNC1(Exp, "exp", std::exp(x))
        FORMICA_EXPR_FUNC1(Floor, "floor", std::floor(x))
        FORMICA_EXPR_FUNC1(Ceil, "ceil", std::ceil(x))
        FORMICA_EXPR_FUNC1(Round, "round", std::round(x))
        FORMICA_EXPR_FUNC1(Deg, "deg", x * (180 / std::numbers::pi))
        FORMICA_EXPR_FUNC1(Rad, "rad", x * (std::numbers::pi / 180))
        FORMICA_EXPR_FUNC1(WrapAngle, "wrap_angle", wrap_angle(x))
        FORMICA_EXPR_FUNC1(AbsN, "abs", std::fabs(x))
        FORMICA_EXPR_FUNC1(SignN, "sign", x > 0 ? 1.0 : x < 0 ? -1.0 : x == 0 ? 0.0 : x)
#undef FORMICA_EXPR_FUNC1
#define FORMICA_EXPR_FUNC2(name, text, expr)                    \
  case Op::name: {                                              \
    --sp;                                                       \
    double x = s[sp - 1].d, y = s[sp].d;                        \
    if (!func(s[sp - 1], (expr), fault, text, x)) return false; \
    break;                                                      \
  }
        FORMICA_EXPR_FUNC2(Pow, "pow", std::pow(x, y))
        FORMICA_EXPR_FUNC2(Atan2, "atan2", std::atan2(x, y))
        FORMICA_EXPR_FUNC2(Hypot, "hypot", std::hypot(x, y))
        // x + y: NaN in, NaN out (and a fault), where a bare comparison would drop it.
        FORMICA_EXPR_FUNC2(MinN, "min", x != x || y != y ? x + y : x < y ? x : y)
        FORMICA_EXPR_FUNC2(MaxN, "max", x != x || y != y ? x + y : x > y ? x : y)
#undef FORMICA_EXPR_FUNC2
      case Op::ClampN: {
        sp -= 2;
        double x = s[sp - 1].d, lo = s[sp].d, hi = s[sp + 1].d;
        if (lo > hi) return clamp_order(fault, lo, hi);
        if (!func(s[sp - 1], x < lo ? lo : x > hi ? hi : x, fault, "clamp", x)) return false;
        break;
      }

      case Op::AbsI:
        if (s[sp - 1].i == std::numeric_limits<int64_t>::min()) return int_overflow(fault, "abs");
        if (s[sp - 1].i < 0) s[sp - 1].i = -s[sp - 1].i;
        break;
      case Op::MinI:
        --sp;
        s[sp - 1].i = std::min(s[sp - 1].i, s[sp].i);
        break;
      case Op::MaxI:
        --sp;
        s[sp - 1].i = std::max(s[sp - 1].i, s[sp].i);
        break;
      case Op::ClampI: {
        sp -= 2;
        int64_t x = s[sp - 1].i, lo = s[sp].i, hi = s[sp + 1].i;
        if (lo > hi) {
          return clamp_order(fault, static_cast<double>(lo), static_cast<double>(hi));
        }
        s[sp - 1].i = x < lo ? lo : x > hi ? hi : x;
        break;
      }
      case Op::SignI:
        s[sp - 1].i = (s[sp - 1].i > 0) - (s[sp - 1].i < 0);
        break;

      case Op::StrI:
        if constexpr (kObjects > 0) o[op++] = Value(std::to_string(s[--sp].i));
        break;
      case Op::StrN:
        if constexpr (kObjects > 0) o[op++] = Value(Value(s[--sp].d).str());
        break;
      case Op::StrB:
        if constexpr (kObjects > 0) o[op++] = Value(s[--sp].i ? "true" : "false");
        break;
      case Op::StrO:
        // Strings join without quotes; anything else as Value::str() writes it.
        if constexpr (kObjects > 0) {
          if (!o[op - 1].is_string()) o[op - 1] = Value(o[op - 1].str());
        }
        break;
      case Op::Concat:
        if constexpr (kObjects > 0) {
          --op;
          o[op - 1] = Value(o[op - 1].as_string() + o[op].as_string());
        }
        break;

      case Op::BoxI:
        if constexpr (kObjects > 0) o[op++] = Value(s[--sp].i);
        break;
      case Op::BoxN:
        if constexpr (kObjects > 0) o[op++] = Value(s[--sp].d);
        break;
      case Op::BoxB:
        if constexpr (kObjects > 0) o[op++] = Value(s[--sp].i != 0);
        break;
      case Op::MakeRecord:
        if constexpr (kObjects > 0) {
          std::vector<Value> fields(static_cast<size_t>(in.b));
          for (int k = in.b - 1; k >= 0; --k) fields[static_cast<size_t>(k)] = std::move(o[--op]);
          o[op++] = Value::record(types_[static_cast<size_t>(in.a)], std::move(fields));
        }
        break;

      case Op::MakeList:
      case Op::Widen:
      case Op::Expect:
      case Op::ListAppend:
      case Op::ListInsert:
      case Op::ListRemoveAt:
      case Op::ListConcat:
      case Op::ListReverse:
      case Op::ListSort:
      case Op::ListClear:
        if constexpr (kObjects > 0) {
          if (!list_op(in, types_, s, sp, o.data(), op, fault)) return false;
        }
        break;
    }
  }

  switch (type_.kind()) {
    case Kind::Bool:
      out = Value(s[0].i != 0);
      break;
    case Kind::Int:
      out = Value(s[0].i);
      break;
    case Kind::Number:
      out.set_number(s[0].d);  // in place: no temporary Value
      break;
    default:
      if constexpr (kObjects > 0) {
        out = std::move(o[0]);
      } else {
        out = Value();  // only an empty, default-constructed program gets here
      }
      break;
  }
  return true;
}

std::string Program::dump() const {
  static const char* const kNames[] = {
#define FORMICA_EXPR_NAME(name) #name,
      FORMICA_EXPR_OPS(FORMICA_EXPR_NAME)
#undef FORMICA_EXPR_NAME
  };
  std::string s;
  for (size_t pc = 0; pc < code_.size(); ++pc) {
    const Instr& in = code_[pc];
    s += std::to_string(pc) + ": " + kNames[in.op];
    switch (static_cast<Op>(in.op)) {
      case Op::PushI:
        s += " " + std::to_string(in.i);
        break;
      case Op::PushN:
        s += " " + show(in.d);
        break;
      case Op::PushO:
        s += " " + constants_[in.a].str();
        break;
      case Op::LoadI:
      case Op::LoadN:
      case Op::LoadB:
      case Op::LoadO:
        s += in.c < 0 ? " value" : " state[" + std::to_string(in.c) + "]";
        for (int k = 0; k < in.b; ++k) s += "." + std::to_string(paths_[in.a + k]);
        break;
      case Op::MakeRecord:
        s += " " + types_[static_cast<size_t>(in.a)].str();
        break;
      case Op::FieldI:
      case Op::FieldN:
      case Op::FieldB:
      case Op::FieldO:
      case Op::Jmp:
      case Op::Jf:
      case Op::Jt:
        s += " " + std::to_string(in.a);
        break;
      default:
        break;
    }
    s += "\n";
  }
  return s;
}

}  // namespace formica::expr
