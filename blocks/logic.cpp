// The logic family: comparisons, boolean operators, hysteresis, edges, latches, counters
// and selection.
//
// Trigger inputs (latch set/reset, counter increment/reset) take any message, except that a
// bool false is no trigger: a bool stream such as a threshold's output can drive them
// directly, and so can the pulses of logic.rising_edge.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "blocks/block_util.h"
#include "blocks/library.h"

namespace formica {
namespace {

using blocks::inputs_finite;

constexpr std::string_view kNonFinite = "logic.non_finite";

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}

bool triggered(const FireContext& c, In<Value> trigger) {
  if (!c.has(trigger)) return false;
  const Value& v = c[trigger];
  return !(v.is_bool() && !v.as_bool());
}

std::string str(double v) {
  return Value(v).str();
}

// Comparison ----------------------------------------------------------------------------

enum class CompareOp { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };

struct Compare {
  static constexpr In<double> a{0};
  static constexpr In<double> b{1};
  static constexpr Out<bool> out{0};
  static constexpr Param<std::string> op{0};
  static BlockInfo info() {
    return BlockInfo("logic.compare", "Compares two numbers: out = a op b")
        .category("logic")
        .input(a, "a", Type::number(), "left operand")
        .input(b, "b", Type::number(), "right operand")
        .output(out, "out", Type::boolean(), "a op b")
        .param(op, "op", Type::string(), "<", "", "one of <, <=, >, >=, ==, !=")
        .config<CompareOp>()
        .on_setup([](SetupContext& s) {
          static constexpr std::pair<std::string_view, CompareOp> kOps[] = {
              {"<", CompareOp::Less},    {"<=", CompareOp::LessEqual},
              {">", CompareOp::Greater}, {">=", CompareOp::GreaterEqual},
              {"==", CompareOp::Equal},  {"!=", CompareOp::NotEqual}};
          const std::string& given = s[op];
          for (const auto& [name, value] : kOps) {
            if (given == name) {
              s.set_config(value);
              return true;
            }
          }
          return blocks::param_error(s, op, "E032",
                                     "parameter 'op' is '" + given + "', no comparison",
                                     "op is one of <, <=, >, >=, ==, !=");
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          double x = c[a];
          double y = c[b];
          bool r = false;
          switch (c.config<CompareOp>()) {
            case CompareOp::Less:
              r = x < y;
              break;
            case CompareOp::LessEqual:
              r = x <= y;
              break;
            case CompareOp::Greater:
              r = x > y;
              break;
            case CompareOp::GreaterEqual:
              r = x >= y;
              break;
            case CompareOp::Equal:
              r = x == y;
              break;
            case CompareOp::NotEqual:
              r = x != y;
              break;
          }
          c.emit(out, r);
        });
  }
};

// Two generic inputs must share a type (int widens to number); reports E040 otherwise.
std::optional<Type> common_input_type(SetupContext& s, In<Value> a, std::string_view a_name,
                                      In<Value> b, std::string_view b_name) {
  auto t = common_type(s.input_type(a), s.input_type(b));
  if (!t) {
    s.error("E040",
            "inputs '" + std::string(a_name) + "' (" + s.input_type(a).short_str() + ") and '" +
                std::string(b_name) + "' (" + s.input_type(b).short_str() + ") have no common type",
            "wire values of the same type to both");
  }
  return t;
}

struct Equal {
  static constexpr In<Value> a{0};
  static constexpr In<Value> b{1};
  static constexpr Out<bool> out{0};
  static BlockInfo info() {
    return BlockInfo("logic.equal",
                     "Equality of two values of any one type (numbers, strings, bools, records): "
                     "out = (a == b); an int equals the number of the same value")
        .category("logic")
        .input(a, "a", Type::any(), "value")
        .input(b, "b", Type::any(), "value of the same type")
        .output(out, "out", Type::boolean(), "a == b")
        .on_setup([](SetupContext& s) { return common_input_type(s, a, "a", b, "b").has_value(); })
        .on_fire([](FireContext& c) {
          if (ready(c)) c.emit(out, c[a] == c[b]);
        });
  }
};

// Boolean operators -------------------------------------------------------------------------

// The ports of and, or and xor, which share boolean_binary's descriptor.
struct BooleanBinary {
  static constexpr In<bool> a{0};
  static constexpr In<bool> b{1};
  static constexpr Out<bool> out{0};
};

BlockInfo boolean_binary(std::string type, std::string doc, FireFn fire) {
  return BlockInfo(std::move(type), std::move(doc))
      .category("logic")
      .input(BooleanBinary::a, "a", Type::boolean(), "operand")
      .input(BooleanBinary::b, "b", Type::boolean(), "operand")
      .output(BooleanBinary::out, "out", Type::boolean(), "result")
      .on_fire(fire);
}

struct And {
  static BlockInfo info() {
    return boolean_binary("logic.and", "Conjunction: out = a AND b", [](FireContext& c) {
      c.emit(BooleanBinary::out, c[BooleanBinary::a] && c[BooleanBinary::b]);
    });
  }
};

struct Or {
  static BlockInfo info() {
    return boolean_binary("logic.or", "Disjunction: out = a OR b", [](FireContext& c) {
      c.emit(BooleanBinary::out, c[BooleanBinary::a] || c[BooleanBinary::b]);
    });
  }
};

struct Xor {
  static BlockInfo info() {
    return boolean_binary("logic.xor", "Exclusive or: out = a XOR b (true when they differ)",
                          [](FireContext& c) {
                            c.emit(BooleanBinary::out, c[BooleanBinary::a] != c[BooleanBinary::b]);
                          });
  }
};

struct Not {
  static constexpr In<bool> x{0};
  static constexpr Out<bool> out{0};
  static BlockInfo info() {
    return BlockInfo("logic.not", "Negation: out = NOT x")
        .category("logic")
        .input(x, "x", Type::boolean(), "operand")
        .output(out, "out", Type::boolean(), "NOT x")
        .on_fire([](FireContext& c) { c.emit(out, !c[x]); });
  }
};

// Stateful logic -----------------------------------------------------------------------------
// The state of these blocks is their own (nobody else reads it), so fire commits it directly
// instead of in an update function.

struct Hysteresis {
  double low;
  double high;
};

struct Threshold {
  static constexpr In<double> x{0};
  static constexpr Out<bool> out{0};
  static constexpr Param<double> high{0};
  static constexpr Param<double> low{1};
  static BlockInfo info() {
    return BlockInfo("logic.threshold",
                     "Threshold with hysteresis: turns on when x rises above `high`, off when it "
                     "falls below `low`, and holds in between (starting off). With low = high it "
                     "is a plain comparison")
        .category("logic")
        .input(x, "x", Type::number(), "signal")
        .output(out, "out", Type::boolean(), "the state, emitted at every input")
        .param(high, "high", Type::number(), 1.0, "", "x above this turns on")
        .param(low, "low", Type::number(), 0.0, "", "x below this turns off; at most high")
        .state<bool>()
        .config<Hysteresis>()
        .on_setup([](SetupContext& s) {
          double hi = s[high];
          double lo = s[low];
          if (lo > hi) {
            return blocks::param_error(
                s, low, "E032",
                "parameter 'low' (" + str(lo) + ") is above 'high' (" + str(hi) + ")",
                "make low <= high; the difference is the hysteresis");
          }
          s.set_config(Hysteresis{lo, hi});
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          const auto& h = c.config<Hysteresis>();
          bool& on = c.state<bool>();
          double v = c[x];
          if (v > h.high) on = true;
          if (v < h.low) on = false;
          c.emit(out, on);
        });
  }
};

struct EdgeState {
  bool started = false;
  bool last = false;
};

// The ports and parameter of both edge detectors, which share edge's descriptor.
struct Edge {
  static constexpr In<bool> x{0};
  static constexpr Out<bool> out{0};
  static constexpr Param<bool> initial{0};
};

// A rising edge (rising = true) or falling edge detector; one descriptor each.
BlockInfo edge(std::string type, std::string doc, bool rising) {
  BlockInfo b =
      BlockInfo(std::move(type), std::move(doc))
          .category("logic")
          .input(Edge::x, "x", Type::boolean(), "level")
          .output(Edge::out, "out", Type::boolean(), "true, only in a wave where the level changed")
          .param(Edge::initial, "initial", Type::boolean(), false, "",
                 "level assumed before the first message")
          .state<EdgeState>();
  if (rising) {
    return b.on_fire([](FireContext& c) {
      auto& s = c.state<EdgeState>();
      bool before = s.started ? s.last : c[Edge::initial];
      s = {true, c[Edge::x]};
      if (!before && s.last) c.emit(Edge::out, true);
    });
  }
  return b.on_fire([](FireContext& c) {
    auto& s = c.state<EdgeState>();
    bool before = s.started ? s.last : c[Edge::initial];
    s = {true, c[Edge::x]};
    if (before && !s.last) c.emit(Edge::out, true);
  });
}

struct RisingEdge {
  static BlockInfo info() {
    return edge("logic.rising_edge", "A pulse when a bool goes from false to true", true);
  }
};

struct FallingEdge {
  static BlockInfo info() {
    return edge("logic.falling_edge", "A pulse when a bool goes from true to false", false);
  }
};

struct LatchState {
  bool started = false;
  bool on = false;
};

struct Latch {
  static constexpr In<Value> set{0};
  static constexpr In<Value> reset{1};
  static constexpr Out<bool> out{0};
  static constexpr Param<bool> initial{0};
  static BlockInfo info() {
    return BlockInfo(
               "logic.latch",
               "Set/reset latch: a message on `set` turns it on, one on `reset` turns it off; "
               "reset wins when both arrive in one wave. A bool false is no trigger")
        .category("logic")
        .input(set, "set", Type::any(), "turns the latch on")
        .optional_input(reset, "reset", Type::any(), "turns the latch off")
        .output(out, "out", Type::boolean(), "the state, emitted whenever an input arrives")
        .param(initial, "initial", Type::boolean(), false, "", "state before the first trigger")
        .fires_on_any()
        .state<LatchState>()
        .on_fire([](FireContext& c) {
          auto& s = c.state<LatchState>();
          if (!s.started) s = {true, c[initial]};
          if (triggered(c, set)) s.on = true;
          if (triggered(c, reset)) s.on = false;
          c.emit(out, s.on);
        });
  }
};

struct CounterState {
  bool started = false;
  int64_t count = 0;
};

struct Counter {
  static constexpr In<Value> increment{0};
  static constexpr In<Value> reset{1};
  static constexpr Out<int64_t> count{0};
  static constexpr Param<int64_t> start{0};
  static constexpr Param<int64_t> step{1};
  static BlockInfo info() {
    return BlockInfo(
               "logic.counter",
               "Counts messages: each on `increment` adds `step`, one on `reset` goes back to "
               "`start` (reset wins when both arrive in one wave). A bool false is no "
               "trigger")
        .category("logic")
        .input(increment, "increment", Type::any(), "adds step")
        .optional_input(reset, "reset", Type::any(), "returns to start")
        .output(count, "count", Type::integer(), "the count, emitted whenever an input arrives")
        .param(start, "start", Type::integer(), 0, "",
               "count before the first increment and after reset")
        .param(step, "step", Type::integer(), 1, "", "added per increment")
        .fires_on_any()
        .state<CounterState>()
        .on_fire([](FireContext& c) {
          auto& s = c.state<CounterState>();
          int64_t first = c[start];
          if (!s.started) s = {true, first};
          if (triggered(c, reset)) {
            s.count = first;
          } else if (triggered(c, increment)) {
            // Wraps like two's complement instead of overflowing into undefined behaviour.
            s.count = static_cast<int64_t>(static_cast<uint64_t>(s.count) +
                                           static_cast<uint64_t>(c[step]));
          }
          c.emit(count, s.count);
        });
  }
};

struct Select {
  static constexpr In<bool> cond{0};
  static constexpr In<Value> a{1};
  static constexpr In<Value> b{2};
  static constexpr Out<Value> out{0};
  static BlockInfo info() {
    return BlockInfo("logic.select",
                     "Chooses between two values: out = cond ? a : b. Emits when cond and the "
                     "chosen input are present in the wave; the output has the common type of a "
                     "and b (int and number give number)")
        .category("logic")
        .input(cond, "cond", Type::boolean(), "which input to pass")
        .input(a, "a", Type::any(), "passed when cond is true")
        .input(b, "b", Type::any(), "passed when cond is false")
        .output(out, "out", Type::any(), "a or b")
        .fires_on_any()
        .config<Type>()
        .on_setup([](SetupContext& s) {
          auto t = common_input_type(s, a, "a", b, "b");
          if (!t) return false;
          s.set_output_type(out, *t);
          s.set_config(*t);
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!c.has(cond)) return;
          In<Value> chosen = c[cond] ? a : b;
          if (!c.has(chosen)) return;
          const Value& v = c[chosen];
          if (!v.finite()) {
            c.fault(kNonFinite, "the chosen input is not finite: " + v.str());
            return;
          }
          c.emit(out, widen(v, c.config<Type>()));
        });
  }
};

}  // namespace

void register_logic_blocks(BlockRegistry& r) {
  r.add(Compare::info());
  r.add(Equal::info());
  r.add(And::info());
  r.add(Or::info());
  r.add(Xor::info());
  r.add(Not::info());
  r.add(Threshold::info());
  r.add(RisingEdge::info());
  r.add(FallingEdge::info());
  r.add(Latch::info());
  r.add(Counter::info());
  r.add(Select::info());
}

}  // namespace formica
