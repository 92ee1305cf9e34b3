// Loading diagram files (format formica-diagram/1) into a DiagramSpec. Every problem is
// reported with file:line:column, and loading goes on past errors to find the rest.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "engine/core/diagnostics.h"
#include "engine/core/ids.h"
#include "engine/json/json_source.h"
#include "engine/load/diagram_spec.h"

namespace formica {

/// The keys each object of a diagram file may have: the loader reports any other as E009,
/// and `formica schema` (cli/schema.cpp) allows exactly these, so the two cannot differ.
inline constexpr std::string_view kDiagramKeys[] = {
    "format", "name", "doc", "params", "inputs", "outputs", "variables", "blocks", "wires", "view"};
inline constexpr std::string_view kBlockKeys[] = {"id", "type", "doc", "params"};
inline constexpr std::string_view kWireKeys[] = {"from", "to", "doc"};
/// A declaration in "params" (with its "default"), "inputs" and "outputs", "variables"
/// (with its "initial").
inline constexpr std::string_view kParamDeclKeys[] = {"type", "doc", "unit",
                                                      "min",  "max", "default"};
inline constexpr std::string_view kPortDeclKeys[] = {"type", "doc", "unit", "min", "max"};
inline constexpr std::string_view kVariableDeclKeys[] = {"type", "doc", "unit",
                                                         "min",  "max", "initial"};

/// The most blocks (E016) and wires (E017) one diagram file may hold: past either, neither
/// its blocks nor its wires are read, so that a generated monster costs a diagnostic, not
/// the memory of its blocks. With E006 (64 MiB), E005 (depth) and E015 (string length) they
/// bound what loading a file costs.
inline constexpr size_t kMaxBlocksPerFile = 200'000;
inline constexpr size_t kMaxWiresPerFile = 400'000;

/// Reads and parses a diagram file. Returns nothing only when the file is not a readable
/// JSON object; otherwise a spec is returned even with errors (check diags).
std::optional<DiagramSpec> load_diagram_file(const std::string& path, Diagnostics& diags);
std::optional<DiagramSpec> load_diagram_text(std::string_view text, const std::string& file,
                                             Diagnostics& diags);
/// Builds a spec from a parsed document (scenario files embed or reference diagrams).
std::optional<DiagramSpec> diagram_from_json(const JsonDocument& doc, std::string_view base_pointer,
                                             Diagnostics& diags);

/// A JSON literal as a value: integers stay int, other numbers are number, arrays are lists
/// (numbers widen when mixed), objects are anonymous records. Null has no value: nullopt.
std::optional<Value> value_from_json(const nlohmann::ordered_json& j);
nlohmann::ordered_json value_to_json(const Value& v);

/// "a.b" -> {a, b}, "a.b.c.d" -> {a, b, {c, d}} (a field path); false when a part is not
/// an id (engine/core/ids.h). Which side of a wire may name a field is the loader's rule.
bool parse_endpoint(std::string_view text, Endpoint& out);
/// The end as written: endpoint_text of what parse_endpoint made is the text it read.
std::string endpoint_text(const Endpoint& e);

}  // namespace formica
