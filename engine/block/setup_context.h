// What a block sees at compile time: its resolved parameters, the types arriving at its
// inputs, and the diagram's variables. Blocks with generic ports (Calculate, Join, Merge,
// Variable) type themselves here; any block may check its parameters and build an
// immutable configuration that its fire function then reads.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/block/handles.h"
#include "engine/core/diagnostics.h"
#include "engine/expr/expr.h"

namespace formica {

struct CompileNode;  // compiler internal
class Compiler;

class PortsContext {
 public:
  PortsContext(Compiler& compiler, CompileNode& node) : compiler_(compiler), node_(node) {}
  template <class T>
  decltype(auto) operator[](Param<T> h) const {
    return Slot<T>::read(param(h.index));
  }
  template <class T>
  SourceLoc param_loc(Param<T> h) const {
    return param_loc(h.index);
  }
  void add_input(std::string name, Type t, std::string doc = {}, bool deferred = false);
  void add_output(std::string name, Type t, std::string doc = {});
  void error(std::string_view code, std::string message, std::string hint = {},
             const SourceLoc* at = nullptr);

 private:
  const Value& param(int i) const;
  SourceLoc param_loc(int i) const;
  Compiler& compiler_;
  CompileNode& node_;
};

class SetupContext {
 public:
  SetupContext(Compiler& compiler, CompileNode& node) : compiler_(compiler), node_(node) {}

  const std::string& path() const;
  SourceLoc loc() const;
  /// Compiled to run rather than only to be checked (CompileOptions::for_running).
  bool for_running() const;

  // Parameters and ports, by handle ------------------------------------------------------
  template <class T>
  decltype(auto) operator[](Param<T> h) const {
    return Slot<T>::read(param(h.index));
  }
  /// Given in the file (or through a "$ref"), rather than the default.
  template <class T>
  bool given(Param<T> h) const {
    return param_given(h.index);
  }
  template <class T>
  SourceLoc param_loc(Param<T> h) const {
    return param_loc(h.index);
  }
  template <class T>
  bool connected(In<T> h) const {
    return connected(h.index);
  }
  /// The type arriving at an input: the producer's output type when connected (immediate
  /// inputs only; deferred ones are checked after setup), else the declared type.
  template <class T>
  const Type& input_type(In<T> h) const {
    return input_type(h.index);
  }
  /// Generic ports (Value handles) take their type at setup; typed handles have theirs.
  void set_input_type(In<Value> h, Type t) { set_input_type(h.index, std::move(t)); }
  void set_output_type(Out<Value> h, Type t) { set_output_type(h.index, std::move(t)); }

  /// The ports made in on_ports: how many, and item i's port, connection and types.
  int size(InputArray) const;
  const PortInfo& port(InputArray, int i) const;
  bool connected(InputArray, int i) const;
  const Type& input_type(InputArray, int i) const;
  int size(OutputArray) const;
  void set_output_type(OutputArray, int i, Type t);

  /// Variables of the diagram the block belongs to.
  int variable_index(std::string_view name) const;  // local index, or -1
  const Type& variable_type(int local) const;
  std::vector<std::string> variable_names() const;
  std::vector<std::pair<std::string, Type>> variables() const;
  /// Global index of a local variable (what update functions write).
  uint32_t variable_global(int local) const;
  /// What an expression at this block may read: `value` of the given type, the diagram's
  /// variables (state.X) and its parameters with this use's values (param.X).
  expr::Scope expression_scope(const Type& value_type) const;

  /// The block's immutable configuration; T must be the type the descriptor declares.
  template <class T>
  void set_config(T config) {
    set_config_ptr(std::make_shared<const T>(std::move(config)), typeid(T));
  }

  void error(std::string_view code, std::string message, std::string hint = {},
             const SourceLoc* at = nullptr);
  /// The same with a hint made only if the diagnostic is kept (Diagnostics::add): for one
  /// that searches names, as a did_you_mean over the diagram's variables does.
  template <MakesHint MakeHint>
  void error(std::string_view code, std::string message, MakeHint&& make_hint,
             const SourceLoc* at = nullptr) {
    diagnostics().add(code, at ? *at : loc(), std::move(message), make_hint, path());
  }
  Diagnostics& diagnostics();

 private:
  // Positions: the compiler's own view, which blocks reach only through handles.
  const Value& param(int i) const;
  bool param_given(int i) const;
  SourceLoc param_loc(int i) const;
  int input_count() const;
  const PortInfo& input(int i) const;
  bool connected(int i) const;
  const Type& input_type(int i) const;
  void set_input_type(int i, Type t);
  int output_count() const;
  const PortInfo& output(int o) const;
  void set_output_type(int o, Type t);
  void set_config_ptr(std::shared_ptr<const void> p, const std::type_info& type);
  Compiler& compiler_;
  CompileNode& node_;
};

}  // namespace formica
