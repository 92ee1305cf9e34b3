// `formica test`: table-driven case files, one line a case, and a count at the end.
#include <ostream>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/run/cases.h"

namespace formica::cli {

int test_cases(const std::vector<std::string>& files, std::ostream& out) {
  size_t passed = 0;
  size_t failed = 0;
  bool errors = false;
  for (const auto& file : files) {
    Diagnostics diags;
    auto results = run_case_file(file, standard_library(), diags);
    out << format_diagnostics(diags);
    errors = errors || diags.has_errors();
    for (const auto& r : results) {
      out << (r.passed ? "pass  " : "FAIL  ") << file << ": " << r.name << "\n";
      for (const auto& f : r.failures) out << "        " << f << "\n";
      (r.passed ? passed : failed)++;
    }
  }
  out << passed << " passed, " << failed << " failed\n";
  return failed > 0 || errors ? kExitFailed : kExitOk;
}

}  // namespace formica::cli
