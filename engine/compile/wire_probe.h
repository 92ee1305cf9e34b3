// Naming wires of a compiled diagram (the studio's wire values, plots and breakpoints): a
// wire is named by its source as a diagram author writes a wire's from end, resolved once
// to a slot of the schedule. Reading it from a running instance: engine/run/wire_values.h.
//
//   auto near = find_wire(schedule, "look.ahead");  // output ahead of sub-diagram block look
//   if (!near) throw std::invalid_argument(unknown_wire_message(schedule, "look.ahead"));
//
// Names, for a block at path P (sub-diagram blocks have "outer/inner/" in front):
// - "P.port", and "P.port.f.g" for field g of field f of the record it carries;
// - "inputs.x" for a root input, "sub/inputs.x" for the input x of sub-diagram block sub
//   as the wires inside it see it, "sub.y" for its output y (the value its inside sends);
// - the trace's names too: a field node of the schedule is the block "P.port.f" with the
//   port "out", so "P.port.f.out" is accepted (and "inputs.x.out").
//
// A removed sub-diagram boundary (Schedule::aliases) resolves to its producer's slot: the
// same value in the same waves.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/compile/schedule.h"
#include "engine/core/types.h"

namespace formica {

/// A wire's source, resolved to a slot of one schedule (valid for every instance of it).
struct WireProbe {
  std::string name;              // as asked for
  uint32_t slot = kNoSlot;       // the producing port's slot
  std::vector<uint32_t> fields;  // field indexes into the record it carries, outermost first
  Type type;                     // of the value read (the field's, for a field path)
};

/// A readable output of a schedule, for labelling wires.
struct WireInfo {
  std::string name;   // what find_wire accepts
  std::string block;  // the producing block's path in the schedule
  std::string port;
  Type type;
};

/// The wire `name` names, or nothing: an unknown block or port, or a field its record
/// does not have.
std::optional<WireProbe> find_wire(const Schedule& schedule, std::string_view name);
/// Every block output of the schedule and every removed sub-diagram boundary, in schedule
/// order then boundary order, each under the name find_wire accepts.
std::vector<WireInfo> list_wires(const Schedule& schedule);
/// "no wire 'x' in diagram 'leader'", with the nearest names: for an error message.
std::string unknown_wire_message(const Schedule& schedule, std::string_view name);

}  // namespace formica
