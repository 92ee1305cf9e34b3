#include "sim/file_check.h"

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/json/json_source.h"
#include "engine/load/loader.h"
#include "engine/run/cases.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::sim {

FileKind file_kind(const std::string& path) {
  Diagnostics ignored;  // a file that does not read is reported by the loader of its kind
  auto text = read_json_text(path, ignored);
  return file_kind_of_text(text ? std::string_view(*text) : std::string_view(), path);
}

FileKind file_kind_of_text(std::string_view text, const std::string& path) {
  Diagnostics ignored;  // text that does not parse is reported by the loader of its kind
  if (auto doc = parse_json(text, path, ignored, {}, JsonTree::Skip)) {
    JsonNode root = doc->node();
    auto format = root.is_object() ? root.find("format") : std::nullopt;
    if (format && format->is_string()) {
      // Any version: the loader says what it makes of a version it does not read (E003).
      std::string_view tag = format->string();
      if (tag.starts_with("formica-scenario/")) return FileKind::Scenario;
      if (tag.starts_with("formica-cases/")) return FileKind::Cases;
      if (tag.starts_with("formica-diagram/")) return FileKind::Diagram;
    }
  }
  if (path.ends_with(".scenario.json")) return FileKind::Scenario;
  if (path.ends_with(".cases.json")) return FileKind::Cases;
  return FileKind::Diagram;
}

const char* to_string(FileKind kind) {
  switch (kind) {
    case FileKind::Diagram:
      return "diagram";
    case FileKind::Scenario:
      return "scenario";
    case FileKind::Cases:
      return "cases";
  }
  return "diagram";
}

Diagnostics check_file(const std::string& path) {
  Diagnostics diags;
  auto text = read_json_text(path, diags);  // E007, E006
  if (text) diags.append(check_text(*text, path).diags);
  return diags;
}

TextCheck check_text(std::string_view text, const std::string& path) {
  TextCheck result;
  Diagnostics& diags = result.diags;
  switch (file_kind_of_text(text, path)) {
    case FileKind::Diagram:
      result.diagram = load_diagram_text(text, path, diags);
      if (result.diagram) result.schedule = compile(*result.diagram, standard_library(), diags);
      if (diags.has_errors()) result.schedule = nullptr;
      break;
    case FileKind::Scenario: {
      // The runner compiles the robots' diagrams with their parameters and checks the
      // outputs it reads (E109, E110, W111): what `formica run` would say, without the run.
      auto spec = load_scenario_text(text, path, diags);
      if (spec && !diags.has_errors()) ScenarioRunner runner(*spec, standard_library(), diags);
      break;
    }
    case FileKind::Cases:
      check_case_text(text, path, standard_library(), diags);
      break;
  }
  return result;
}

nlohmann::ordered_json diagnostic_json(const Diagnostic& d) {
  nlohmann::ordered_json j = {{"code", d.code},         {"severity", severity_name(d.severity)},
                              {"file", d.loc.file},     {"line", d.loc.line},
                              {"column", d.loc.column}, {"pointer", d.loc.pointer},
                              {"block", d.block},       {"message", d.message},
                              {"hint", d.hint}};
  if (d.expr_column > 0) j["expr_column"] = d.expr_column;
  return j;
}

}  // namespace formica::sim
