// `formica layouts`: random layouts of the paper's formation as scenario files
// (sim/layouts.h), for `formica test` (docs/cli.md; docs/paper.md, "Layouts it was not tuned to").
#include "sim/layouts.h"

#include <filesystem>
#include <ostream>

#include "cli/commands.h"
#include "engine/core/diagnostics.h"
#include "engine/json/canonical.h"
#include "sim/run_files.h"

namespace formica::cli {

namespace fs = std::filesystem;

int layouts(const LayoutsOptions& options, std::ostream& out, std::ostream& err) {
  const fs::path dir(options.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    err << "formica layouts: cannot make " << dir.string() << ": " << ec.message() << "\n";
    return kExitFailed;
  }
  // The diagrams as the files name them: relative to the folder they are written to.
  const fs::path diagrams = fs::absolute(options.diagrams_dir);
  const fs::path from = fs::absolute(dir);
  sim::LayoutOptions lo;
  lo.leader_diagram = (diagrams / "leader.diagram.json").lexically_relative(from).generic_string();
  lo.follower_diagram =
      (diagrams / "follower.diagram.json").lexically_relative(from).generic_string();
  for (uint64_t i = 0; i < options.count; ++i) {
    const uint64_t seed = options.seed + i;
    const std::string name = "layout-" + std::to_string(seed) + ".scenario.json";
    const fs::path target = dir / name;
    Diagnostics diags;
    auto text = canonical_text(sim::random_layout(seed, lo).dump(2), target.string(), diags);
    std::string error;
    if (!text || !sim::write_file_atomically(target.string(), *text, error)) {
      err << "formica layouts: cannot write " << target.string() << ": " << error
          << format_diagnostics(diags) << "\n";
      return kExitFailed;
    }
    if (!options.quiet) out << target.string() << "\n";
  }
  return kExitOk;
}

}  // namespace formica::cli
