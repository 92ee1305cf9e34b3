// What a block sees while it fires: its inputs, outputs, parameters, configuration, state
// and a few services of the runtime. Everything here is an index into arrays resolved at
// compile time; nothing looks up a name.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "engine/block/handles.h"
#include "engine/compile/schedule.h"
#include "engine/core/check.h"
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

  // Inputs, by handle ------------------------------------------------------------------
  template <class T>
  bool connected(In<T> h) const {
    return connected(h.index);
  }
  /// Present in this wave (a connected input whose producer emitted).
  template <class T>
  bool has(In<T> h) const {
    return has(h.index);
  }
  /// The input's value, as the handle's type. Only for an input that is present: a block
  /// that fires on all its inputs has them all; one that fires on any checks has() first.
  template <class T>
  decltype(auto) operator[](In<T> h) const {
    FORMICA_ASSERT(has(h.index), "an input read in a wave where it is absent");
    return Slot<T>::read(in(h.index));
  }
  /// The inputs made in on_ports: how many, which are present, and item i.
  int size(InputArray) const { return block_->in_count - block_->dynamic_in; }
  bool has(InputArray, int i) const { return has(block_->dynamic_in + i); }
  const Value& at([[maybe_unused]] InputArray a, int i) const {
    FORMICA_ASSERT(i >= 0 && i < size(a), "an input array read past its end");
    return in(block_->dynamic_in + i);
  }

  // Outputs, by handle -----------------------------------------------------------------
  /// Sends a value. The engine guarantees that no NaN or infinity travels on a wire: a
  /// non-finite number (or a record or list holding one) is not sent, and the block raises
  /// the fault "value.non_finite" instead.
  void emit(Out<double> h, double d) { emit_number(h.index, d); }
  void emit(Out<Value> h, Value&& v) { emit(h.index, std::move(v)); }
  void emit(Out<Value> h, const Value& v) { emit(h.index, v); }
  template <class T>
  void emit(Out<T> h, const std::type_identity_t<T>& v) {
    if constexpr (requires { Slot<T>::write(v); }) {
      emit(h.index, Slot<T>::write(v));
    } else {
      emit(h.index, Value(v));
    }
  }
  /// The outputs made in on_ports; item i.
  int size(OutputArray) const { return block_->dynamic_out_count; }
  void emit([[maybe_unused]] OutputArray a, int i, const Value& v) {
    FORMICA_ASSERT(i >= 0 && i < size(a), "an output array written past its end");
    emit(block_->dynamic_out + i, v);
  }
  template <class T>
  bool output_used(Out<T> h) const {
    return output_used(h.index);
  }
  /// Raises a fault: emitted on the block's `error` output if that is wired, otherwise
  /// recorded on the instance (and shown by `formica run`).
  void fault(std::string_view code, std::string message);
  /// Every present input is finite; otherwise raises `code` naming the first that is not
  /// and returns false. The engine never sends a non-finite value, so blocks call this only
  /// as an assertion in checked builds (blocks/block_util.h).
  bool inputs_finite(std::string_view code);

  // Parameters, configuration, state ---------------------------------------------------
  template <class T>
  decltype(auto) operator[](Param<T> h) const {
    return Slot<T>::read(param(h.index));
  }
  /// The configuration setup built; T must be the type the descriptor declares (config<T>).
  template <class T>
  const T& config() const {
    const std::type_info* declared = block_->info->config_type;
    if (declared != &typeid(T) && (!declared || *declared != typeid(T))) [[unlikely]]
      type_mismatch("config", declared, typeid(T));
    return *static_cast<const T*>(block_->config);
  }
  /// The block's state in this instance; T must be the type the descriptor declares.
  template <class T>
  T& state() {
    const std::type_info* declared = block_->info->state_ops.type;
    if (declared != &typeid(T) && (!declared || *declared != typeid(T))) [[unlikely]]
      type_mismatch("state", declared, typeid(T));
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
  friend class BlockInfo;    // fire_number_kernel reads its two inputs by position
  friend struct BlockProbe;  // tests/engine: a descriptor's fire code run by hand

  // Positions: the engine's own view, which blocks reach only through handles.
  int input_count() const { return block_->in_count; }
  bool connected(int i) const { return slot(i) != kNoSlot; }
  bool has(int i) const {
    uint32_t s = slot(i);
    return s != kNoSlot && present_[s] == epoch_;
  }
  const Value& in(int i) const { return slots_[slot(i)]; }
  double num(int i) const { return in(i).as_number(); }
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
  const Value& param(int i) const { return inst_->schedule->params[block_->param_begin + i]; }
  [[noreturn, gnu::cold]] void type_mismatch(const char* what, const std::type_info* declared,
                                             const std::type_info& asked) const;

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
