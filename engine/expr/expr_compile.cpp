// Compiling a parsed expression: the type checker resolves every name and type (reporting
// all errors it finds), and the code generator flattens the tree into typed bytecode.
#include <algorithm>
#include <cstdint>
#include <utility>

#include "engine/expr/expr.h"
#include "engine/expr/expr_internal.h"

namespace formica::expr {
namespace detail {
namespace {

// ---------------------------------------------------------------------------------------
// Functions

enum class Fn : uint8_t {
  Number1,   // number -> number
  Number2,   // number, number -> number
  Keep1,     // abs, sign: int stays int
  KeepMany,  // min, max: two or more; int if all are int
  Clamp,     // clamp(x, lo, hi): int if all are int
};

struct Function {
  std::string_view name;
  Fn kind;
  Op number_op;
  Op int_op;
  std::string_view signature;
};

const std::vector<Function>& functions() {
  static const std::vector<Function> table = {
      {"sqrt", Fn::Number1, Op::Sqrt, Op::Sqrt, "sqrt(x)"},
      {"pow", Fn::Number2, Op::Pow, Op::Pow, "pow(x, y)"},
      {"abs", Fn::Keep1, Op::AbsN, Op::AbsI, "abs(x)"},
      {"sin", Fn::Number1, Op::Sin, Op::Sin, "sin(radians)"},
      {"cos", Fn::Number1, Op::Cos, Op::Cos, "cos(radians)"},
      {"tan", Fn::Number1, Op::Tan, Op::Tan, "tan(radians)"},
      {"asin", Fn::Number1, Op::Asin, Op::Asin, "asin(x)"},
      {"acos", Fn::Number1, Op::Acos, Op::Acos, "acos(x)"},
      {"atan", Fn::Number1, Op::Atan, Op::Atan, "atan(x)"},
      {"atan2", Fn::Number2, Op::Atan2, Op::Atan2, "atan2(y, x)"},
      {"hypot", Fn::Number2, Op::Hypot, Op::Hypot, "hypot(x, y)"},
      {"exp", Fn::Number1, Op::Exp, Op::Exp, "exp(x)"},
      {"log", Fn::Number1, Op::Log, Op::Log, "log(x)"},
      {"min", Fn::KeepMany, Op::MinN, Op::MinI, "min(a, b, ...)"},
      {"max", Fn::KeepMany, Op::MaxN, Op::MaxI, "max(a, b, ...)"},
      {"clamp", Fn::Clamp, Op::ClampN, Op::ClampI, "clamp(x, lo, hi)"},
      {"floor", Fn::Number1, Op::Floor, Op::Floor, "floor(x)"},
      {"ceil", Fn::Number1, Op::Ceil, Op::Ceil, "ceil(x)"},
      // Half away from zero (std::round), not C#'s default banker's rounding: it is what
      // people expect from round(2.5) and what every C library agrees on.
      {"round", Fn::Number1, Op::Round, Op::Round, "round(x)"},
      {"sign", Fn::Keep1, Op::SignN, Op::SignI, "sign(x)"},
      {"deg", Fn::Number1, Op::Deg, Op::Deg, "deg(radians)"},
      {"rad", Fn::Number1, Op::Rad, Op::Rad, "rad(degrees)"},
      {"wrap_angle", Fn::Number1, Op::WrapAngle, Op::WrapAngle, "wrap_angle(radians)"},
  };
  return table;
}

const Function* find_function(std::string_view name) {
  for (const auto& f : functions()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// Functions of lists: each returns a new list and leaves its arguments as they were.
enum class ListFn : uint8_t { Append, Insert, RemoveAt, Concat, Reverse, Sort, Clear };

struct ListFunction {
  std::string_view name;
  ListFn fn;
  int args;
  Op op;
  std::string_view signature;
};

const std::vector<ListFunction>& list_functions() {
  static const std::vector<ListFunction> table = {
      {"append", ListFn::Append, 2, Op::ListAppend, "append(list, item)"},
      {"insert", ListFn::Insert, 3, Op::ListInsert, "insert(list, index, item)"},
      {"remove_at", ListFn::RemoveAt, 2, Op::ListRemoveAt, "remove_at(list, index)"},
      {"concat", ListFn::Concat, 2, Op::ListConcat, "concat(list, list)"},
      {"reverse", ListFn::Reverse, 1, Op::ListReverse, "reverse(list)"},
      {"sort", ListFn::Sort, 1, Op::ListSort, "sort(list)"},
      {"clear", ListFn::Clear, 1, Op::ListClear, "clear(list)"},
  };
  return table;
}

const ListFunction* find_list_function(std::string_view name) {
  for (const auto& f : list_functions()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// "sqrt(x)" for any function's name, "" for a name that is none.
std::string_view signature_of(std::string_view name) {
  if (const Function* f = find_function(name)) return f->signature;
  if (const ListFunction* f = find_list_function(name)) return f->signature;
  return {};
}

std::vector<std::string> function_names() {
  std::vector<std::string> names;
  for (const auto& f : functions()) names.emplace_back(f.name);
  for (const auto& f : list_functions()) names.emplace_back(f.name);
  return names;
}

// ---------------------------------------------------------------------------------------
// Type checker

bool is_scalar(const Type& t) {
  return t.kind() == Kind::Bool || t.kind() == Kind::Int || t.kind() == Kind::Number;
}

class Checker {
 public:
  Checker(std::vector<Node>& nodes, std::string_view text, const Scope& scope, Reporter& rep)
      : n_(nodes), text_(text), scope_(scope), rep_(rep) {}

  void check(int i) {
    Node& n = n_[i];
    switch (n.kind) {
      case NodeKind::Int:
        n.type = Type::integer();
        set_const(n, Value(n.int_value));
        break;
      case NodeKind::Number:
        n.type = Type::number();
        set_const(n, Value(n.number));
        break;
      case NodeKind::Bool:
        n.type = Type::boolean();
        set_const(n, Value(n.int_value != 0));
        break;
      case NodeKind::String:
        n.type = Type::string();
        set_const(n, Value(n.text));
        break;
      case NodeKind::Record:
        record(i);
        break;
      case NodeKind::List:
        list(i);
        break;
      case NodeKind::Null:
        bad(i, "E052", "Formica has no null",
            "VPL used null to leave a request field unset; omit the field instead");
        break;
      case NodeKind::Name:
        name(i);
        break;
      case NodeKind::Member:
        member(i);
        break;
      case NodeKind::Index:
        index(i);
        break;
      case NodeKind::Call:
        call(i);
        break;
      case NodeKind::Unary:
        unary(i);
        break;
      case NodeKind::Cast:
        cast(i);
        break;
      case NodeKind::Binary:
        binary(i);
        break;
      case NodeKind::Ternary:
        ternary(i);
        break;
    }
  }

  std::vector<int> state_reads;

  /// Checks only the `param.X` names of a tree that is not typed (check_syntax).
  void check_param_names() {
    for (size_t i = 0; i < n_.size(); ++i) {
      if (is_param_member(static_cast<int>(i))) param(static_cast<int>(i));
    }
  }

 private:
  static void set_const(Node& n, Value v) {
    n.is_const = true;
    n.constant = std::move(v);
  }
  bool is_param_member(int i) const {
    const Node& n = n_[i];
    return n.kind == NodeKind::Member && n_[n.a].kind == NodeKind::Name && n_[n.a].text == "param";
  }

  std::vector<std::string> param_names() const {
    std::vector<std::string> names;
    for (const auto& p : scope_.params) names.push_back(p.name);
    return names;
  }

  // `param.X`: the value of this use of the diagram, a constant from here on.
  void param(int i) {
    Node& n = n_[i];
    for (const auto& p : scope_.params) {
      if (p.name != n.text) continue;
      if (p.value.is_nothing()) {  // an invalid declaration, reported where it is written
        n.bad = true;
        return;
      }
      n.type = p.type;
      set_const(n, p.value);
      return;
    }
    bad(i, "E051", "unknown parameter 'param." + n.text + "'",
        scope_.params.empty() ? std::string("the diagram declares no parameters")
                              : did_you_mean(n.text, param_names(), "a declared parameter"));
  }

  void record(int i) {
    for (int arg : n_[i].args) check(arg);
    Node& n = n_[i];
    std::vector<std::pair<std::string, Type>> fields;
    for (size_t k = 0; k < n.args.size(); ++k) {
      const Node& a = n_[n.args[k]];
      if (a.bad) n.bad = true;
      fields.emplace_back(n.names[k], a.type);
    }
    if (!n.bad) n.type = Type::record("", fields);
  }

  // May an item of type `from` go into a list of `element`s? An `any` item is checked when
  // it arrives (value.type).
  static bool fits(const Type& from, const Type& element) {
    return element.is_any() || from.is_any() || assignable(from, element);
  }

  // The item type two lists or items share: `any` if either is, int and number meet.
  static std::optional<Type> meet(const Type& a, const Type& b) {
    if (a.is_any() || b.is_any()) return Type::any();
    auto common = common_type(a, b);
    if (common && a.kind() == b.kind()) return common;
    if (common && a.is_numeric() && b.is_numeric()) return common;
    return std::nullopt;
  }

  // `[a, b]` takes its items' type; `list<T>(a, b)` is of T, and may be empty.
  void list(int i) {
    for (int arg : n_[i].args) check(arg);
    Node& n = n_[i];
    std::optional<Type> element;
    if (!n.text.empty()) element = Type::parse(n.text);  // the parser checked it is a type
    bool typed = element.has_value();
    for (int arg : n.args) {
      const Node& a = n_[arg];
      if (a.bad) {
        n.bad = true;
        continue;
      }
      if (!element) {
        element = a.type;
      } else if (typed ? !fits(a.type, *element) : !meet(*element, a.type)) {
        rep_.error("E052", a.start,
                   typed ? "an item of type " + show(a.type) + " cannot go into a list<" +
                               show(*element) + ">"
                         : "the items of a list must have one type, not " + show(*element) +
                               " and " + show(a.type));
        n.bad = true;
      } else if (!typed) {
        element = meet(*element, a.type);
      }
    }
    if (n.bad) return;
    if (!element) {
      bad(i, "E052", "an empty list has no item type",
          "write list<number>(), list<int>(), list<string>(), ...");
      return;
    }
    n.type = Type::list(*element);
    if (n.args.empty()) set_const(n, Value::list({}));
  }

  void list_call(int i, const ListFunction& f) {
    Node& n = n_[i];
    const std::string& name = n_[n.a].text;
    int count = static_cast<int>(n.args.size());
    if (count != f.args) {
      bad(i, "E054",
          name + " takes " +
              (f.args == 1 ? std::string("1 argument") : std::to_string(f.args) + " arguments") +
              ", not " + std::to_string(count),
          "write " + std::string(f.signature));
      return;
    }
    for (int arg : n.args) n.bad = n.bad || n_[arg].bad;
    if (n.bad) return;
    const Node& l = n_[n.args[0]];
    auto wrong = [&](const Node& at, std::string message, std::string hint = {}) {
      rep_.error("E052", at.start, std::move(message), std::move(hint));
      n.bad = true;
    };
    if (l.type.kind() != Kind::List) {
      return wrong(l, name + " needs a list, not " + show(l.type),
                   l.type.is_any() ? "connect an input whose type is known" : "");
    }
    Type element = l.type.element();
    if (f.fn == ListFn::Insert || f.fn == ListFn::RemoveAt) {
      const Node& index = n_[n.args[1]];
      if (index.type.kind() != Kind::Int) {
        return wrong(index, "the index of " + name + " must be an int, not " + show(index.type),
                     index.type.kind() == Kind::Number ? "convert it with (int)" : "");
      }
    }
    if (f.fn == ListFn::Append || f.fn == ListFn::Insert) {
      const Node& item = n_[n.args.back()];
      if (!fits(item.type, element)) {
        return wrong(item, name + ": an item of type " + show(item.type) + " cannot go into a " +
                               show(l.type));
      }
    }
    if (f.fn == ListFn::Concat) {
      const Node& r = n_[n.args[1]];
      auto common = r.type.kind() == Kind::List ? meet(element, r.type.element()) : std::nullopt;
      if (!common) {
        return wrong(r, "concat needs two lists of one item type, not " + show(l.type) + " and " +
                            show(r.type));
      }
      element = *common;
    }
    if (f.fn == ListFn::Sort && !is_scalar(element) && element.kind() != Kind::String) {
      return wrong(
          l, "sort orders numbers, ints, bools and strings, not the items of a " + show(l.type));
    }
    n.type = Type::list(element);
  }

  void bad(int i, std::string_view code, std::string message, std::string hint = {}) {
    rep_.error(code, n_[i].pos, std::move(message), std::move(hint));
    n_[i].bad = true;
  }
  std::string spell(const Node& n) const { return std::string(text_.substr(n.pos, n.len)); }
  static std::string show(const Type& t) { return t.short_str(); }

  void read_state(int index) {
    if (std::find(state_reads.begin(), state_reads.end(), index) == state_reads.end()) {
      state_reads.push_back(index);
    }
  }

  void name(int i) {
    Node& n = n_[i];
    const Type& vt = scope_.value_type;
    if (n.text == "value") {
      n.type = vt;
      n.root = -1;
      return;
    }
    if (n.text == "state") {
      bad(i, "E051", "'state' is not a value by itself",
          "read one variable: state.X" + variables_hint());
      return;
    }
    if (n.text == "param") {
      std::vector<std::string> names = param_names();
      std::string list;
      for (size_t k = 0; k < names.size() && k < 20; ++k) list += (k ? ", " : "") + names[k];
      bad(i, "E051", "'param' is not a value by itself",
          "read one parameter: param.X" + (names.empty()
                                               ? std::string("; the diagram declares no parameters")
                                               : "; parameters: " + list));
      return;
    }
    int field = vt.field_index(n.text);
    if (field >= 0) {
      n.type = *vt.fields()[field].type;
      n.root = -1;
      n.path = {field};
      return;
    }
    if (!signature_of(n.text).empty()) {
      bad(i, "E051", "'" + n.text + "' is a function, not a value",
          "call it: " + std::string(signature_of(n.text)));
      return;
    }
    // Suggest the closest visible name; a variable's bare name means state.X.
    std::vector<std::string> visible = {"value"};
    for (const auto& f : vt.fields()) visible.push_back(f.name);
    std::vector<std::string> variables;
    for (const auto& [var, type] : scope_.state) variables.push_back(var);
    std::string hint;
    std::string best = closest_name(n.text, visible);
    if (best.empty()) best = closest_name(n.text, {"true", "false"});
    if (!best.empty()) {
      hint = "did you mean '" + best + "'?";
    } else if (std::string var = closest_name(n.text, variables); !var.empty()) {
      hint = "did you mean 'state." + var + "'?";
    } else if (std::string p = closest_name(n.text, param_names()); !p.empty()) {
      hint = "did you mean 'param." + p + "'?";
    } else {
      for (const auto& var : variables) visible.push_back("state." + var);
      for (const auto& p : scope_.params) visible.push_back("param." + p.name);
      hint = did_you_mean(n.text, visible, "one of");
      // A field of the message is visible by name only when the message's type is known:
      // an untyped one (an imported VPL service with no Formica equivalent) hides them all.
      if (vt.is_any()) {
        hint = "if '" + n.text +
               "' is a field of the incoming message, it cannot be read: the message has no "
               "known type (any); connect an input whose type is known; " +
               hint;
      }
    }
    bad(i, "E051", "unknown name '" + n.text + "'", hint);
  }

  std::string variables_hint() const {
    if (scope_.state.empty()) return "; the diagram declares no variables";
    std::string s = "; variables: ";
    for (size_t k = 0; k < scope_.state.size(); ++k) {
      s += (k ? ", " : "") + scope_.state[k].first;
    }
    return s;
  }

  void member(int i) {
    int obj = n_[i].a;
    if (is_param_member(i)) return param(i);
    if (n_[obj].kind == NodeKind::Name && n_[obj].text == "state") {
      Node& n = n_[i];
      for (size_t k = 0; k < scope_.state.size(); ++k) {
        if (scope_.state[k].first == n.text) {
          n.type = scope_.state[k].second;
          n.root = static_cast<int>(k);
          read_state(n.root);
          return;
        }
      }
      std::vector<std::string> variables;
      for (const auto& [var, type] : scope_.state) variables.push_back(var);
      bad(i, "E051", "unknown variable 'state." + n.text + "'",
          variables.empty() ? "the diagram declares no variables"
                            : did_you_mean(n.text, variables, "one of"));
      return;
    }
    check(obj);
    Node& n = n_[i];
    const Node& o = n_[obj];
    if (o.bad) {
      n.bad = true;
      return;
    }
    const Type& t = o.type;
    switch (t.kind()) {
      case Kind::Record: {
        int field = t.field_index(n.text);
        if (field < 0) {
          std::vector<std::string> names;
          std::string list;
          for (const auto& f : t.fields()) {
            list += (names.empty() ? "" : ", ") + f.name;
            names.push_back(f.name);
          }
          std::string best = closest_name(n.text, names);
          bad(i, "E055", show(t) + " has no field '" + n.text + "' (its fields: " + list + ")",
              best.empty() ? std::string() : "did you mean '" + best + "'?");
          return;
        }
        n.type = *t.fields()[field].type;
        if (o.root >= -1) {
          n.root = o.root;
          n.path = o.path;
          n.path.push_back(field);
        }
        return;
      }
      case Kind::List:
      case Kind::String: {
        std::vector<std::string> names = {"Length"};
        if (t.kind() == Kind::List) names.push_back("Count");
        if (std::find(names.begin(), names.end(), n.text) == names.end()) {
          bad(i, "E055", show(t) + " has no member '" + n.text + "'",
              did_you_mean(n.text, names, "one of"));
          return;
        }
        n.type = Type::integer();
        return;
      }
      case Kind::Any:
        bad(i, "E052", "cannot read '." + n.text + "' of a value of unknown type (any)",
            "connect an input whose type is known");
        return;
      default:
        bad(i, "E052", "cannot read '." + n.text + "' of a value of type " + show(t),
            "only records have fields");
        return;
    }
  }

  void index(int i) {
    int obj = n_[i].a, idx = n_[i].b;
    check(obj);
    check(idx);
    Node& n = n_[i];
    if (n_[obj].bad || n_[idx].bad) {
      n.bad = true;
      return;
    }
    const Type& t = n_[obj].type;
    if (t.kind() != Kind::List) {
      bad(i, "E052", "cannot index a value of type " + show(t), "only lists can be indexed");
      return;
    }
    if (n_[idx].type.kind() != Kind::Int) {
      bad(i, "E052", "a list index must be an int, not " + show(n_[idx].type),
          n_[idx].type.kind() == Kind::Number ? "convert it with (int)" : "");
      return;
    }
    n.type = t.element();
  }

  void call(int i) {
    for (int arg : n_[i].args) check(arg);
    Node& n = n_[i];
    const Node& callee = n_[n.a];
    if (callee.kind != NodeKind::Name) {
      bad(i, "E053",
          "only functions can be called, not '" +
              std::string(text_.substr(callee.start, callee.pos + callee.len - callee.start)) + "'",
          "functions: sqrt, pow, abs, min, max, ... (no methods)");
      return;
    }
    if (const ListFunction* lf = find_list_function(callee.text)) return list_call(i, *lf);
    const Function* f = find_function(callee.text);
    if (!f) {
      bad(i, "E053", "unknown function '" + callee.text + "'",
          did_you_mean(callee.text, function_names(), "one of"));
      return;
    }
    int count = static_cast<int>(n.args.size());
    bool arity_ok = f->kind == Fn::Number1 || f->kind == Fn::Keep1 ? count == 1
                    : f->kind == Fn::Number2                       ? count == 2
                    : f->kind == Fn::Clamp                         ? count == 3
                                                                   : count >= 2;
    if (!arity_ok) {
      std::string expected = f->kind == Fn::KeepMany  ? "at least 2 arguments"
                             : f->kind == Fn::Number2 ? "2 arguments"
                             : f->kind == Fn::Clamp   ? "3 arguments"
                                                      : "1 argument";
      bad(i, "E054", callee.text + " takes " + expected + ", not " + std::to_string(count),
          "write " + std::string(f->signature));
      return;
    }
    bool all_int = true;
    for (int arg : n.args) {
      const Node& a = n_[arg];
      if (a.bad) {
        n.bad = true;
        continue;
      }
      if (!a.type.is_numeric()) {
        rep_.error("E052", a.start,
                   callee.text + " needs numbers, but an argument is " + show(a.type));
        n.bad = true;
      }
      all_int = all_int && a.type.kind() == Kind::Int;
    }
    if (n.bad) return;
    bool keeps_int = f->kind == Fn::Keep1 || f->kind == Fn::KeepMany || f->kind == Fn::Clamp;
    n.type = keeps_int && all_int ? Type::integer() : Type::number();
  }

  void unary(int i) {
    check(n_[i].a);
    Node& n = n_[i];
    const Node& o = n_[n.a];
    if (o.bad) {
      n.bad = true;
      return;
    }
    if (n.op == Tok::Not) {
      if (o.type.kind() != Kind::Bool) {
        bad(i, "E052", "operator '" + spell(n) + "' needs a bool, not " + show(o.type));
        return;
      }
      n.type = o.type;
      return;
    }
    if (!o.type.is_numeric()) {
      bad(i, "E052", "operator '" + spell(n) + "' needs a number, not " + show(o.type));
      return;
    }
    n.type = o.type;
  }

  void cast(int i) {
    check(n_[i].a);
    Node& n = n_[i];
    const Node& o = n_[n.a];
    if (o.bad) {
      n.bad = true;
      return;
    }
    // VPL read a string as a number with a cast ((int)TextData): the text is parsed when
    // the expression runs, and a text that is no number faults (value.parse).
    bool ok = n.cast == CastTo::Bool ? o.type.kind() == Kind::Bool
                                     : o.type.is_numeric() || o.type.kind() == Kind::String;
    if (!ok) {
      bad(i, "E052", "cannot convert " + show(o.type) + " to " + n.text,
          n.cast == CastTo::Bool ? "" : "casts convert between int and number, or read a string");
      return;
    }
    n.type = n.cast == CastTo::Int    ? Type::integer()
             : n.cast == CastTo::Bool ? Type::boolean()
                                      : Type::number();
  }

  void binary(int i) {
    check(n_[i].a);
    check(n_[i].b);
    Node& n = n_[i];
    const Node& l = n_[n.a];
    const Node& r = n_[n.b];
    if (l.bad || r.bad) {
      n.bad = true;
      return;
    }
    const Type& lt = l.type;
    const Type& rt = r.type;
    auto mismatch = [&](std::string hint = {}) {
      // An operand of no known type fits nothing: say that, not what the operator takes.
      if (lt.is_any() || rt.is_any()) {
        hint = std::string(lt.is_any() ? "the left" : "the right") +
               " operand has no known type (any): connect an input whose type is known";
      }
      bad(i, "E052",
          "operator '" + spell(n) + "' cannot be applied to " + show(lt) + " and " + show(rt),
          std::move(hint));
    };
    bool numeric = lt.is_numeric() && rt.is_numeric();
    Type arithmetic =
        lt.kind() == Kind::Int && rt.kind() == Kind::Int ? Type::integer() : Type::number();
    switch (n.op) {
      case Tok::Plus:
        if (lt.kind() == Kind::String || rt.kind() == Kind::String) {
          n.type = Type::string();
          return;
        }
        [[fallthrough]];
      case Tok::Minus:
      case Tok::Star:
      case Tok::Slash:
      case Tok::Percent:
        if (!numeric) return mismatch(n.op == Tok::Plus ? "'+' adds numbers or joins strings" : "");
        n.type = arithmetic;
        return;
      case Tok::Lt:
      case Tok::Le:
      case Tok::Gt:
      case Tok::Ge:
        if (!numeric) return mismatch("only numbers are ordered");
        n.type = Type::boolean();
        return;
      case Tok::Eq:
      case Tok::Ne:
        if (numeric || lt.is_any() || rt.is_any() ||
            (lt.kind() == rt.kind() && common_type(lt, rt))) {
          n.type = Type::boolean();
          return;
        }
        return mismatch("both sides must have the same type");
      case Tok::AndAnd:
      case Tok::OrOr:
        if (lt.kind() != Kind::Bool || rt.kind() != Kind::Bool) return mismatch("it needs bools");
        n.type = Type::boolean();
        return;
      case Tok::And:
      case Tok::Or:
      case Tok::Xor:
        if (lt.kind() == Kind::Bool && rt.kind() == Kind::Bool) {
          n.type = Type::boolean();
        } else if (lt.kind() == Kind::Int && rt.kind() == Kind::Int) {
          n.type = Type::integer();
        } else {
          return mismatch("it needs two bools or two ints");
        }
        return;
      default:
        return mismatch();
    }
  }

  void ternary(int i) {
    check(n_[i].a);
    check(n_[i].b);
    check(n_[i].c);
    Node& n = n_[i];
    const Node& cond = n_[n.a];
    const Node& yes = n_[n.b];
    const Node& no = n_[n.c];
    if (!cond.bad && cond.type.kind() != Kind::Bool) {
      bad(i, "E052", "the condition of ?: must be a bool, not " + show(cond.type));
    }
    if (cond.bad || yes.bad || no.bad || n.bad) {
      n.bad = true;
      return;
    }
    if (yes.type.is_any() || no.type.is_any()) {
      n.type = Type::any();  // a pass-through: the kind is only known at run time
    } else if (yes.type == no.type) {
      n.type = yes.type;
    } else if (yes.type.is_numeric() && no.type.is_numeric()) {
      n.type = Type::number();
    } else if (auto common = common_type(yes.type, no.type);
               common && yes.type.kind() == no.type.kind()) {
      n.type = *common;
    } else {
      bad(i, "E052",
          "the branches of ?: have different types: " + show(yes.type) + " and " + show(no.type));
    }
  }

  std::vector<Node>& n_;
  std::string_view text_;
  const Scope& scope_;
  Reporter& rep_;
};

}  // namespace

// ---------------------------------------------------------------------------------------
// Code generation

struct Compiler {
  std::vector<Node>& n;
  Program prog;
  int scalars = 0, max_scalars = 0;
  int objects = 0, max_objects = 0;

  explicit Compiler(std::vector<Node>& nodes) : n(nodes) {}

  Program finish(const Type& type, std::vector<int> state_reads) {
    prog.type_ = type;
    prog.uses_objects_ = max_objects > 0;
    prog.max_objects_ = max_objects;
    prog.state_reads_ = std::move(state_reads);
    std::sort(prog.state_reads_.begin(), prog.state_reads_.end());
    return std::move(prog);
  }

  void scalar(int delta) {
    scalars += delta;
    max_scalars = std::max(max_scalars, scalars);
  }
  void object(int delta) {
    objects += delta;
    max_objects = std::max(max_objects, objects);
  }
  int here() const { return static_cast<int>(prog.code_.size()); }
  int emit(Op op, int32_t a = 0) {
    Instr in;
    in.op = static_cast<uint16_t>(op);
    in.a = a;
    prog.code_.push_back(in);
    return here() - 1;
  }

  // Kind-specific variants of an op family laid out I, N, B, O in the enum.
  static Op by_kind(Op first, const Type& t) {
    int k = t.kind() == Kind::Int      ? 0
            : t.kind() == Kind::Number ? 1
            : t.kind() == Kind::Bool   ? 2
                                       : 3;
    return static_cast<Op>(static_cast<int>(first) + k);
  }
  void push_result(const Type& t) { is_scalar(t) ? scalar(1) : object(1); }

  void emit_number(int i) {
    if (n[i].is_const && n[i].type.kind() == Kind::Int) {  // `a * 2`: convert it now
      prog.code_[emit(Op::PushN)].d = static_cast<double>(n[i].constant.as_int());
      scalar(1);
      return;
    }
    gen(i);
    if (n[i].type.kind() == Kind::Int) emit(Op::I2N);
  }
  void emit_as(int i, const Type& want) {
    const Type& t = n[i].type;
    if (want.kind() == Kind::Number && t.kind() == Kind::Int) return emit_number(i);
    gen(i);
    if (want.is_any() && is_scalar(t)) {
      box(t);
    }
  }
  void box(const Type& t) {
    emit(t.kind() == Kind::Int ? Op::BoxI : t.kind() == Kind::Number ? Op::BoxN : Op::BoxB);
    scalar(-1);
    object(1);
  }
  void emit_string(int i) {
    gen(i);
    const Type& t = n[i].type;
    switch (t.kind()) {
      case Kind::String:
        return;
      case Kind::Int:
        emit(Op::StrI);
        break;
      case Kind::Number:
        emit(Op::StrN);
        break;
      case Kind::Bool:
        emit(Op::StrB);
        break;
      default:
        emit(Op::StrO);
        return;
    }
    scalar(-1);
    object(1);
  }
  void emit_object(int i) {
    gen(i);
    if (is_scalar(n[i].type)) box(n[i].type);
  }

  void push_constant(const Value& v, const Type& t) {
    switch (t.kind()) {
      case Kind::Int:
        prog.code_[emit(Op::PushI)].i = v.as_int();
        scalar(1);
        return;
      case Kind::Bool:
        prog.code_[emit(Op::PushI)].i = v.as_bool();
        scalar(1);
        return;
      case Kind::Number:
        prog.code_[emit(Op::PushN)].d = v.as_number();
        scalar(1);
        return;
      default:
        emit(Op::PushO, static_cast<int32_t>(prog.constants_.size()));
        prog.constants_.push_back(v);
        object(1);
        return;
    }
  }

  void gen(int i) {
    const Node& nd = n[i];
    const Type& t = nd.type;
    if (nd.is_const) return push_constant(nd.constant, t);
    if (nd.root >= -1) {  // value, a bare field, state.X or a chain of fields of those
      int at = emit(by_kind(Op::LoadI, t), static_cast<int32_t>(prog.paths_.size()));
      prog.code_[at].b = static_cast<int32_t>(nd.path.size());
      prog.code_[at].c = nd.root;
      prog.code_[at].i = static_cast<int64_t>(t.kind());  // checked against the run-time value
      prog.paths_.insert(prog.paths_.end(), nd.path.begin(), nd.path.end());
      push_result(t);
      return;
    }
    switch (nd.kind) {
      case NodeKind::Record: {  // the fields as objects, then one record of them
        for (int arg : nd.args) emit_object(arg);
        int at = emit(Op::MakeRecord, static_cast<int32_t>(prog.types_.size()));
        prog.code_[at].b = static_cast<int32_t>(nd.args.size());
        prog.types_.push_back(t);
        object(1 - static_cast<int>(nd.args.size()));
        return;
      }
      case NodeKind::List: {  // the items as objects of the item type, then one list
        for (int arg : nd.args) emit_item(arg, t.element());
        prog.code_[emit(Op::MakeList)].b = static_cast<int32_t>(nd.args.size());
        object(1 - static_cast<int>(nd.args.size()));
        return;
      }
      case NodeKind::Member: {
        const Type& ot = n[nd.a].type;
        gen(nd.a);
        object(-1);
        if (ot.kind() == Kind::Record) {
          int at = emit(by_kind(Op::FieldI, t), ot.field_index(nd.text));
          prog.code_[at].i = static_cast<int64_t>(t.kind());
        } else {
          emit(ot.kind() == Kind::List ? Op::LenL : Op::LenS);
        }
        push_result(t);
        return;
      }
      case NodeKind::Index:
        gen(nd.a);
        gen(nd.b);
        prog.code_[emit(by_kind(Op::IndexI, t))].i = static_cast<int64_t>(t.kind());
        object(-1);
        scalar(-1);
        push_result(t);
        return;
      case NodeKind::Call:
        call(nd);
        return;
      case NodeKind::Unary:
        gen(nd.a);
        if (nd.op == Tok::Not) emit(Op::NotB);
        if (nd.op == Tok::Minus) emit(t.kind() == Kind::Int ? Op::NegI : Op::NegN);
        return;
      case NodeKind::Cast: {
        gen(nd.a);
        Kind from = n[nd.a].type.kind();
        if (nd.cast == CastTo::Int && from == Kind::Number) emit(Op::N2I);
        if (nd.cast == CastTo::Number && from == Kind::Int) emit(Op::I2N);
        if (from == Kind::String) {
          emit(nd.cast == CastTo::Int ? Op::S2I : Op::S2N);
          object(-1);
          scalar(1);
        }
        return;
      }
      case NodeKind::Binary:
        binary(nd);
        return;
      case NodeKind::Ternary: {
        gen(nd.a);
        int to_else = emit(Op::Jf);
        scalar(-1);
        int s = scalars, o = objects;
        emit_as(nd.b, t);
        int to_end = emit(Op::Jmp);
        scalars = s;
        objects = o;
        prog.code_[to_else].a = here();
        emit_as(nd.c, t);
        prog.code_[to_end].a = here();
        return;
      }
      default:
        return;  // literals are constants; Null and Name never get here: the checker
                 // rejects or resolves them
    }
  }

  // An object of type `to`: an int item of a list of numbers becomes a number, a record of
  // ints one of numbers, and an `any` is checked to be of the kind when it arrives.
  void emit_item(int i, const Type& to) {
    const Type& t = n[i].type;
    if (to.kind() == Kind::Number && t.kind() == Kind::Int) {
      emit_number(i);
      box(to);
      return;
    }
    emit_object(i);
    if (to.is_any() || t == to) return;
    if (t.is_any()) {
      prog.code_[emit(Op::Expect)].i = static_cast<int64_t>(to.kind());
    } else {
      emit(Op::Widen, static_cast<int32_t>(prog.types_.size()));
      prog.types_.push_back(to);
    }
  }

  void list_call(const Node& nd, const ListFunction& f) {
    const Type& element = nd.type.element();
    emit_item(nd.args[0], nd.type);
    if (f.fn == ListFn::Insert || f.fn == ListFn::RemoveAt) gen(nd.args[1]);
    if (f.fn == ListFn::Append || f.fn == ListFn::Insert) emit_item(nd.args.back(), element);
    if (f.fn == ListFn::Concat) emit_item(nd.args[1], nd.type);
    int at = emit(f.op);
    prog.code_[at].i = static_cast<int64_t>(element.kind());
    if (f.fn == ListFn::Insert || f.fn == ListFn::RemoveAt) scalar(-1);
    if (f.fn == ListFn::Append || f.fn == ListFn::Insert || f.fn == ListFn::Concat) object(-1);
  }

  void call(const Node& nd) {
    if (const ListFunction* lf = find_list_function(n[nd.a].text)) return list_call(nd, *lf);
    const Function& f = *find_function(n[nd.a].text);
    bool ints = nd.type.kind() == Kind::Int;
    Op op = ints ? f.int_op : f.number_op;
    auto arg = [&](int k) { ints ? gen(nd.args[k]) : emit_number(nd.args[k]); };
    arg(0);
    if (f.kind == Fn::KeepMany) {
      for (size_t k = 1; k < nd.args.size(); ++k) {  // min(a, b, c) = min(min(a, b), c)
        arg(static_cast<int>(k));
        emit(op);
        scalar(-1);
      }
      return;
    }
    for (size_t k = 1; k < nd.args.size(); ++k) arg(static_cast<int>(k));
    emit(op);
    scalar(-static_cast<int>(nd.args.size()) + 1);
  }

  void binary(const Node& nd) {
    const Type& lt = n[nd.a].type;
    const Type& rt = n[nd.b].type;
    const Type& t = nd.type;
    if (nd.op == Tok::AndAnd || nd.op == Tok::OrOr) {
      // Short-circuit, so that `d != 0 && x / d > 1` cannot fault.
      gen(nd.a);
      int jump = emit(nd.op == Tok::AndAnd ? Op::Jf : Op::Jt);
      scalar(-1);
      gen(nd.b);
      int to_end = emit(Op::Jmp);
      prog.code_[jump].a = here();
      prog.code_[emit(Op::PushI)].i = nd.op == Tok::OrOr;
      prog.code_[to_end].a = here();
      return;
    }
    if (t.kind() == Kind::String) {
      emit_string(nd.a);
      emit_string(nd.b);
      emit(Op::Concat);
      object(-1);
      return;
    }
    bool ints = lt.kind() != Kind::Number && rt.kind() != Kind::Number;  // int or bool
    bool numeric = lt.is_numeric() && rt.is_numeric();
    if ((nd.op == Tok::Eq || nd.op == Tok::Ne) && !numeric &&
        !(lt.kind() == Kind::Bool && rt.kind() == Kind::Bool)) {
      emit_object(nd.a);
      emit_object(nd.b);
      emit(nd.op == Tok::Eq ? Op::EqO : Op::NeO);
      object(-2);
      scalar(1);
      return;
    }
    if (ints) {
      gen(nd.a);
      gen(nd.b);
    } else {
      emit_number(nd.a);
      emit_number(nd.b);
    }
    Op op;
    switch (nd.op) {
      case Tok::Plus:
        op = ints ? Op::AddI : Op::AddN;
        break;
      case Tok::Minus:
        op = ints ? Op::SubI : Op::SubN;
        break;
      case Tok::Star:
        op = ints ? Op::MulI : Op::MulN;
        break;
      case Tok::Slash:
        op = ints ? Op::DivI : Op::DivN;
        break;
      case Tok::Percent:
        op = ints ? Op::ModI : Op::ModN;
        break;
      case Tok::And:
        op = Op::AndI;
        break;
      case Tok::Or:
        op = Op::OrI;
        break;
      case Tok::Xor:
        op = Op::XorI;
        break;
      case Tok::Eq:
        op = ints ? Op::EqI : Op::EqN;
        break;
      case Tok::Ne:
        op = ints ? Op::NeI : Op::NeN;
        break;
      case Tok::Lt:
        op = ints ? Op::LtI : Op::LtN;
        break;
      case Tok::Le:
        op = ints ? Op::LeI : Op::LeN;
        break;
      case Tok::Gt:
        op = ints ? Op::GtI : Op::GtN;
        break;
      default:
        op = ints ? Op::GeI : Op::GeN;
        break;
    }
    emit(op);
    scalar(-1);
  }
};

// Replaces every subtree whose operands are all constants (literals, parameters) by its
// value, computed now by the same bytecode that would compute it at run time, so a folded
// result is bit for bit the one the run would have made. A subtree that faults (1 / 0) is
// left for the run to report if it is ever reached: `param.d == 0 ? 0 : 1 / param.d` must
// still compile when d is 0.
void fold(std::vector<Node>& n, int i) {
  if (n[i].is_const || n[i].root >= -1) return;
  std::vector<int> operands = n[i].args;  // a call's `a` is the function's name
  for (int k : {n[i].kind == NodeKind::Call ? -1 : n[i].a, n[i].b, n[i].c}) {
    if (k >= 0) operands.push_back(k);
  }
  bool all_const = !operands.empty();
  for (int k : operands) {
    fold(n, k);
    all_const = all_const && n[k].is_const;
  }
  if (!all_const) return;
  Compiler compiler(n);
  compiler.gen(i);
  Program program = compiler.finish(n[i].type, {});
  Value out;
  Fault fault;
  if (program.eval(Value(), nullptr, out, fault)) {
    n[i].is_const = true;
    n[i].constant = std::move(out);
  }
}

}  // namespace detail

bool check_syntax(std::string_view text, Diagnostics& diags, const SourceLoc& loc,
                  const std::string& block, const Scope* params) {
  detail::Reporter rep(text, diags, loc, block);
  std::vector<detail::Node> nodes;
  if (detail::parse_text(text, rep, nodes) < 0) return false;
  if (params) detail::Checker(nodes, text, *params, rep).check_param_names();
  return rep.errors() == 0;
}

std::vector<std::string> params_read(std::string_view text) {
  Diagnostics ignored;
  const SourceLoc nowhere;
  const std::string no_block;
  detail::Reporter rep(text, ignored, nowhere, no_block);
  std::vector<detail::Node> nodes;
  std::vector<std::string> names;
  if (detail::parse_text(text, rep, nodes) < 0) return names;
  for (const auto& n : nodes) {
    if (n.kind == detail::NodeKind::Member && nodes[n.a].kind == detail::NodeKind::Name &&
        nodes[n.a].text == "param" &&
        std::find(names.begin(), names.end(), n.text) == names.end()) {
      names.push_back(n.text);
    }
  }
  return names;
}

std::optional<Program> compile(std::string_view text, const Scope& scope, Diagnostics& diags,
                               const SourceLoc& loc, const std::string& block) {
  detail::Reporter rep(text, diags, loc, block);
  std::vector<detail::Node> nodes;
  int root = detail::parse_text(text, rep, nodes);
  if (root < 0) return std::nullopt;
  detail::Checker checker(nodes, text, scope, rep);
  checker.check(root);
  if (rep.errors() > 0 || nodes[root].bad) return std::nullopt;
  detail::fold(nodes, root);

  detail::Compiler compiler(nodes);
  compiler.gen(root);
  if (compiler.max_scalars > kMaxStack || compiler.max_objects > detail::kMaxObjectStack) {
    rep.error("E056", 0,
              "expression needs more than " + std::to_string(kMaxStack) + " intermediate values",
              "split it over several blocks");
    return std::nullopt;
  }
  return compiler.finish(nodes[root].type, std::move(checker.state_reads));
}

const std::vector<std::string>& function_signatures() {
  static const std::vector<std::string> signatures = [] {
    std::vector<std::string> s;
    for (const auto& f : detail::functions()) s.emplace_back(f.signature);
    for (const auto& f : detail::list_functions()) s.emplace_back(f.signature);
    return s;
  }();
  return signatures;
}

}  // namespace formica::expr