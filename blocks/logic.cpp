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

bool triggered(const FireContext& c, int i) {
  if (!c.has(i)) return false;
  const Value& v = c.in(i);
  return !(v.is_bool() && !v.as_bool());
}

std::string str(double v) {
  return Value(v).str();
}

// Comparison ----------------------------------------------------------------------------

enum class CompareOp { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };

BlockInfo compare_info() {
  return BlockInfo("logic.compare", "Compares two numbers: out = a op b")
      .category("logic")
      .input("a", Type::number(), "left operand")
      .input("b", Type::number(), "right operand")
      .output("out", Type::boolean(), "a op b")
      .param("op", Type::string(), "<", "", "one of <, <=, >, >=, ==, !=")
      .on_setup([](SetupContext& s) {
        static constexpr std::pair<std::string_view, CompareOp> kOps[] = {
            {"<", CompareOp::Less},    {"<=", CompareOp::LessEqual},
            {">", CompareOp::Greater}, {">=", CompareOp::GreaterEqual},
            {"==", CompareOp::Equal},  {"!=", CompareOp::NotEqual}};
        const std::string& op = s.param(0).as_string();
        for (const auto& [name, value] : kOps) {
          if (op == name) {
            s.set_config(value);
            return true;
          }
        }
        return blocks::param_error(s, 0, "E032", "parameter 'op' is '" + op + "', no comparison",
                                   "op is one of <, <=, >, >=, ==, !=");
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        double a = c.num(0);
        double b = c.num(1);
        bool r = false;
        switch (c.config<CompareOp>()) {
          case CompareOp::Less:
            r = a < b;
            break;
          case CompareOp::LessEqual:
            r = a <= b;
            break;
          case CompareOp::Greater:
            r = a > b;
            break;
          case CompareOp::GreaterEqual:
            r = a >= b;
            break;
          case CompareOp::Equal:
            r = a == b;
            break;
          case CompareOp::NotEqual:
            r = a != b;
            break;
        }
        c.emit(0, Value(r));
      });
}

// Two generic inputs must share a type (int widens to number); reports E040 otherwise.
std::optional<Type> common_input_type(SetupContext& s, int a, int b) {
  auto t = common_type(s.input_type(a), s.input_type(b));
  if (!t) {
    s.error("E040",
            "inputs '" + s.input(a).name + "' (" + s.input_type(a).short_str() + ") and '" +
                s.input(b).name + "' (" + s.input_type(b).short_str() + ") have no common type",
            "wire values of the same type to both");
  }
  return t;
}

BlockInfo equal_info() {
  return BlockInfo("logic.equal",
                   "Equality of two values of any one type (numbers, strings, bools, records): "
                   "out = (a == b); an int equals the number of the same value")
      .category("logic")
      .input("a", Type::any(), "value")
      .input("b", Type::any(), "value of the same type")
      .output("out", Type::boolean(), "a == b")
      .on_setup([](SetupContext& s) { return common_input_type(s, 0, 1).has_value(); })
      .on_fire([](FireContext& c) {
        if (ready(c)) c.emit(0, Value(c.in(0) == c.in(1)));
      });
}

// Boolean operators -------------------------------------------------------------------------

BlockInfo boolean_binary(std::string type, std::string doc, FireFn fire) {
  return BlockInfo(std::move(type), std::move(doc))
      .category("logic")
      .input("a", Type::boolean(), "operand")
      .input("b", Type::boolean(), "operand")
      .output("out", Type::boolean(), "result")
      .on_fire(fire);
}

BlockInfo and_info() {
  return boolean_binary("logic.and", "Conjunction: out = a AND b", [](FireContext& c) {
    c.emit(0, Value(c.in(0).as_bool() && c.in(1).as_bool()));
  });
}

BlockInfo or_info() {
  return boolean_binary("logic.or", "Disjunction: out = a OR b", [](FireContext& c) {
    c.emit(0, Value(c.in(0).as_bool() || c.in(1).as_bool()));
  });
}

BlockInfo xor_info() {
  return boolean_binary(
      "logic.xor", "Exclusive or: out = a XOR b (true when they differ)",
      [](FireContext& c) { c.emit(0, Value(c.in(0).as_bool() != c.in(1).as_bool())); });
}

BlockInfo not_info() {
  return BlockInfo("logic.not", "Negation: out = NOT x")
      .category("logic")
      .input("x", Type::boolean(), "operand")
      .output("out", Type::boolean(), "NOT x")
      .on_fire([](FireContext& c) { c.emit(0, Value(!c.in(0).as_bool())); });
}

// Stateful logic -----------------------------------------------------------------------------
// The state of these blocks is their own (nobody else reads it), so fire commits it directly
// instead of in an update function.

struct Hysteresis {
  double low;
  double high;
};

BlockInfo threshold_info() {
  return BlockInfo("logic.threshold",
                   "Threshold with hysteresis: turns on when x rises above `high`, off when it "
                   "falls below `low`, and holds in between (starting off). With low = high it "
                   "is a plain comparison")
      .category("logic")
      .input("x", Type::number(), "signal")
      .output("out", Type::boolean(), "the state, emitted at every input")
      .param("high", Type::number(), 1.0, "", "x above this turns on")
      .param("low", Type::number(), 0.0, "", "x below this turns off; at most high")
      .state<bool>()
      .on_setup([](SetupContext& s) {
        double high = s.param(0).as_number();
        double low = s.param(1).as_number();
        if (low > high) {
          return blocks::param_error(
              s, 1, "E032",
              "parameter 'low' (" + str(low) + ") is above 'high' (" + str(high) + ")",
              "make low <= high; the difference is the hysteresis");
        }
        s.set_config(Hysteresis{low, high});
        return true;
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const auto& h = c.config<Hysteresis>();
        bool& on = c.state<bool>();
        double x = c.num(0);
        if (x > h.high) on = true;
        if (x < h.low) on = false;
        c.emit(0, Value(on));
      });
}

struct EdgeState {
  bool started = false;
  bool last = false;
};

// A rising edge (rising = true) or falling edge detector; one descriptor each.
BlockInfo edge(std::string type, std::string doc, bool rising) {
  BlockInfo b =
      BlockInfo(std::move(type), std::move(doc))
          .category("logic")
          .input("x", Type::boolean(), "level")
          .output("out", Type::boolean(), "true, only in a wave where the level changed")
          .param("initial", Type::boolean(), false, "", "level assumed before the first message")
          .state<EdgeState>();
  if (rising) {
    return b.on_fire([](FireContext& c) {
      auto& s = c.state<EdgeState>();
      bool before = s.started ? s.last : c.param(0).as_bool();
      s = {true, c.in(0).as_bool()};
      if (!before && s.last) c.emit(0, Value(true));
    });
  }
  return b.on_fire([](FireContext& c) {
    auto& s = c.state<EdgeState>();
    bool before = s.started ? s.last : c.param(0).as_bool();
    s = {true, c.in(0).as_bool()};
    if (before && !s.last) c.emit(0, Value(true));
  });
}

BlockInfo rising_edge_info() {
  return edge("logic.rising_edge", "A pulse when a bool goes from false to true", true);
}

BlockInfo falling_edge_info() {
  return edge("logic.falling_edge", "A pulse when a bool goes from true to false", false);
}

struct LatchState {
  bool started = false;
  bool on = false;
};

BlockInfo latch_info() {
  return BlockInfo("logic.latch",
                   "Set/reset latch: a message on `set` turns it on, one on `reset` turns it off; "
                   "reset wins when both arrive in one wave. A bool false is no trigger")
      .category("logic")
      .input("set", Type::any(), "turns the latch on")
      .optional_input("reset", Type::any(), "turns the latch off")
      .output("out", Type::boolean(), "the state, emitted whenever an input arrives")
      .param("initial", Type::boolean(), false, "", "state before the first trigger")
      .fires_on_any()
      .state<LatchState>()
      .on_fire([](FireContext& c) {
        auto& s = c.state<LatchState>();
        if (!s.started) s = {true, c.param(0).as_bool()};
        if (triggered(c, 0)) s.on = true;
        if (triggered(c, 1)) s.on = false;
        c.emit(0, Value(s.on));
      });
}

struct CounterState {
  bool started = false;
  int64_t count = 0;
};

BlockInfo counter_info() {
  return BlockInfo("logic.counter",
                   "Counts messages: each on `increment` adds `step`, one on `reset` goes back to "
                   "`start` (reset wins when both arrive in one wave). A bool false is no "
                   "trigger")
      .category("logic")
      .input("increment", Type::any(), "adds step")
      .optional_input("reset", Type::any(), "returns to start")
      .output("count", Type::integer(), "the count, emitted whenever an input arrives")
      .param("start", Type::integer(), 0, "", "count before the first increment and after reset")
      .param("step", Type::integer(), 1, "", "added per increment")
      .fires_on_any()
      .state<CounterState>()
      .on_fire([](FireContext& c) {
        auto& s = c.state<CounterState>();
        int64_t start = c.param(0).as_int();
        if (!s.started) s = {true, start};
        if (triggered(c, 1)) {
          s.count = start;
        } else if (triggered(c, 0)) {
          // Wraps like two's complement instead of overflowing into undefined behaviour.
          s.count = static_cast<int64_t>(static_cast<uint64_t>(s.count) +
                                         static_cast<uint64_t>(c.param(1).as_int()));
        }
        c.emit(0, Value(s.count));
      });
}

BlockInfo select_info() {
  return BlockInfo("logic.select",
                   "Chooses between two values: out = cond ? a : b. Emits when cond and the "
                   "chosen input are present in the wave; the output has the common type of a "
                   "and b (int and number give number)")
      .category("logic")
      .input("cond", Type::boolean(), "which input to pass")
      .input("a", Type::any(), "passed when cond is true")
      .input("b", Type::any(), "passed when cond is false")
      .output("out", Type::any(), "a or b")
      .fires_on_any()
      .on_setup([](SetupContext& s) {
        auto t = common_input_type(s, 1, 2);
        if (!t) return false;
        s.set_output_type(0, *t);
        s.set_config(*t);
        return true;
      })
      .on_fire([](FireContext& c) {
        if (!c.has(0)) return;
        int chosen = c.in(0).as_bool() ? 1 : 2;
        if (!c.has(chosen)) return;
        if (!blocks::value_finite(c.in(chosen))) {
          c.fault(kNonFinite, "the chosen input is not finite: " + c.in(chosen).str());
          return;
        }
        c.emit(0, widen(c.in(chosen), c.config<Type>()));
      });
}

}  // namespace

void register_logic_blocks(BlockRegistry& r) {
  r.add(compare_info());
  r.add(equal_info());
  r.add(and_info());
  r.add(or_info());
  r.add(xor_info());
  r.add(not_info());
  r.add(threshold_info());
  r.add(rising_edge_info());
  r.add(falling_edge_info());
  r.add(latch_info());
  r.add(counter_info());
  r.add(select_info());
}

}  // namespace formica
