// What a project file is and what the checker says of it: shared by `formica check` and by
// the studio's project view, so that both report the same diagnostics for the same file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/core/diagnostics.h"

namespace formica::sim {

/// What a file holds, by its "format" ("formica-scenario/1"), or by its name when it has
/// none that Formica knows (x.scenario.json, x.cases.json, anything else is a diagram).
enum class FileKind { Diagram, Scenario, Cases };
FileKind file_kind(const std::string& path);
/// "diagram", "scenario" or "cases".
const char* to_string(FileKind kind);

/// Every diagnostic of one file, by its kind: a diagram; a scenario and every robot's
/// diagram with the robot's parameters (what a run would say, without the run); a case file
/// and its diagram.
Diagnostics check_file(const std::string& path);

/// {"code", "severity", "file", "line", "column", "pointer", "block", "message", "hint"}:
/// every key always, 0 for an unknown line or column, "" for what is unknown or empty.
nlohmann::ordered_json diagnostic_json(const Diagnostic& d);

}  // namespace formica::sim
