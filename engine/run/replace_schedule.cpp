// Runtime::replace_schedule: a running instance given a new schedule between two waves, with
// what still fits carried over by block path (docs/semantics.md, "Replacing a running
// diagram").
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "engine/run/runtime.h"

namespace formica {

namespace {

bool same_ports(const std::vector<PortInfo>& a, const std::vector<PortInfo>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || !(a[i].type == b[i].type)) return false;
  }
  return true;
}

// Whether a block matched by path and type was compiled with other parameters or ports.
bool block_changed(const Schedule& old, uint32_t ob, const Schedule& next, uint32_t nb) {
  const CompiledBlock& a = old.blocks[ob];
  const CompiledBlock& b = next.blocks[nb];
  for (size_t p = 0; p < a.info->params.size(); ++p) {
    if (!(old.params[a.param_begin + p] == next.params[b.param_begin + p])) return true;
  }
  return !same_ports(old.meta[ob].inputs, next.meta[nb].inputs) ||
         !same_ports(old.meta[ob].outputs, next.meta[nb].outputs);
}

bool same_block_type(const BlockInfo& a, const BlockInfo& b) {
  return &a == &b || (a.type == b.type && a.state_ops.type == b.state_ops.type &&
                      a.state_ops.size == b.state_ops.size);
}

unsigned char* allocate_state(const Schedule& s) {
  if (s.state_size == 0) return nullptr;
  size_t align = std::max<size_t>(s.state_align, alignof(std::max_align_t));
  size_t size = (s.state_size + align - 1) / align * align;
  auto* state = static_cast<unsigned char*>(std::aligned_alloc(align, size));
  std::memset(state, 0, size);
  for (const auto& b : s.blocks) {
    if (b.info->state_ops.construct) b.info->state_ops.construct(state + b.state_offset);
  }
  return state;
}

void free_state(const Schedule& s, unsigned char* state) {
  if (!state) return;
  for (const auto& b : s.blocks) {
    if (b.info->state_ops.destroy) b.info->state_ops.destroy(state + b.state_offset);
  }
  std::free(state);
}

}  // namespace

std::vector<uint32_t> Runtime::match_blocks(const Schedule& old, const Schedule& next,
                                            std::vector<unsigned char>& fresh,
                                            std::vector<unsigned char>& retune,
                                            ScheduleReplacement& report) const {
  std::vector<uint32_t> map(old.blocks.size(), kNoSlot);
  fresh.assign(next.blocks.size(), 1);
  retune.assign(next.blocks.size(), 0);
  std::vector<uint32_t> old_of(next.blocks.size(), kNoSlot);
  for (uint32_t ob = 0; ob < old.blocks.size(); ++ob) {
    const int found = next.find_block(old.meta[ob].path);
    if (found < 0 || !same_block_type(*old.blocks[ob].info, *next.blocks[found].info)) {
      report.dropped.push_back(old.meta[ob].path);
      continue;
    }
    old_of[static_cast<size_t>(found)] = ob;
  }
  for (uint32_t nb = 0; nb < next.blocks.size(); ++nb) {
    const uint32_t ob = old_of[nb];
    const BlockInfo& info = *next.blocks[nb].info;
    const std::string& path = next.meta[nb].path;
    if (ob == kNoSlot) {
      report.added.push_back(path);
      continue;
    }
    const bool changed = block_changed(old, ob, next, nb);
    if (changed && info.restarts_on_retune) {
      report.restarted.push_back(path);
      continue;
    }
    map[ob] = nb;
    fresh[nb] = 0;
    if (changed) {
      report.retuned.push_back(path);
      retune[nb] = info.retune != nullptr;
    }
    if (info.state_ops.size > 0) report.kept.push_back(path);
  }
  return map;
}

void Runtime::move_state(InstanceState& inst, const Schedule& next,
                         const std::vector<uint32_t>& map) {
  const Schedule& old = *inst.schedule;
  unsigned char* state = allocate_state(next);
  for (uint32_t ob = 0; ob < map.size(); ++ob) {
    if (map[ob] == kNoSlot) continue;
    const StateOps& ops = old.blocks[ob].info->state_ops;
    if (ops.size == 0) continue;
    ops.move(state + next.blocks[map[ob]].state_offset, inst.state + old.blocks[ob].state_offset);
  }
  free_state(old, inst.state);
  inst.state = state;
}

// The last value of each output of a kept block, for the wire values the studio shows: no
// block reads a value that is not present in its wave.
void Runtime::carry_slots(InstanceState& inst, const Schedule& next,
                          const std::vector<uint32_t>& map) {
  const Schedule& old = *inst.schedule;
  std::vector<Value> slots(next.slot_count);
  for (uint32_t ob = 0; ob < map.size(); ++ob) {
    if (map[ob] == kNoSlot) continue;
    const auto& from = old.meta[ob].outputs;
    const auto& to = next.meta[map[ob]].outputs;
    for (size_t o = 0; o < std::min(from.size(), to.size()); ++o) {
      if (from[o].name != to[o].name || !(from[o].type == to[o].type)) continue;
      slots[next.blocks[map[ob]].out_begin + o] = inst.slots[old.blocks[ob].out_begin + o];
    }
  }
  inst.slots = std::move(slots);
  inst.present.assign(next.slot_count, 0);  // no wave is under way: nothing is present
}

void Runtime::carry_variables(InstanceState& inst, const Schedule& next,
                              ScheduleReplacement& report) {
  const Schedule& old = *inst.schedule;
  std::vector<Value> values;
  for (const VariableInfo& v : next.variables) {
    auto it = std::find_if(old.variables.begin(), old.variables.end(),
                           [&](const VariableInfo& o) { return o.path == v.path; });
    const size_t k = static_cast<size_t>(it - old.variables.begin());
    if (it != old.variables.end() && k < inst.variables.size() && assignable(it->type, v.type)) {
      values.push_back(widen(inst.variables[k], v.type));
      report.variables_kept.push_back(v.path);
    } else {
      values.push_back(v.initial);
      report.variables_reset.push_back(v.path);
    }
  }
  inst.variables = std::move(values);
}

void Runtime::remap_events(InstanceId id, const std::vector<uint32_t>& map,
                           ScheduleReplacement& report) {
  std::vector<Event> events;
  events.reserve(queue_.size());
  while (!queue_.empty()) {
    events.push_back(queue_.top());
    queue_.pop();
  }
  for (Event& e : events) {
    if (e.instance == id) {
      if (e.block >= map.size() || map[e.block] == kNoSlot) {
        payloads_[e.payload] = Value();
        free_payloads_.push_back(e.payload);
        ++report.events_dropped;
        continue;
      }
      e.block = map[e.block];
      ++report.events_kept;
    }
    queue_.push(e);  // seq is kept, so the order among equals is the one before
  }
}

void Runtime::remap_subscriptions(InstanceId id, const std::vector<uint32_t>& map) {
  for (auto& blocks : subscriptions_[id]) {
    std::vector<uint32_t> kept;
    for (uint32_t b : blocks) {
      if (b < map.size() && map[b] != kNoSlot) kept.push_back(map[b]);
    }
    std::sort(kept.begin(), kept.end());
    blocks = std::move(kept);
  }
}

ScheduleReplacement Runtime::replace_schedule(InstanceId id,
                                              std::shared_ptr<const Schedule> schedule) {
  InstanceState& inst = checked(id, "Runtime::replace_schedule");
  const std::string what = "Runtime::replace_schedule: instance '" + inst.name + "'";
  if (!schedule) throw std::invalid_argument(what + " given no schedule");
  if (!started_) throw std::logic_error(what + " before start(): give add() that schedule");
  if (in_wave_) throw std::logic_error(what + " during a wave: replace between waves");
  const Schedule& next = *schedule;
  ScheduleReplacement report;
  std::vector<unsigned char> fresh;
  std::vector<unsigned char> retune;
  const std::vector<uint32_t> map = match_blocks(*inst.schedule, next, fresh, retune, report);
  move_state(inst, next, map);
  carry_slots(inst, next, map);
  carry_variables(inst, next, report);
  remap_events(id, map, report);
  remap_subscriptions(id, map);
  inst.schedule = &next;
  schedules_[id] = std::move(schedule);
  fired_[id].assign(next.blocks.size(), 0);
  build_routes(&report.links_dropped);
  inst.now = now_;
  for (uint32_t b = 0; b < next.blocks.size(); ++b) {
    const BlockInfo& info = *next.blocks[b].info;
    FireFn fn = fresh[b] ? info.start : retune[b] ? info.retune : nullptr;
    if (!fn) continue;
    FireContext c(inst, b);
    fn(c);
  }
  return report;
}

}  // namespace formica
