#include "sim/breakpoints.h"

#include <stdexcept>

#include "engine/load/loader.h"
#include "engine/run/wire_values.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

constexpr std::pair<BreakCondition, std::string_view> kNames[] = {
    {BreakCondition::BecomesTrue, "becomes_true"},
    {BreakCondition::Changes, "changes"},
    {BreakCondition::Above, "above"},
    {BreakCondition::Below, "below"},
    {BreakCondition::Equals, "equals"},
};

std::string where(const Breakpoint& b) {
  return "breakpoint " + std::string(to_string(b.condition)) + " on wire '" + b.wire +
         "' of robot '" + b.robot + "'";
}

// Why the condition cannot be tested on a wire of this type, or "".
std::string misfit(const Breakpoint& b, const Type& type) {
  const std::string wire = "'" + b.wire + "' is " + type.short_str();
  if (type.is_any()) return {};
  switch (b.condition) {
    case BreakCondition::BecomesTrue:
      return type.kind() == Kind::Bool ? "" : "becomes_true needs a bool wire, and " + wire;
    case BreakCondition::Changes:
      return {};
    case BreakCondition::Above:
    case BreakCondition::Below:
      return type.is_numeric() ? "" : "above and below need a number wire, and " + wire;
    case BreakCondition::Equals:
      return assignable(b.operand.type(), type) ? ""
                                                : wire + ", which cannot equal " + b.operand.str() +
                                                      " (" + b.operand.type().short_str() + ")";
  }
  return {};
}

void check_operand(const Breakpoint& b) {
  const bool wants = b.condition == BreakCondition::Above || b.condition == BreakCondition::Below ||
                     b.condition == BreakCondition::Equals;
  if (wants && b.operand.is_nothing()) {
    throw std::invalid_argument(where(b) + ": " + std::string(to_string(b.condition)) +
                                " needs a value to compare with");
  }
  if ((b.condition == BreakCondition::Above || b.condition == BreakCondition::Below) &&
      !b.operand.is_numeric()) {
    throw std::invalid_argument(where(b) + ": " + std::string(to_string(b.condition)) +
                                " compares with a number, not " + b.operand.str());
  }
  if (!wants && !b.operand.is_nothing()) {
    throw std::invalid_argument(where(b) + ": " + std::string(to_string(b.condition)) +
                                " takes no value (got " + b.operand.str() + ")");
  }
}

}  // namespace

std::string_view to_string(BreakCondition c) {
  for (const auto& [cond, name] : kNames) {
    if (cond == c) return name;
  }
  return "?";
}

std::optional<BreakCondition> parse_break_condition(std::string_view text) {
  for (const auto& [cond, name] : kNames) {
    if (name == text) return cond;
  }
  return std::nullopt;
}

json BreakpointHit::to_json() const {
  return json{{"breakpoint", breakpoint},
              {"robot", spec.robot},
              {"wire", spec.wire},
              {"condition", to_string(spec.condition)},
              {"operand", value_to_json(spec.operand)},
              {"t", to_seconds(at.t)},
              {"microstep", at.microstep},
              {"wave", wave},
              {"value", value_to_json(value)},
              {"wires", wires},
              {"emitted", emitted}};
}

Breakpoints::~Breakpoints() {
  if (!specs_.empty()) runner_.set_wave_watch(nullptr);
}

size_t Breakpoints::add(Breakpoint b) {
  const int robot = runner_.find_robot(b.robot);
  if (robot < 0) throw std::invalid_argument(where(b) + ": the scenario has no such robot");
  const auto instance = runner_.robot_instance(robot);
  if (!instance) throw std::invalid_argument(where(b) + ": the robot has no diagram");
  const InstanceState& inst = runner_.runtime().instance(*instance);
  auto probe = find_wire(*inst.schedule, b.wire);
  if (!probe) {
    throw std::invalid_argument(where(b) + ": " + unknown_wire_message(*inst.schedule, b.wire));
  }
  check_operand(b);
  if (const std::string why = misfit(b, probe->type); !why.empty()) {
    throw std::invalid_argument(where(b) + ": " + why);
  }
  Value operand = widen(b.operand, probe->type);
  Armed a{*instance, std::move(*probe), std::move(operand), std::nullopt};
  if (const Value* v = wire_value(inst, a.probe)) a.before = *v;
  specs_.push_back(std::move(b));
  armed_.push_back(std::move(a));
  if (specs_.size() == 1) {
    runner_.set_wave_watch([this](InstanceId id) { return after_wave(id); });
  }
  return specs_.size() - 1;
}

void Breakpoints::clear() {
  if (!specs_.empty()) runner_.set_wave_watch(nullptr);
  specs_.clear();
  armed_.clear();
  hit_.reset();
}

bool Breakpoints::test(const Armed& a, BreakCondition c, const Value& now) const {
  auto holds = [&](const Value& v) {
    switch (c) {
      case BreakCondition::BecomesTrue:
        return v.is_bool() && v.as_bool();
      case BreakCondition::Above:
        return v.is_numeric() && v.as_number() > a.operand.as_number();
      case BreakCondition::Below:
        return v.is_numeric() && v.as_number() < a.operand.as_number();
      case BreakCondition::Equals:
        return v == a.operand;
      case BreakCondition::Changes:
        break;
    }
    return false;
  };
  if (c == BreakCondition::Changes) return a.before && *a.before != now;
  return holds(now) && !(a.before && holds(*a.before));
}

bool Breakpoints::after_wave(InstanceId instance) {
  const InstanceState& inst = runner_.runtime().instance(instance);
  std::optional<size_t> first;
  for (size_t i = 0; i < armed_.size(); ++i) {
    Armed& a = armed_[i];
    if (a.instance != instance || !wire_emitted(inst, a.probe)) continue;
    const Value* now = wire_value(inst, a.probe);
    if (!now) continue;
    if (!first && test(a, specs_[i].condition, *now)) first = i;
    a.before = *now;
  }
  if (first) record_hit(*first, *armed_[*first].before);
  return first.has_value();
}

void Breakpoints::record_hit(size_t index, const Value& value) {
  const Armed& a = armed_[index];
  const InstanceState& inst = runner_.runtime().instance(a.instance);
  BreakpointHit h;
  h.breakpoint = index;
  h.spec = specs_[index];
  h.at = inst.now;
  h.wave = inst.wave;
  h.value = value;
  h.wires = wire_values(inst);
  for (const auto& w : list_wires(*inst.schedule)) {
    auto probe = find_wire(*inst.schedule, w.name);
    if (probe && wire_emitted(inst, *probe)) h.emitted.push_back(w.name);
  }
  hit_ = std::move(h);
}

json Breakpoints::wire_values(const InstanceState& inst) {
  json o = json::object();
  for (const auto& w : list_wires(*inst.schedule)) {
    auto probe = find_wire(*inst.schedule, w.name);
    o[w.name] = probe ? wire_value_json(inst, *probe) : json();
  }
  return o;
}

}  // namespace formica::sim
