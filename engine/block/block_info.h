// The block descriptor: one per block type. The loader's checks, the catalog
// (`formica blocks`, docs/blocks.md) and the runtime all read from it, so what a block
// accepts and what its documentation says cannot differ.
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "engine/block/handles.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica {

class FireContext;
class SetupContext;
class PortsContext;

struct PortInfo {
  std::string name;
  Type type;
  std::string doc;
  /// A deferred input is read only at the end of the wave, in `update` (Variable.set,
  /// Wait.in, Delay.in). It is not a same-wave dependency, so it breaks cycles.
  bool deferred = false;
  /// An optional input may stay unwired; the block checks FireContext::connected().
  /// An unwired required input means the block can never fire (warning W026).
  bool optional = false;
  /// The output `error` that the registry adds to every block, last: the block's faults
  /// arrive on it when it is wired (FireContext::fault).
  bool is_fault = false;
};

/// What the engine does with a block beyond firing it.
enum class BlockRole : unsigned char {
  Ordinary,
  /// Sends what arrives to the diagram output its first parameter names (flow.notify,
  /// flow.reply): the compiler wires it there.
  Notify,
  Reply,
  /// The engine's own boundary blocks (a diagram's inputs and outputs), in no library: not
  /// the user's blocks, so never warned about as unreachable or never completing.
  Boundary,
};

struct ParamInfo {
  std::string name;
  Type type;
  Value default_value;  // nothing = required
  std::string unit;
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  // An expression (a string, or a list of them): it may read `param.X`, and catalogs and
  // editors show it as one.
  bool expression = false;
  bool required() const { return default_value.is_nothing(); }
  bool has_range() const {
    return min != -std::numeric_limits<double>::infinity() ||
           max != std::numeric_limits<double>::infinity();
  }
  std::string range_str() const;  // "[0, inf)", "(0, 1]"
};

/// When a block fires: All = every connected immediate input present (ordinary blocks,
/// Join); Any = at least one present (Merge, Variable, If/Switch feed one input anyway).
enum class FireRule : unsigned char { All, Any };

using FireFn = void (*)(FireContext&);
using EventFn = void (*)(FireContext&, const Value& payload, uint64_t tag);
/// Compile-time checks and typing, called once per block in topological order. Returns
/// false after reporting an error through the context.
using SetupFn = bool (*)(SetupContext&);
/// The arithmetic of a block whose whole behaviour is one number computed from at most two
/// numbers (a unary block gets its input twice). A result that is not finite (NaN where the
/// block has no result, such as the square root of a negative number) means that the block
/// emits nothing and raises a fault.
using NumberKernel = double (*)(double a, double b);
/// Raises the fault of a kernel block whose result was not finite.
using ExplainFn = void (*)(FireContext&, double result);
/// Ports that depend on parameters (Join's inputs, Switch's cases).
using PortsFn = void (*)(PortsContext&);

struct StateOps {
  const std::type_info* type = nullptr;  // what FireContext::state<T>() must ask for
  size_t size = 0;
  size_t align = 1;
  void (*construct)(void*) = nullptr;
  void (*destroy)(void*) = nullptr;
  /// Moves the state at `from` into the constructed state at `to` (Runtime::replace_schedule
  /// carries a block's state into a new schedule this way).
  void (*move)(void* to, void* from) = nullptr;
};

class BlockInfo {
 public:
  BlockInfo() = default;
  BlockInfo(std::string type, std::string doc) : type(std::move(type)), doc(std::move(doc)) {}

  // Ports and parameters with handles ------------------------------------------------------
  // Each handle's index must be the position it is declared at, and its C++ type must carry
  // the declared type; otherwise registration throws a descriptor error naming the block.
  // The overloads without a Type take it from the handle (double -> number, Vec2 -> vec2).
  template <HandleType T>
  BlockInfo& input(In<T> h, std::string name, Type t, std::string port_doc = {}) {
    check_handle<T>("input", h.index, inputs.size(), name, t);
    return input(std::move(name), std::move(t), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& input(In<T> h, std::string name, std::string port_doc) {
    return input(h, std::move(name), Slot<T>::type(), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& optional_input(In<T> h, std::string name, Type t, std::string port_doc = {}) {
    check_handle<T>("input", h.index, inputs.size(), name, t);
    return optional_input(std::move(name), std::move(t), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& optional_input(In<T> h, std::string name, std::string port_doc) {
    return optional_input(h, std::move(name), Slot<T>::type(), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& deferred_input(In<T> h, std::string name, Type t, std::string port_doc = {}) {
    check_handle<T>("input", h.index, inputs.size(), name, t);
    return deferred_input(std::move(name), std::move(t), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& deferred_input(In<T> h, std::string name, std::string port_doc) {
    return deferred_input(h, std::move(name), Slot<T>::type(), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& output(Out<T> h, std::string name, Type t, std::string port_doc = {}) {
    check_handle<T>("output", h.index, outputs.size(), name, t);
    return output(std::move(name), std::move(t), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& output(Out<T> h, std::string name, std::string port_doc) {
    return output(h, std::move(name), Slot<T>::type(), std::move(port_doc));
  }
  template <HandleType T>
  BlockInfo& param(Param<T> h, std::string name, Type t, Value def, std::string unit,
                   std::string param_doc) {
    check_handle<T>("parameter", h.index, params.size(), name, t);
    return param(std::move(name), std::move(t), std::move(def), std::move(unit),
                 std::move(param_doc));
  }
  template <HandleType T>
  BlockInfo& param(Param<T> h, std::string name, Value def, std::string unit,
                   std::string param_doc) {
    return param(h, std::move(name), Slot<T>::type(), std::move(def), std::move(unit),
                 std::move(param_doc));
  }

  // Ports and parameters by name only: for descriptors no fire code reads by handle (a
  // block that only forwards, tests that build a descriptor by hand).
  BlockInfo& input(std::string name, Type t, std::string port_doc = {}) {
    inputs.push_back({std::move(name), std::move(t), std::move(port_doc), false});
    return *this;
  }
  BlockInfo& deferred_input(std::string name, Type t, std::string port_doc = {}) {
    inputs.push_back({std::move(name), std::move(t), std::move(port_doc), true, true});
    return *this;
  }
  BlockInfo& optional_input(std::string name, Type t, std::string port_doc = {}) {
    inputs.push_back({std::move(name), std::move(t), std::move(port_doc), false, true});
    return *this;
  }
  BlockInfo& output(std::string name, Type t, std::string port_doc = {}) {
    outputs.push_back({std::move(name), std::move(t), std::move(port_doc), false});
    return *this;
  }
  /// A parameter with a default; pass Value() as the default to make it required.
  BlockInfo& param(std::string name, Type t, Value def, std::string unit, std::string param_doc) {
    params.push_back(
        {std::move(name), std::move(t), std::move(def), std::move(unit), std::move(param_doc)});
    return *this;
  }
  /// Range of the last parameter added (numeric parameters only).
  BlockInfo& range(double lo, double hi, bool lo_exclusive = false, bool hi_exclusive = false) {
    auto& p = params.back();
    p.min = lo;
    p.max = hi;
    p.min_exclusive = lo_exclusive;
    p.max_exclusive = hi_exclusive;
    return *this;
  }
  /// The last parameter added holds an expression, or a list of them (see ParamInfo).
  BlockInfo& expression() {
    params.back().expression = true;
    return *this;
  }
  BlockInfo& positive() { return range(0, std::numeric_limits<double>::infinity(), true); }
  BlockInfo& non_negative() { return range(0, std::numeric_limits<double>::infinity()); }

  BlockInfo& category(std::string c) {
    family = std::move(c);
    return *this;
  }
  BlockInfo& fires_on_any() {
    rule = FireRule::Any;
    return *this;
  }
  /// Keeps state across waves; the block may then break a cycle through a deferred input.
  template <class State>
  BlockInfo& state() {
    state_ops.type = &typeid(State);
    state_ops.size = sizeof(State);
    state_ops.align = alignof(State);
    state_ops.construct = [](void* p) { new (p) State(); };
    state_ops.destroy = [](void* p) { static_cast<State*>(p)->~State(); };
    state_ops.move = [](void* to, void* from) {
      *static_cast<State*>(to) = std::move(*static_cast<State*>(from));
    };
    return *this;
  }
  /// The type of the immutable configuration that setup builds (SetupContext::set_config)
  /// and fire code reads (FireContext::config): both check it.
  template <class Config>
  BlockInfo& config() {
    config_type = &typeid(Config);
    return *this;
  }
  BlockInfo& on_fire(FireFn f) {
    fire = f;
    return *this;
  }
  /// A block that is its arithmetic: it fires through `kernel` and raises `explain`'s fault
  /// when there is no finite result. The engine runs runs of such blocks in a wave without
  /// a call per block (docs/semantics.md, "Fused arithmetic"); `fire` is made from the two,
  /// so both ways give the same result.
  BlockInfo& on_number(NumberKernel k, ExplainFn e) {
    kernel = k;
    explain = e;
    fire = &fire_number_kernel;
    return *this;
  }
  BlockInfo& on_update(FireFn f) {
    update = f;
    return *this;
  }
  BlockInfo& on_start(FireFn f) {
    start = f;
    return *this;
  }
  BlockInfo& on_event(EventFn f) {
    event = f;
    return *this;
  }
  /// Called when a running diagram is replaced (Runtime::replace_schedule) and this block is
  /// kept with other parameters or port types: its state, pending events and subscriptions
  /// are carried over, then `retune` makes them fit the new parameters (a clock's next
  /// ticks, a ring buffer's size). Without it the state is kept as it is: parameters are
  /// tunable, as in Simulink.
  BlockInfo& on_retune(FireFn f) {
    retune = f;
    return *this;
  }
  /// A kept block whose parameters or port types changed starts again instead: state
  /// reset, pending events and subscriptions dropped, start run again. For blocks whose
  /// start reads its parameters to subscribe or to size its state, where no retune can
  /// keep anything (a sensor's `notify`, a radio topic, flow.latest's inputs).
  BlockInfo& restart_on_retune() {
    restarts_on_retune = true;
    return *this;
  }
  BlockInfo& on_setup(SetupFn f) {
    setup = f;
    return *this;
  }
  BlockInfo& on_ports(PortsFn f) {
    ports = f;
    return *this;
  }
  /// The parameters the ports of on_ports are made from (Join's `inputs`), for catalogs and
  /// editors (`formica blocks --json`); each must be a parameter of the block.
  BlockInfo& ports_from(std::vector<std::string> names) {
    ports_params = std::move(names);
    return *this;
  }
  BlockInfo& role(BlockRole r) {
    block_role = r;
    return *this;
  }
  /// Layout only (Comment): never compiled into the schedule.
  BlockInfo& layout_only() {
    is_layout_only = true;
    return *this;
  }

  int input_index(std::string_view name) const;
  int output_index(std::string_view name) const;
  int param_index(std::string_view name) const;

  std::string type;
  std::string doc;
  std::string family;
  std::vector<PortInfo> inputs;
  std::vector<PortInfo> outputs;
  std::vector<ParamInfo> params;
  FireRule rule = FireRule::All;
  StateOps state_ops;
  const std::type_info* config_type = nullptr;
  FireFn fire = nullptr;
  FireFn update = nullptr;
  FireFn start = nullptr;
  EventFn event = nullptr;
  FireFn retune = nullptr;
  bool restarts_on_retune = false;
  SetupFn setup = nullptr;
  PortsFn ports = nullptr;
  std::vector<std::string> ports_params;  // what `ports` reads (ports_from)
  NumberKernel kernel = nullptr;
  ExplainFn explain = nullptr;
  bool is_layout_only = false;
  BlockRole block_role = BlockRole::Ordinary;

  /// Whether the compiler wires the block's output to a diagram output (Notify, Reply).
  bool sends_to_diagram_output() const {
    return block_role == BlockRole::Notify || block_role == BlockRole::Reply;
  }

  /// The fire function of every on_number block.
  static void fire_number_kernel(FireContext& c);

 private:
  template <class T>
  void check_handle(const char* what, uint16_t index, size_t position, const std::string& name,
                    const Type& t) const {
    if (index != position)
      handle_error(what, name,
                   "has the handle index " + std::to_string(index) +
                       " but is declared at position " + std::to_string(position));
    if (!Slot<T>::carries(t))
      handle_error(
          what, name,
          std::string("is declared ") + t.str() + " but its handle reads " + Slot<T>::name);
  }
  [[noreturn]] void handle_error(const char* what, const std::string& name,
                                 const std::string& problem) const;
};

/// A descriptor's own mistake (a handle out of place, a state or config read as the wrong
/// type): a programmer error, reported with the block type, never undefined behaviour.
[[noreturn]] void descriptor_error(const std::string& block_type, const std::string& problem);

/// Every block type known to a program. Registration is explicit: one line per block, in
/// one function per family (see blocks/library.h).
class BlockRegistry {
 public:
  /// Adds a descriptor; a second descriptor with the same type name is a programmer error.
  void add(BlockInfo info);
  const BlockInfo* find(std::string_view type) const;
  std::vector<std::string> names() const;
  const std::vector<BlockInfo>& all() const { return blocks_; }

 private:
  std::vector<BlockInfo> blocks_;  // sorted by type name
};

}  // namespace formica
