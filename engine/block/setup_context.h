// What a block sees at compile time: its resolved parameters, the types arriving at its
// inputs, and the diagram's variables. Blocks with generic ports (Calculate, Join, Merge,
// Variable) type themselves here; any block may check its parameters and build an
// immutable configuration that its fire function then reads.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/core/diagnostics.h"

namespace formica {

struct CompileNode;  // compiler internal
class Compiler;

class PortsContext {
 public:
  PortsContext(Compiler& compiler, CompileNode& node) : compiler_(compiler), node_(node) {}
  int param_index(std::string_view name) const;
  const Value& param(int i) const;
  const Value& param(std::string_view name) const { return param(param_index(name)); }
  SourceLoc param_loc(int i) const;
  void add_input(std::string name, Type t, std::string doc = {}, bool deferred = false);
  void add_output(std::string name, Type t, std::string doc = {});
  void error(std::string_view code, std::string message, std::string hint = {},
             const SourceLoc* at = nullptr);

 private:
  Compiler& compiler_;
  CompileNode& node_;
};

class SetupContext {
 public:
  SetupContext(Compiler& compiler, CompileNode& node) : compiler_(compiler), node_(node) {}

  const std::string& path() const;
  SourceLoc loc() const;

  int param_index(std::string_view name) const;
  const Value& param(int i) const;
  const Value& param(std::string_view name) const { return param(param_index(name)); }
  /// Given in the file (or through a "$ref"), rather than the default.
  bool param_given(int i) const;
  SourceLoc param_loc(int i) const;

  int input_count() const;
  const PortInfo& input(int i) const;
  bool connected(int i) const;
  /// The type arriving at input i: the producer's output type when connected (immediate
  /// inputs only; deferred ones are checked after setup), else the declared type.
  const Type& input_type(int i) const;
  void set_input_type(int i, Type t);
  int output_count() const;
  const PortInfo& output(int o) const;
  void set_output_type(int o, Type t);

  /// Variables of the diagram the block belongs to.
  int variable_index(std::string_view name) const;  // local index, or -1
  const Type& variable_type(int local) const;
  std::vector<std::string> variable_names() const;
  std::vector<std::pair<std::string, Type>> variables() const;
  /// Global index of a local variable (what update functions write).
  uint32_t variable_global(int local) const;

  template <class T>
  void set_config(T config) {
    set_config_ptr(std::make_shared<const T>(std::move(config)));
  }

  void error(std::string_view code, std::string message, std::string hint = {},
             const SourceLoc* at = nullptr);
  Diagnostics& diagnostics();

 private:
  void set_config_ptr(std::shared_ptr<const void> p);
  Compiler& compiler_;
  CompileNode& node_;
};

}  // namespace formica
