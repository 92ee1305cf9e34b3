// DiagramSpec: a diagram file as parsed, with positions, and no behaviour (stage 1 of 3:
// parse -> DiagramSpec, compile -> Schedule, run -> instance state). Positions are SourceRefs
// into the file's position index, resolved only for the diagnostics that are made.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica {

/// A block parameter as written: a literal, or a "$name" reference to a diagram parameter.
struct ParamSpec {
  std::string name;
  Value literal;          // when not a reference
  std::string reference;  // "L" for "$L"
  SourceRef loc;
  bool is_reference() const { return !reference.empty(); }
};

struct BlockSpec {
  std::string id;
  std::string type;
  std::string doc;
  std::vector<ParamSpec> params;
  SourceRef loc;       // the block object
  SourceRef type_loc;  // its "type" value
};

/// One end of a wire: "block.port", and on a wire's "from" end a field path of the record
/// the port carries: "law.out.left" is {law, out, {left}}.
struct Endpoint {
  std::string block;  // "inputs"/"outputs" for the diagram's own interface
  std::string port;
  std::vector<std::string> fields;  // "from" ends only; empty for the whole value
};

struct WireSpec {
  Endpoint from;
  Endpoint to;
  SourceRef from_loc;
  SourceRef to_loc;
};

/// A declared parameter, input, output or variable of a diagram.
struct DeclSpec {
  std::string name;
  Type type;
  Value value;  // default of a parameter, initial value of a variable
  std::string unit;
  std::string doc;
  SourceRef loc;
};

struct DiagramSpec {
  std::string format;
  std::string name;
  std::string doc;
  std::string file;  // path as loaded; sub-diagram types resolve relative to it
  std::vector<DeclSpec> params;
  std::vector<DeclSpec> inputs;
  std::vector<DeclSpec> outputs;
  std::vector<DeclSpec> variables;
  std::vector<BlockSpec> blocks;
  std::vector<WireSpec> wires;
  std::map<std::string, std::pair<double, double>> view;  // layout only
  SourceRef loc;

  const BlockSpec* find_block(std::string_view id) const;
  const DeclSpec* find_param(std::string_view n) const;
};

inline constexpr const char* kDiagramFormat = "formica-diagram/1";
inline constexpr const char* kInputsId = "inputs";
inline constexpr const char* kOutputsId = "outputs";

}  // namespace formica
