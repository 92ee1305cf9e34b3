// `formica check`: each file by its kind, with every diagnostic, for people or as JSON lines.
#include <ostream>

#include "cli/commands.h"

namespace formica::cli {

int check(const CheckOptions& options, std::ostream& out) {
  size_t errors = 0;
  size_t warnings = 0;
  for (const auto& file : options.files) {
    Diagnostics diags = check_file(file);
    errors += diags.error_count();
    warnings += diags.warning_count();
    if (options.json) {
      for (const auto& d : diags.items()) out << diagnostic_json(d).dump() << "\n";
      continue;
    }
    out << format_diagnostics(diags);
    if (!diags.has_errors() && diags.warning_count() == 0) out << file << ": ok\n";
  }
  if (!options.json) {
    out << options.files.size() << (options.files.size() == 1 ? " file" : " files")
        << " checked: " << errors << (errors == 1 ? " error, " : " errors, ") << warnings
        << (warnings == 1 ? " warning\n" : " warnings\n");
  }
  return errors > 0 || (options.werror && warnings > 0) ? kExitFailed : kExitOk;
}

}  // namespace formica::cli
