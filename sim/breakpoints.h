// Breakpoints on the wires of a running scenario (the studio's "stop when `near` becomes
// true"): conditions on a robot's wire, tested after each wave of that robot's diagram
// through the runner's wave watch. A hit stops run() at the end of that wave and keeps the
// values of the robot's wires as they were then.
//
//   Breakpoints breakpoints(runner);
//   breakpoints.add({"leader", "look.ahead", BreakCondition::BecomesTrue});
//   runner.run();
//   if (breakpoints.hit()) show(breakpoints.hit()->to_json());
//
// A condition looks at the wire's last value (engine/run/wire_values.h) in the waves where
// its port emits, against the value it had before that wave:
// - becomes_true: a bool wire is true, and was false or had no value yet;
// - changes: the value differs from the one before (a first value is no change);
// - above X / below X: a number is > X / < X, and was not (or had no value yet);
// - equals V: the value equals V, and did not (or had no value yet).
// While the list is empty the runner has no wave watch, so run() keeps its fast path.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/compile/wire_probe.h"
#include "sim/runner.h"

namespace formica::sim {

enum class BreakCondition { BecomesTrue, Changes, Above, Below, Equals };

/// "becomes_true", "changes", "above", "below", "equals".
std::string_view to_string(BreakCondition c);
std::optional<BreakCondition> parse_break_condition(std::string_view text);

struct Breakpoint {
  std::string robot;  // its name in the scenario
  std::string wire;   // a name find_wire accepts: "look.ahead", "look/corridor.closest"
  BreakCondition condition = BreakCondition::Changes;
  Value operand;  // X of above and below, V of equals; nothing for the others
};

struct BreakpointHit {
  size_t breakpoint = 0;  // index in Breakpoints::list()
  Breakpoint spec;
  Instant at;
  uint64_t wave = 0;
  Value value;                       // the wire's value in that wave
  nlohmann::ordered_json wires;      // every wire of the robot: name -> last value (null: none)
  std::vector<std::string> emitted;  // the wires whose port emitted in that wave
  /// {"breakpoint", "robot", "wire", "condition", "operand", "t", "microstep", "wave",
  ///  "value", "wires", "emitted"}
  nlohmann::ordered_json to_json() const;
};

class Breakpoints {
 public:
  /// Breakpoints for one runner (not owned; it must outlive them).
  explicit Breakpoints(ScenarioRunner& runner) : runner_(runner) {}
  /// Takes the runner's wave watch away again.
  ~Breakpoints();
  Breakpoints(const Breakpoints&) = delete;
  Breakpoints& operator=(const Breakpoints&) = delete;

  /// Adds a breakpoint; returns its index. Throws std::invalid_argument naming the robot,
  /// the wire and its type for an unknown robot, a robot without a diagram, an unknown
  /// wire, or a condition that does not fit the wire's type (becomes_true on a non-bool,
  /// above on a string, equals with a value the wire cannot carry, a missing operand).
  size_t add(Breakpoint b);
  /// Removes every breakpoint (and the runner's wave watch).
  void clear();
  const std::vector<Breakpoint>& list() const { return specs_; }
  /// The latest hit, until the next one or clear().
  const std::optional<BreakpointHit>& hit() const { return hit_; }
  /// The values of every wire of an instance's diagram: name -> last value (null: none).
  static nlohmann::ordered_json wire_values(const InstanceState& inst);

 private:
  struct Armed {
    InstanceId instance = 0;
    WireProbe probe;
    Value operand;
    std::optional<Value> before;  // the wire's value before the current wave
  };
  bool after_wave(InstanceId instance);
  bool test(const Armed& a, BreakCondition c, const Value& now) const;
  void record_hit(size_t index, const Value& value);

  ScenarioRunner& runner_;
  std::vector<Breakpoint> specs_;
  std::vector<Armed> armed_;  // parallel to specs_
  std::optional<BreakpointHit> hit_;
};

}  // namespace formica::sim
