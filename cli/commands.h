// The `formica` command's subcommands, as functions that tests can call directly.
#pragma once

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace formica::cli {

/// `formica check FILE...`: prints every diagnostic; returns 1 on any error.
int check(const std::vector<std::string>& files, bool werror, std::ostream& out);

struct RunOptions {
  std::string file;
  double duration = 10.0;
  std::string trace_path;
  std::map<std::string, std::string> params;  // name -> JSON literal
  std::vector<std::string> inputs;            // "name=JSON@t"
  bool quiet = false;
};
struct ScenarioOptions {
  std::string file;
  std::string out_dir;
  std::optional<double> duration;
  std::optional<uint64_t> seed;
  bool quiet = false;
};
/// `formica run SCENARIO --out DIR`: runs a scenario headless; writes trajectory.csv and
/// events.jsonl as it runs, summary.json and trajectory.svg at the end (docs/runs.md);
/// prints the summary. Ctrl-C stops the run and finishes it as it stands (exit 130).
int run_scenario(const ScenarioOptions& options, std::ostream& out, std::ostream& err);

/// `formica run DIAGRAM`: runs a diagram on its own and prints what its outputs produced.
int run_diagram(const RunOptions& options, std::ostream& out, std::ostream& err);

/// `formica test CASES...`: runs table-driven cases (format formica-cases/1).
int test_cases(const std::vector<std::string>& files, std::ostream& out);

/// `formica blocks [--markdown]`: the block catalog, from the descriptors.
int blocks(bool markdown, std::ostream& out);
std::string blocks_markdown();
/// `formica diagnostics [--markdown]`: every diagnostic code.
std::string diagnostics_markdown();
/// `formica dot DIAGRAM`: the compiled diagram as GraphViz DOT.
int dot(const std::string& file, std::ostream& out, std::ostream& err);

}  // namespace formica::cli
