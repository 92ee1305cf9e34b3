// flow: VPL's basic activities. Data, Calculate, If, Switch, Join, Merge, Variable, NoOp,
// Comment, plus the sources and timers that start waves (Start, Clock, Wait, Timer) and
// Notify/Reply, through which a sub-diagram answers.
#include <cmath>

#include "blocks/library.h"
#include "engine/block/block.h"
#include "engine/core/ids.h"
#include "engine/expr/expr.h"

namespace formica {

namespace {

// ---------------------------------------------------------------------------------------
// Data: a typed constant, emitted when a message arrives, or once at start when nothing is
// wired to it.
struct Data {
  static constexpr In<Value> trigger{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<Value> value{0};
  static BlockInfo info() {
    return BlockInfo("flow.data", "A constant value, sent when `trigger` arrives, or once at start")
        .optional_input(trigger, "trigger", Type::any(),
                        "sends the value; unwired: sent once at start")
        .output(out, "out", Type::any(), "the value")
        .param(value, "value", Type::any(), Value(), "", "the constant (any JSON value)")
        .on_setup([](SetupContext& s) {
          s.set_output_type(out, s[value].type());
          return true;
        })
        .on_start([](FireContext& c) {
          if (!c.connected(trigger)) c.schedule(0);
        })
        .restart_on_retune()  // a new constant is sent again, as at start
        .on_event([](FireContext& c, const Value&, uint64_t) { c.emit(out, c[value]); })
        .on_fire([](FireContext& c) { c.emit(out, c[value]); });
  }
};

// ---------------------------------------------------------------------------------------
// Calculate: an expression over the incoming message (`value`, or its fields by bare name)
// and the diagram's variables (`state.X`).
struct CalculateConfig {
  expr::Program program;
};

struct Calculate {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<std::string> expression{0};
  static BlockInfo info() {
    return BlockInfo("flow.calculate",
                     "Evaluates an expression over the message (value, its fields), the "
                     "diagram's variables (state.X) and parameters (param.X)")
        .input(in, "in", Type::any(), "the message; `value` in the expression")
        .output(out, "out", Type::any(), "the result, typed when the diagram loads")
        .param(expression, "expression", Type::string(), Value(), "",
               "e.g. \"value.x * param.gain + state.offset\", or a record: \"{d: hypot(x, z), "
               "e: atan2(x, z)}\"")
        .expression()
        .config<CalculateConfig>()
        .on_setup([](SetupContext& s) {
          const expr::Scope scope = s.expression_scope(s.input_type(in));
          // Unwired, it never fires (W026) and `value` has no type: check only the syntax and
          // the parameters, not types that would fail for want of a wire.
          if (!s.connected(in)) {
            return expr::check_syntax(s[expression], s.diagnostics(), s.param_loc(expression),
                                      s.path(), &scope);
          }
          auto program = expr::compile(s[expression], scope, s.diagnostics(),
                                       s.param_loc(expression), s.path());
          if (!program) return false;
          s.set_output_type(out, program->type());
          s.set_config(CalculateConfig{std::move(*program)});
          return true;
        })
        .on_fire([](FireContext& c) {
          Value result;
          expr::Fault fault;
          if (c.config<CalculateConfig>().program.eval(c[in], c.variables(), result, fault)) {
            c.emit(out, std::move(result));
          } else {
            c.fault(fault.code, fault.message);
          }
        });
  }
};

// ---------------------------------------------------------------------------------------
// If: conditions tested in order; the first true one passes the message on, else `else`.
struct IfConfig {
  std::vector<expr::Program> conditions;
};

std::vector<std::string> condition_texts(const Value& v) {
  std::vector<std::string> out;
  if (v.is_string()) out.push_back(v.as_string());
  if (v.is_list()) {
    for (const auto& e : v.as_list()) out.push_back(e.is_string() ? e.as_string() : std::string());
  }
  return out;
}

struct If {
  static constexpr In<Value> in{0};
  static constexpr Param<Value> condition{0};
  static constexpr OutputArray outs{};  // case1..caseN (or then), else
  static BlockInfo info() {
    return BlockInfo("flow.if",
                     "Passes the message to the first output whose condition holds, else to `else`")
        .input(in, "in", Type::any(), "the message; `value` in the conditions")
        .param(condition, "condition", Type::any(), Value(), "",
               "a bool expression (outputs `then`, `else`), or a list of them (outputs "
               "`case1`..`caseN`, `else`), tested in order")
        .expression()
        .config<IfConfig>()
        .ports_from({"condition"})
        .on_ports([](PortsContext& p) {
          const Value& v = p[condition];
          bool ok = v.is_string() || (v.is_list() && !v.as_list().empty());
          if (ok && v.is_list()) {
            for (const auto& e : v.as_list()) ok = ok && e.is_string();
          }
          if (!ok) {
            SourceLoc at = p.param_loc(condition);
            p.error("E031", "the condition of flow.if must be a string or a list of strings",
                    "e.g. \"condition\": \"value > 0.5\"", &at);
            return;
          }
          if (v.is_string()) {
            p.add_output("then", Type::any(), "the message, when the condition holds");
          } else {
            for (size_t i = 0; i < v.as_list().size(); ++i) {
              p.add_output("case" + std::to_string(i + 1), Type::any(),
                           "the message, when condition " + std::to_string(i + 1) +
                               " is the first that holds");
            }
          }
          p.add_output("else", Type::any(), "the message, when no condition holds");
        })
        .on_setup([](SetupContext& s) {
          IfConfig config;
          bool ok = true;
          const expr::Scope scope = s.expression_scope(s.input_type(in));
          for (const auto& text : condition_texts(s[condition])) {
            if (!s.connected(in)) {  // as in flow.calculate: it never fires, so check the syntax
              ok &= expr::check_syntax(text, s.diagnostics(), s.param_loc(condition), s.path(),
                                       &scope);
              continue;
            }
            auto program =
                expr::compile(text, scope, s.diagnostics(), s.param_loc(condition), s.path());
            if (!program) {
              ok = false;
              continue;
            }
            if (program->type().kind() != Kind::Bool) {
              SourceLoc at = s.param_loc(condition);
              s.error("E052",
                      "condition \"" + text + "\" is " + program->type().short_str() + ", not bool",
                      "compare it, e.g. \"value > 0\"", &at);
              ok = false;
              continue;
            }
            config.conditions.push_back(std::move(*program));
          }
          for (int i = 0; i < s.size(outs); ++i) s.set_output_type(outs, i, s.input_type(in));
          if (ok) s.set_config(std::move(config));
          return ok;
        })
        .on_fire([](FireContext& c) {
          const auto& config = c.config<IfConfig>();
          for (size_t i = 0; i < config.conditions.size(); ++i) {
            Value result;
            expr::Fault fault;
            if (!config.conditions[i].eval(c[in], c.variables(), result, fault)) {
              c.fault(fault.code, fault.message);
              return;
            }
            if (result.as_bool()) {
              c.emit(outs, static_cast<int>(i), c[in]);
              return;
            }
          }
          // The last output is `else`.
          c.emit(outs, static_cast<int>(config.conditions.size()), c[in]);
        });
  }
};

// ---------------------------------------------------------------------------------------
// Switch: an If whose cases are `value == case`.
bool case_names_are_ports(const ValueList& cases) {
  for (const auto& c : cases) {
    if (!c.is_string() || !is_valid_id(c.as_string()) || c.as_string() == "else" ||
        c.as_string() == "error") {
      return false;
    }
  }
  return true;
}

struct Switch {
  static constexpr In<Value> in{0};
  static constexpr Param<ValueList> cases{0};
  static constexpr OutputArray outs{};  // one per case, then else
  static BlockInfo info() {
    return BlockInfo("flow.switch",
                     "Passes the message to the output of the first case equal to it, else `else`")
        .input(in, "in", Type::any(), "a string, int or bool")
        .param(cases, "cases", Type::list(Type::any()), Value(), "",
               "values to compare with; outputs are named after the cases when they are all "
               "identifiers (\"Forward\" -> output Forward), else case1..caseN")
        .ports_from({"cases"})
        .on_ports([](PortsContext& p) {
          const auto& cases = p[Switch::cases];
          if (cases.empty()) {
            SourceLoc at = p.param_loc(Switch::cases);
            p.error("E031", "flow.switch needs at least one case", {}, &at);
            return;
          }
          bool named = case_names_are_ports(cases);
          for (size_t i = 0; i < cases.size(); ++i) {
            p.add_output(named ? cases[i].as_string() : "case" + std::to_string(i + 1), Type::any(),
                         "the message, when it equals " + cases[i].str());
          }
          p.add_output("else", Type::any(), "the message, when it equals no case");
        })
        .on_setup([](SetupContext& s) {
          const Type& received = s.input_type(in);
          const auto& cases = s[Switch::cases];
          if (!received.is_any()) {
            for (const auto& c : cases) {
              if (!c.type().is_any() && !assignable(c.type(), received) &&
                  !assignable(received, c.type())) {
                SourceLoc at = s.param_loc(Switch::cases);
                s.error("E040",
                        "case " + c.str() + " is " + c.type().short_str() +
                            " but the switch receives " + received.short_str(),
                        {}, &at);
                return false;
              }
            }
          }
          for (int i = 0; i < s.size(outs); ++i) s.set_output_type(outs, i, received);
          return true;
        })
        .on_fire([](FireContext& c) {
          const auto& cases = c[Switch::cases];
          for (size_t i = 0; i < cases.size(); ++i) {
            if (cases[i] == c[in]) {
              c.emit(outs, static_cast<int>(i), c[in]);
              return;
            }
          }
          c.emit(outs, static_cast<int>(cases.size()), c[in]);
        });
  }
};

// ---------------------------------------------------------------------------------------
// Join: waits for one message on each input within a wave and emits a record whose fields
// are named after the inputs (`value.left`).
struct JoinConfig {
  Type type;
};

struct Join {
  static constexpr Out<Value> out{0};
  static constexpr Param<ValueList> inputs{0};
  static constexpr InputArray ins{};  // one per name in `inputs`
  static BlockInfo info() {
    return BlockInfo("flow.join",
                     "Waits for every input in one wave; emits a record with a field per input")
        .param(inputs, "inputs", Type::list(Type::string()), Value::list({Value("a"), Value("b")}),
               "", "names of the inputs, which become the record's fields")
        .output(out, "out", Type::any(), "{input1: value, input2: value, ...}")
        .config<JoinConfig>()
        .ports_from({"inputs"})
        .on_ports([](PortsContext& p) {
          for (const auto& name : p[inputs]) {
            if (!is_valid_id(name.as_string()) || name.as_string() == "error") {
              SourceLoc at = p.param_loc(inputs);
              p.error("E013", "join input name '" + name.as_string() + "' is not an identifier", {},
                      &at);
              continue;
            }
            p.add_input(name.as_string(), Type::any(), "a field of the record");
          }
        })
        .on_setup([](SetupContext& s) {
          std::vector<std::pair<std::string, Type>> fields;
          for (int i = 0; i < s.size(ins); ++i) {
            fields.emplace_back(s.port(ins, i).name, s.input_type(ins, i));
          }
          Type t = Type::record("", fields);
          s.set_output_type(out, t);
          s.set_config(JoinConfig{t});
          return true;
        })
        .on_fire([](FireContext& c) {
          const Type& t = c.config<JoinConfig>().type;
          std::vector<Value> fields;
          fields.reserve(t.fields().size());
          for (size_t i = 0; i < t.fields().size(); ++i) {
            fields.push_back(c.at(ins, static_cast<int>(i)));
          }
          c.emit(out, Value::record(t, std::move(fields)));
        });
  }
};

// ---------------------------------------------------------------------------------------
// Merge: passes on the first present input, by port order.
struct Merge {
  static constexpr Out<Value> out{0};
  static constexpr Param<int64_t> inputs{0};
  static constexpr InputArray ins{};  // in1..inN
  static BlockInfo info() {
    return BlockInfo("flow.merge", "Passes on whichever input arrives (the first by port order)")
        .param(inputs, "inputs", Type::integer(), Value(2), "", "number of inputs (in1..inN)")
        .range(2, 64)
        .output(out, "out", Type::any(), "the message")
        .fires_on_any()
        .ports_from({"inputs"})
        .on_ports([](PortsContext& p) {
          int64_t n = p[inputs];
          for (int64_t i = 1; i <= n && i <= 64; ++i) {
            p.add_input("in" + std::to_string(i), Type::any(), "a message");
          }
        })
        .on_setup([](SetupContext& s) {
          std::optional<Type> common;
          for (int i = 0; i < s.size(ins); ++i) {
            if (!s.connected(ins, i)) continue;
            const Type& t = s.input_type(ins, i);
            if (!common) {
              common = t;
              continue;
            }
            auto both = common_type(*common, t);
            if (!both) {
              s.error("E041",
                      "inputs of merge '" + s.path() + "' carry " + common->short_str() + " and " +
                          t.short_str(),
                      "every input of a merge must carry the same type");
              return false;
            }
            common = both;
          }
          if (common) s.set_output_type(out, *common);
          return true;
        })
        .on_fire([](FireContext& c) {
          for (int i = 0; i < c.size(ins); ++i) {
            if (c.has(ins, i)) {
              c.emit(out, c.at(ins, i));
              return;
            }
          }
        });
  }
};

// ---------------------------------------------------------------------------------------
// Latest: the last message of each input, as one record with a `ready` field, sent on
// `trigger` or, with `trigger` unwired, in every wave in which an input arrives. VPL could
// combine unrelated streams (a GPS and a laser) only through variables, each stream setting
// one and reading the other; Join cannot, since its messages must meet in one wave (W043).
struct LatestConfig {
  Type type;                 // {input1: T1, ..., ready: bool}
  std::vector<Value> zeros;  // per input: its field until the input's first message
};

struct LatestState {
  std::vector<Value> latest;        // per input
  std::vector<unsigned char> seen;  // per input
  size_t unseen = 0;
};

// Why an input may not take this name (the record's own field, the block's other ports), or
// nullptr.
const char* latest_name_taken_by(const std::string& name) {
  if (name == "ready") return "the record's own field, true once every input has been seen";
  if (name == "trigger") return "the block's input that sends the record";
  if (name == "error") return "the block's fault output";
  return nullptr;
}

struct Latest {
  static constexpr In<Value> trigger{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<ValueList> inputs{0};
  static constexpr InputArray ins{};  // one per name in `inputs`, after `trigger`

  static void check_names(PortsContext& p) {
    const auto& names = p[inputs];
    SourceLoc at = p.param_loc(inputs);
    if (names.empty()) {
      p.error("E031", "parameter 'inputs' of flow.latest names no input",
              "e.g. \"inputs\": [\"gps\", \"laser\"]", &at);
      return;
    }
    for (const auto& v : names) {
      const std::string name = v.is_string() ? v.as_string() : v.str();
      if (!v.is_string() || !is_valid_id(name)) {
        p.error("E031", "parameter 'inputs' of flow.latest: '" + name + "' is not an identifier",
                "an input name is letters, digits and underscores, not starting with a digit", &at);
      } else if (const char* taken = latest_name_taken_by(name)) {
        p.error("E031", "parameter 'inputs' of flow.latest: '" + name + "' is " + taken,
                "rename the input, e.g. '" + name + "_in'", &at);
      } else {
        p.add_input(name, Type::any(), "its latest message is the record's field `" + name + "`");
      }
    }
  }

  static bool setup(SetupContext& s) {
    std::vector<std::pair<std::string, Type>> fields;
    LatestConfig config;
    for (int i = 0; i < s.size(ins); ++i) {
      const std::string& name = s.port(ins, i).name;
      const Type& t = s.input_type(ins, i);
      fields.emplace_back(name, t);
      config.zeros.push_back(zero_value(t));
      if (!s.connected(ins, i)) {
        s.error("W026", "input '" + name + "' of block '" + s.path() + "' is not wired",
                "its field stays the zero of its type and `ready` is never true");
      }
    }
    fields.emplace_back("ready", Type::boolean());
    config.type = Type::record("", fields);
    s.set_output_type(out, config.type);
    s.set_config(std::move(config));
    return true;
  }

  static void start(FireContext& c) {
    auto& s = c.state<LatestState>();
    const auto& zeros = c.config<LatestConfig>().zeros;
    s.latest = zeros;
    s.seen.assign(zeros.size(), 0);
    s.unseen = zeros.size();
  }

  // A block fires at most once per wave, after every producer of the wave, so the messages
  // of one wave are one change and the record carries them all. The state is the block's
  // alone, so writing it here (not in an update) leaks no order.
  static void fire(FireContext& c) {
    auto& s = c.state<LatestState>();
    for (int i = 0; i < c.size(ins); ++i) {
      if (!c.has(ins, i)) continue;
      const auto k = static_cast<size_t>(i);
      s.latest[k] = c.at(ins, i);
      if (!s.seen[k]) {
        s.seen[k] = 1;
        --s.unseen;
      }
    }
    if (c.connected(trigger) && !c.has(trigger)) return;
    std::vector<Value> fields;
    fields.reserve(s.latest.size() + 1);
    fields.insert(fields.end(), s.latest.begin(), s.latest.end());
    fields.emplace_back(s.unseen == 0);
    c.emit(out, Value::record(c.config<LatestConfig>().type, std::move(fields)));
  }

  static BlockInfo info() {
    return BlockInfo("flow.latest",
                     "Keeps the latest message of each input and sends them as one record: on "
                     "`trigger`, or whenever an input arrives when `trigger` is unwired. For "
                     "unrelated streams (a GPS and a laser), which VPL combined through variables "
                     "(each stream sets one, the other reads it) and flow.join cannot (W043)")
        .optional_input(trigger, "trigger", Type::any(),
                        "any message sends the record, with the messages of its own wave; "
                        "unwired: every wave in which an input arrives sends it, once")
        .param(inputs, "inputs", Type::list(Type::string()), Value::list({Value("a"), Value("b")}),
               "",
               "names of the inputs, which become the record's fields (not `ready`, `trigger` "
               "or `error`)")
        .output(out, "out", Type::any(),
                "{input1: latest, ..., ready: bool}. Before its input's first message a field "
                "holds the zero of its type (0, 0.0, false, \"\", [], a record of zeros; nothing "
                "for `any`); `ready` is true once every input has been seen")
        .fires_on_any()
        .state<LatestState>()
        .config<LatestConfig>()
        .on_ports(check_names)
        .ports_from({"inputs"})
        .on_setup(setup)
        .on_start(start)
        .restart_on_retune()  // its state is sized by its inputs
        .on_fire(fire);
  }
};

// ---------------------------------------------------------------------------------------
// Variable: get and set a variable of the diagram. A set takes effect at the end of the
// wave; a get reads the value as of its start (two-phase state).
struct VariableConfig {
  int local = 0;
  uint32_t global = 0;
  Type type;
};

struct Variable {
  static constexpr In<Value> get{0};
  static constexpr In<Value> set{1};
  static constexpr Out<Value> value{0};
  static constexpr Param<std::string> name{0};
  static BlockInfo info() {
    return BlockInfo("flow.variable",
                     "Reads (get) and writes (set) a diagram variable; a set lands at the end of "
                     "the wave")
        .optional_input(get, "get", Type::any(), "emits the value as of the start of the wave")
        .deferred_input(set, "set", Type::any(), "the new value, stored at the end of the wave")
        .output(value, "value", Type::any(), "the value, on get")
        .param(name, "name", Type::string(), Value(), "",
               "a variable declared in the diagram's \"variables\"")
        .fires_on_any()
        .config<VariableConfig>()
        .on_setup([](SetupContext& s) {
          const std::string& name = s[Variable::name];
          int local = s.variable_index(name);
          if (local < 0) {
            SourceLoc at = s.param_loc(Variable::name);
            s.error(
                "E070", "no variable '" + name + "' in this diagram",
                [&] {
                  auto names = s.variable_names();
                  return names.empty() ? "declare it in the diagram's \"variables\""
                                       : did_you_mean(name, names, "a declared variable");
                },
                &at);
            return false;
          }
          const Type& t = s.variable_type(local);
          s.set_input_type(set, t);
          s.set_output_type(value, t);
          s.set_config(VariableConfig{local, s.variable_global(local), t});
          return true;
        })
        .on_fire(
            [](FireContext& c) { c.emit(value, c.variables()[c.config<VariableConfig>().local]); })
        .on_update([](FireContext& c) {
          if (!c.has(set)) return;
          const auto& config = c.config<VariableConfig>();
          c.variable_for_update(config.global) = widen(c[set], config.type);
        });
  }
};

// ---------------------------------------------------------------------------------------
struct NoOp {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static BlockInfo info() {
    return BlockInfo("flow.noop", "Passes the message on unchanged (a junction for layout)")
        .input(in, "in", Type::any(), "the message")
        .output(out, "out", Type::any(), "the same message")
        .on_setup([](SetupContext& s) {
          s.set_output_type(out, s.input_type(in));
          return true;
        })
        .on_fire([](FireContext& c) { c.emit(out, c[in]); });
  }
};

struct Comment {
  static constexpr Param<std::string> text{0};
  static BlockInfo info() {
    return BlockInfo("flow.comment", "A note on the canvas; it never runs")
        .param(text, "text", Type::string(), Value(""), "", "the note")
        .layout_only();
  }
};

// ---------------------------------------------------------------------------------------
// Sources and time.
struct Start {
  static constexpr Out<double> out{0};
  static BlockInfo info() {
    return BlockInfo("flow.start", "Sends one message when the diagram starts")
        .output(out, "out", Type::number(), "the start time, s")
        .on_start([](FireContext& c) { c.schedule(0); })
        .on_event(
            [](FireContext& c, const Value&, uint64_t) { c.emit(out, to_seconds(c.now().t)); });
  }
};

struct ClockState {
  Time origin = 0;     // tick number 0 of `ticks`: the phase, or where a retune left it
  uint64_t ticks = 0;  // since origin
  uint64_t sent = 0;   // ticks sent, for `count`
  Time next = 0;       // the pending tick's time
};

struct Clock {
  static constexpr Out<double> tick{0};
  static constexpr Param<double> period{0};
  static constexpr Param<double> phase{1};
  static constexpr Param<int64_t> count{2};

  // Absolute times, so a period such as 0.1 s never drifts by accumulation.
  static void schedule_next(FireContext& c, ClockState& s) {
    s.next = s.origin + static_cast<Time>(s.ticks) * from_seconds(c[period]);
    c.schedule(s.next - c.now().t);
  }

  // At t = 0 the first tick is at the phase; a clock started later (added to a running
  // diagram) ticks on the same grid from now on, never catching up on ticks it missed.
  static void start(FireContext& c) {
    auto& s = c.state<ClockState>();
    s = ClockState{};
    s.origin = from_seconds(c[phase]);
    const Time now = c.now().t;
    const Time step = from_seconds(c[period]);
    if (now > s.origin) s.ticks = static_cast<uint64_t>((now - s.origin + step - 1) / step);
    schedule_next(c, s);
  }

  // A new period or count while it runs: the pending tick stays where it is, and the
  // ticks after it follow the new period from there (the phase was for the start).
  static void retune(FireContext& c) {
    auto& s = c.state<ClockState>();
    s.origin = s.next;
    s.ticks = 0;
  }

  static BlockInfo info() {
    return BlockInfo("flow.clock", "A periodic source: ticks every `period` seconds from `phase`")
        .output(tick, "tick", Type::number(), "the tick's time, s")
        .param(period, "period", Type::number(), Value(0.1), "s", "time between ticks")
        .positive()
        .param(phase, "phase", Type::number(), Value(0.0), "s", "time of the first tick")
        .non_negative()
        .param(count, "count", Type::integer(), Value(0), "", "ticks to send; 0 = forever")
        .non_negative()
        .state<ClockState>()
        .on_start(start)
        .on_retune(retune)
        .on_event([](FireContext& c, const Value&, uint64_t) {
          auto& s = c.state<ClockState>();
          c.emit(tick, to_seconds(c.now().t));
          ++s.ticks;
          ++s.sent;
          int64_t count = c[Clock::count];
          if (count == 0 || static_cast<int64_t>(s.sent) < count) schedule_next(c, s);
        });
  }
};

struct Wait {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<double> duration{0};
  static BlockInfo info() {
    return BlockInfo(
               "flow.wait",
               "Passes each message on after `duration` seconds (each message waits on its own)")
        .deferred_input(in, "in", Type::any(), "the message to delay")
        .output(out, "out", Type::any(), "the message, `duration` later")
        .param(duration, "duration", Type::number(), Value(1.0), "s", "how long to wait")
        .non_negative()
        .on_setup([](SetupContext& s) {
          s.set_output_type(out, s.input_type(in));
          return true;
        })
        .on_update([](FireContext& c) {
          if (c.has(in)) c.schedule(from_seconds(c[duration]), c[in]);
        })
        .on_event([](FireContext& c, const Value& payload, uint64_t) { c.emit(out, payload); });
  }
};

struct TimerState {
  uint64_t generation = 0;
};

struct Timer {
  static constexpr In<Value> set{0};
  static constexpr In<Value> cancel{1};
  static constexpr Out<Value> out{0};
  static constexpr Param<double> interval{0};
  static BlockInfo info() {
    return BlockInfo("flow.timer",
                     "One-shot timer: `set` starts it (replacing a pending one), `cancel` stops it")
        .deferred_input(set, "set", Type::any(),
                        "starts the timer; the message comes out when it fires")
        .deferred_input(cancel, "cancel", Type::any(), "cancels a pending timer")
        .output(out, "out", Type::any(), "the message that set the timer, `interval` later")
        .param(interval, "interval", Type::number(), Value(1.0), "s", "time from set to firing")
        .non_negative()
        .state<TimerState>()
        .on_setup([](SetupContext& s) {
          s.set_output_type(out, s.input_type(set));
          return true;
        })
        .on_update([](FireContext& c) {
          auto& s = c.state<TimerState>();
          if (c.has(cancel)) ++s.generation;
          if (c.has(set)) c.schedule(from_seconds(c[interval]), c[set], ++s.generation);
        })
        .on_event([](FireContext& c, const Value& payload, uint64_t generation) {
          // A timer set again or cancelled leaves its old event in the queue: ignore it.
          if (generation == c.state<TimerState>().generation) c.emit(out, payload);
        });
  }
};

// ---------------------------------------------------------------------------------------
// Notify and Reply: send to an output of the diagram (a sub-diagram's answer).
struct Notify {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static constexpr Param<std::string> output{0};
  static BlockInfo info() {
    return BlockInfo("flow.notify",
                     "Sends the message out through one of the diagram's outputs (a notification)")
        .input(in, "in", Type::any(), "the message")
        .output(out, "out", Type::any(), "wired to the diagram output automatically")
        .param(output, "output", Type::string(), Value(), "", "the diagram output to send to")
        .role(BlockRole::Notify)
        .on_setup([](SetupContext& s) {
          s.set_output_type(out, s.input_type(in));
          return true;
        })
        .on_fire([](FireContext& c) { c.emit(out, c[in]); });
  }
};

struct Reply {
  static BlockInfo info() {
    BlockInfo b = Notify::info();
    b.type = "flow.reply";
    b.role(BlockRole::Reply);
    b.doc = "Answers the request that started this wave through one of the diagram's outputs";
    return b;
  }
};

}  // namespace

void register_flow_blocks(BlockRegistry& r) {
  r.add(Data::info());
  r.add(Calculate::info());
  r.add(If::info());
  r.add(Switch::info());
  r.add(Join::info());
  r.add(Merge::info());
  r.add(Latest::info());
  r.add(Variable::info());
  r.add(NoOp::info());
  r.add(Comment::info());
  r.add(Start::info());
  r.add(Clock::info());
  r.add(Wait::info());
  r.add(Timer::info());
  r.add(Notify::info());
  r.add(Reply::info());
}

}  // namespace formica
