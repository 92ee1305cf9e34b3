// `formica import-vpl`: a Microsoft Robotics Developer Studio VPL project as Formica files
// (docs/vpl-import.md).
//
//   Diagnostics diags;
//   if (auto p = vpl::import_project("Lab4-DrawSquare", diags)) {
//     for (const auto& [path, text] : p->files) write(out / path, text);  // canonical form
//   }
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/diagnostics.h"
#include "vpl/source.h"

namespace formica::vpl {

struct ImportedProject {
  std::string name;    // the project's: its .mvpl file's stem, or its folder's name
  std::string source;  // the diagram file read
  /// Relative path -> canonical text: NAME.diagram.json first, a sub-diagram per custom
  /// activity, the adapters in vpl/, NAME.scenario.json when it drives a robot, and
  /// import-report.json.
  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::ordered_json report;
};

/// One project: a `.mvpl` file, a `Diagrams.xml.compressed` / `Dataflow.xml.compressed` file,
/// or a folder holding them. Coded diagnostics (E300-E312, W310, W311) for what cannot be
/// read; nullopt when nothing can be imported.
std::optional<ImportedProject> import_project(const std::string& source, Diagnostics& diags,
                                              const Limits& limits = {});

/// The same for a diagram file's bytes in memory (the fuzz target's and the tests' entry):
/// a gzip stream when they start with 1f 8b, else the XML itself. `name` is the project's
/// name and the file the diagnostics name; E303 past limits.max_file_bytes.
std::optional<ImportedProject> import_bytes(std::string_view bytes, const std::string& name,
                                            Diagnostics& diags, const Limits& limits = {});

/// The report's summary for people: diagrams, blocks, wires, and what could not be mapped.
std::string report_text(const nlohmann::ordered_json& report);

}  // namespace formica::vpl
