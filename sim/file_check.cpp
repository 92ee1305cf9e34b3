#include "sim/file_check.h"

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/json/json_source.h"
#include "engine/run/cases.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::sim {

FileKind file_kind(const std::string& path) {
  Diagnostics ignored;  // a file that does not read is reported by the loader of its kind
  if (auto doc = read_json_file(path, ignored, {}, JsonTree::Skip)) {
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
  switch (file_kind(path)) {
    case FileKind::Diagram:
      compile_file(path, standard_library(), diags);
      break;
    case FileKind::Scenario: {
      // The runner compiles the robots' diagrams with their parameters and checks the
      // outputs it reads (E109, E110, W111): what `formica run` would say, without the run.
      auto spec = load_scenario_file(path, diags);
      if (spec && !diags.has_errors()) ScenarioRunner runner(*spec, standard_library(), diags);
      break;
    }
    case FileKind::Cases:
      check_case_file(path, standard_library(), diags);
      break;
  }
  return diags;
}

nlohmann::ordered_json diagnostic_json(const Diagnostic& d) {
  return {{"code", d.code},         {"severity", severity_name(d.severity)},
          {"file", d.loc.file},     {"line", d.loc.line},
          {"column", d.loc.column}, {"pointer", d.loc.pointer},
          {"block", d.block},       {"message", d.message},
          {"hint", d.hint}};
}

}  // namespace formica::sim
