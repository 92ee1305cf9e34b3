// `formica dot`: the compiled diagram as GraphViz DOT.
#include <ostream>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/compile/compiler.h"

namespace formica::cli {

int dot(const std::string& file, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  auto schedule = compile_file(file, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!schedule) return kExitFailed;
  out << schedule_to_dot(*schedule);
  return kExitOk;
}

}  // namespace formica::cli
