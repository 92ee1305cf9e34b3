// A VPL program turned into Formica diagram files (docs/vpl-import.md): one per activity,
// the root as the project's diagram and each custom activity as a sub-diagram, with the
// service adapters they use.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "vpl/model.h"

namespace formica::vpl {

/// What the report says of one thing the importer could not map, or mapped differently.
struct ImportNote {
  std::string kind;  // "unsupported", "semantics", "dropped"
  std::string diagram;
  std::string block;
  std::string message;
};

struct TranslatedDiagram {
  std::string file;  // relative to the output folder: "DriveInArcs.diagram.json"
  nlohmann::ordered_json json;
  size_t blocks = 0, wires = 0;
};

struct Translation {
  std::vector<TranslatedDiagram> diagrams;  // the root first
  std::vector<ImportNote> notes;
  std::vector<std::string> contracts;  // every service contract the program uses
  bool drives_robot = false;
};

/// The diagrams of a program. `name` is the root diagram's name (the project's). Problems
/// that make a part impossible to translate are diagnostics in `xml`'s file (E308, E309,
/// W310); what can be translated still is.
Translation translate(const Program& program, const XmlFile& xml, const std::string& name,
                      Diagnostics& diags);

/// A VPL expression in Formica's syntax: state variables named bare become `state.X`,
/// VPL's enumeration constants their strings, and a variable in `fresh` (just stored by a
/// Set whose record is the message) `value.X`. Text inside string literals is kept.
std::string rewrite_expression(std::string_view expression,
                               const std::vector<std::string>& state_names,
                               const std::vector<std::string>& fresh = {});

/// A VPL CLR type name as a Formica type ("System.Double" is "number", "System.Int32[]" is
/// "list<int>"); "" when there is none.
std::string formica_type(std::string_view clr_type);

}  // namespace formica::vpl
