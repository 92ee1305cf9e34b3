// `formica import-vpl`: MRDS VPL projects as Formica files (vpl/import.h).
#include <filesystem>
#include <ostream>

#include "cli/commands.h"
#include "sim/run_files.h"
#include "vpl/import.h"

namespace formica::cli {
namespace {

namespace fs = std::filesystem;

// Writes a project's files under dir (atomically, folders made as needed).
bool write_project(const vpl::ImportedProject& p, const fs::path& dir, std::ostream& err) {
  for (const auto& [path, text] : p.files) {
    fs::path target = dir / path;
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    std::string error;
    if (ec || !sim::write_file_atomically(target.string(), text, error)) {
      err << "formica import-vpl: cannot write " << target.string() << ": "
          << (ec ? ec.message() : error) << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace

int import_vpl(const ImportVplOptions& options, std::ostream& out, std::ostream& err) {
  bool ok = true;
  bool several = options.sources.size() > 1;
  for (const auto& source : options.sources) {
    Diagnostics diags;
    auto project = vpl::import_project(source, diags);
    if (!diags.items().empty()) err << format_diagnostics(diags);
    if (!project || diags.has_errors()) {
      ok = false;
      continue;
    }
    fs::path dir = several ? fs::path(options.out_dir) / project->name : fs::path(options.out_dir);
    if (!write_project(*project, dir, err)) {
      ok = false;
      continue;
    }
    if (options.json) {
      out << project->report.dump(2) << "\n";
    } else {
      out << vpl::report_text(project->report) << "  written to " << dir.string() << "\n";
    }
  }
  return ok ? kExitOk : kExitFailed;
}

}  // namespace formica::cli
