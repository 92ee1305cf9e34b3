// What a block sees while it fires: its inputs, outputs, parameters, configuration, state
// and a few services of the runtime. Everything here is an index into arrays resolved at
// compile time; nothing looks up a name.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/compile/schedule.h"
#include "engine/core/time.h"
#include "engine/core/value.h"

namespace formica {

class Runtime;
class TraceSink;

/// Base of whatever a host (the world, a test) offers the blocks of one instance.
class ServiceHub {
 public:
  virtual ~ServiceHub() = default;
};

/// A fault a block raised that no wire handled.
struct FaultRecord {
  Instant at;
  std::string block;
  std::string code;
  std::string message;
};

/// The run-time state of one diagram instance (stage 3 of 3).
struct InstanceState {
  const Schedule* schedule = nullptr;
  Runtime* runtime = nullptr;
  uint32_t index = 0;  // in the runtime
  uint32_t rank = 0;   // position when ordered by name: the tie-break of events
  std::string name;
  uint64_t seed = 0;
  ServiceHub* services = nullptr;
  std::vector<Value> slots;
  std::vector<uint32_t> present;  // a slot is present in a wave when present[s] == epoch
  uint32_t epoch = 0;
  uint64_t wave = 0;  // global wave number of the current wave
  Instant now;
  std::vector<Value> variables;
  unsigned char* state = nullptr;
  std::vector<FaultRecord> faults;
  TraceSink* trace = nullptr;
};

class FireContext {
 public:
  FireContext(InstanceState& inst, uint32_t block)
      : inst_(&inst),
        slots_(inst.slots.data()),
        present_(inst.present.data()),
        input_slots_(inst.schedule->input_slots.data()),
        epoch_(inst.epoch) {
    rebind(block);
  }

  // Inputs -------------------------------------------------------------------------------
  int input_count() const { return block_->in_count; }
  bool connected(int i) const { return slot(i) != kNoSlot; }
  /// Present in this wave (a connected input whose producer emitted).
  bool has(int i) const {
    uint32_t s = slot(i);
    return s != kNoSlot && present_[s] == epoch_;
  }
  const Value& in(int i) const { return slots_[slot(i)]; }
  double num(int i) const { return in(i).as_number(); }

  // Outputs ------------------------------------------------------------------------------
  /// Sends a value on output o. The engine guarantees that no NaN or infinity travels on a
  /// wire: a non-finite number (or a record or list holding one) is not sent, and the block
  /// raises the fault "value.non_finite" instead.
  void emit(int o, Value&& v) {
    if (!v.finite()) [[unlikely]] {
      non_finite(o, v);
      return;
    }
    uint32_t s = block_->out_begin + static_cast<uint32_t>(o);
    slots_[s] = std::move(v);
    present_[s] = epoch_;
    if (inst_->trace) [[unlikely]]
      trace_emit(o);
  }
  void emit(int o, const Value& v) {
    if (!v.finite()) [[unlikely]] {
      non_finite(o, v);
      return;
    }
    uint32_t s = block_->out_begin + static_cast<uint32_t>(o);
    slots_[s] = v;
    present_[s] = epoch_;
    if (inst_->trace) [[unlikely]]
      trace_emit(o);
  }
  /// emit() for a number, without building a Value first.
  void emit_number(int o, double d) {
    if (!std::isfinite(d)) [[unlikely]] {
      non_finite(o, Value(d));
      return;
    }
    uint32_t s = block_->out_begin + static_cast<uint32_t>(o);
    slots_[s].set_number(d);
    present_[s] = epoch_;
    if (inst_->trace) [[unlikely]]
      trace_emit(o);
  }
  bool output_used(int o) const;
  /// Raises a fault: emitted on the block's `error` output if that is wired, otherwise
  /// recorded on the instance (and shown by `formica run`).
  void fault(std::string_view code, std::string message);

  // Parameters, configuration, state ---------------------------------------------------
  const Value& param(int i) const { return inst_->schedule->params[block_->param_begin + i]; }
  double num_param(int i) const { return param(i).as_number(); }
  template <class T>
  const T& config() const {
    return *static_cast<const T*>(block_->config);
  }
  template <class T>
  T& state() {
    return *reinterpret_cast<T*>(inst_->state + block_->state_offset);
  }
  /// Variables of the diagram the block belongs to, as of the start of the wave.
  const Value* variables() const { return inst_->variables.data() + block_->var_base; }
  Value& variable_for_update(uint32_t global_index) { return inst_->variables[global_index]; }

  // Time and events --------------------------------------------------------------------
  Instant now() const { return inst_->now; }
  /// A future event at this block (its `event` function runs and starts a wave). A zero
  /// delay means the next microstep of the same instant.
  void schedule(Time delay, Value payload = {}, uint64_t tag = 0);
  /// Starts waves at this block whenever the host posts on `channel` (only in `start`).
  void subscribe(std::string_view channel);
  /// Sends a value out of the root diagram's output (flow.output boundary blocks).
  void forward_output(const Value& v);

  ServiceHub* services() const { return inst_->services; }
  uint64_t seed() const { return inst_->seed; }
  const std::string& path() const;
  const std::string& instance_name() const { return inst_->name; }
  uint32_t block_index() const { return index_; }
  const BlockInfo& info() const { return *block_->info; }
  InstanceState& instance() { return *inst_; }

 private:
  friend class Runtime;
  // The wave loop makes one context per wave and moves it from block to block: everything
  // but the block is the same for the whole wave.
  void rebind(uint32_t block) {
    block_ = &inst_->schedule->blocks[block];
    index_ = block;
    inputs_ = input_slots_ + block_->in_begin;
  }
  uint32_t slot(int i) const { return inputs_[i]; }
  void trace_emit(int o);
  void non_finite(int o, const Value& v);

  InstanceState* inst_;
  Value* slots_;
  uint32_t* present_;
  const uint32_t* input_slots_;
  uint32_t epoch_;
  uint32_t index_ = 0;
  const CompiledBlock* block_ = nullptr;
  const uint32_t* inputs_ = nullptr;  // this block's input slots
};

}  // namespace formica
