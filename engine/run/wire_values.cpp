#include "engine/run/wire_values.h"

#include "engine/load/loader.h"

namespace formica {

bool wire_has_value(const InstanceState& inst, const WireProbe& probe) {
  return wire_value(inst, probe) != nullptr;
}

bool wire_emitted(const InstanceState& inst, const WireProbe& probe) {
  return probe.slot < inst.present.size() && inst.epoch != 0 &&
         inst.present[probe.slot] == inst.epoch;
}

const Value* wire_value(const InstanceState& inst, const WireProbe& probe) {
  if (probe.slot >= inst.slots.size()) return nullptr;  // not started
  const Value* v = &inst.slots[probe.slot];
  // Presence marks start again after 2^32 waves; a value that is not nothing was emitted.
  if (inst.present[probe.slot] == 0 && v->is_nothing()) return nullptr;
  for (uint32_t f : probe.fields) {
    if (!v->is_record() || f >= v->as_record().fields.size()) return nullptr;
    v = &v->field(f);
  }
  return v;
}

nlohmann::ordered_json wire_value_json(const InstanceState& inst, const WireProbe& probe) {
  const Value* v = wire_value(inst, probe);
  return v ? value_to_json(*v) : nlohmann::ordered_json();
}

}  // namespace formica
