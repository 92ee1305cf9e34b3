// What a project file is and what the checker says of it: shared by `formica check` and by
// the studio's project view, so that both report the same diagnostics for the same file.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "engine/compile/schedule.h"
#include "engine/core/diagnostics.h"
#include "engine/load/diagram_spec.h"

namespace formica::sim {

/// What a file holds, by its "format" ("formica-scenario/1"), or by its name when it has
/// none that Formica knows (x.scenario.json, x.cases.json, anything else is a diagram).
enum class FileKind { Diagram, Scenario, Cases };
FileKind file_kind(const std::string& path);
/// The same for text as if it were the file at `path`.
FileKind file_kind_of_text(std::string_view text, const std::string& path);
/// "diagram", "scenario" or "cases".
const char* to_string(FileKind kind);

/// Every diagnostic of one file, by its kind: a diagram; a scenario and every robot's
/// diagram with the robot's parameters (what a run would say, without the run); a case file
/// and its diagram.
Diagnostics check_file(const std::string& path);

/// What check_text found: the diagnostics and, for a diagram, its spec (when the text loads
/// as a diagram) and its schedule (when it compiles without errors).
struct TextCheck {
  Diagnostics diags;
  std::optional<DiagramSpec> diagram;
  std::shared_ptr<const Schedule> schedule;
};
/// The check of check_file on `text` as if it were the file at `path` (which need not
/// exist): the same codes, positions and pointers; sub-diagrams, a scenario's robot
/// diagrams and a case file's diagram resolve beside `path`. check_file reads the file and
/// calls this.
TextCheck check_text(std::string_view text, const std::string& path);

/// {"code", "severity", "file", "line", "column", "pointer", "block", "message", "hint"}:
/// every key always, 0 for an unknown line or column, "" for what is unknown or empty; and
/// "expr_column" (1-based, inside the expression's text) for a diagnostic of an expression
/// when the engine knows where in it the problem is.
nlohmann::ordered_json diagnostic_json(const Diagnostic& d);

}  // namespace formica::sim
