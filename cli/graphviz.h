// Running Graphviz's `dot` program on DOT text: how `formica graph` makes SVG and PNG.
//
//   GraphvizRun r = run_graphviz(dot_text, {"-Tsvg"});
//   if (r.missing) ...;  // no `dot` on the PATH
#pragma once

#include <string>
#include <vector>

namespace formica::cli {

struct GraphvizRun {
  bool ok = false;       // dot ran and exited 0
  bool missing = false;  // there is no `dot` program to run
  std::string output;    // what it wrote on stdout (binary for png)
  std::string error;     // its stderr, or why it could not run
};

/// Runs `dot ARGS...` (found on the PATH) with `dot_text` on its stdin.
GraphvizRun run_graphviz(const std::string& dot_text, const std::vector<std::string>& args);

}  // namespace formica::cli
