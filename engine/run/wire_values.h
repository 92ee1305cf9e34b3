// Reading a wire (engine/compile/wire_probe.h) from a running instance, with no lookup by
// name: what the studio shows on each wire, plots over time and tests breakpoints on.
//
//   auto near = find_wire(schedule, "look.ahead");
//   runtime.step();
//   const InstanceState& inst = runtime.instance(id);
//   if (near && wire_emitted(inst, *near)) use(*wire_value(inst, *near));
//
// What is read, for every kind of block alike: the slot's last value, that is the value
// the port emitted most recently in any wave of the instance (it stays until the port
// emits again; nothing before its first emission), and whether it emitted in the
// instance's latest wave (present == epoch). Fused arithmetic (Schedule::runs) writes its
// slots and presence as the ordinary path does, so kernel blocks read the same.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/block/fire_context.h"
#include "engine/compile/wire_probe.h"

namespace formica {

/// The wire has carried a value in this instance (its port emitted at least once).
bool wire_has_value(const InstanceState& inst, const WireProbe& probe);
/// The wire's port emitted in the instance's latest wave.
bool wire_emitted(const InstanceState& inst, const WireProbe& probe);
/// The last value (see the top of this file), or null before the first emission.
const Value* wire_value(const InstanceState& inst, const WireProbe& probe);
/// The last value as JSON (value_to_json), null before the first emission.
nlohmann::ordered_json wire_value_json(const InstanceState& inst, const WireProbe& probe);

}  // namespace formica
