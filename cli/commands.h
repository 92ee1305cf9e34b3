// The `formica` command: the command line (run_command_line, what main() calls) and each
// subcommand as a function that tests can call directly. docs/cli.md describes them.
//
//   std::ostringstream out, err;
//   int code = cli::run_command_line({"check", "diagrams/leader.diagram.json"}, out, err);
#pragma once

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"

namespace formica::cli {

/// What every subcommand exits with.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;         // a check, test or run failed
inline constexpr int kExitUsage = 2;          // bad usage: unknown option or command, bad value
inline constexpr int kExitInterrupted = 130;  // Ctrl-C (SIGINT) stopped a run

/// The whole command line, without the program name: parses it, runs the subcommand and
/// returns its exit code. Help and --version go to `out`, every error to `err`.
int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// "formica: <what>; see 'formica <command> --help'" on err (one line); returns kExitUsage.
/// An empty command points to 'formica --help'.
int usage_error(std::ostream& err, std::string_view command, std::string_view what);

/// "formica 0.1.0", and the file formats it reads.
std::string version_text();

// `formica check` --------------------------------------------------------------------------

/// What a file holds, by its "format" ("formica-scenario/1"), or by its name when it has
/// none that Formica knows (x.scenario.json, x.cases.json, anything else is a diagram).
enum class FileKind { Diagram, Scenario, Cases };
FileKind file_kind(const std::string& path);

struct CheckOptions {
  std::vector<std::string> files;
  bool werror = false;  // warnings fail the check too
  bool json = false;    // one JSON object a diagnostic, a line each, and nothing else
};
/// `formica check FILE...`: every diagnostic of each file, by its kind: a diagram; a
/// scenario and every robot's diagram with the robot's parameters; a case file and its
/// diagram. Returns kExitFailed on any error (or warning, with werror).
int check(const CheckOptions& options, std::ostream& out);
/// The diagnostics of one file, as check() finds them.
Diagnostics check_file(const std::string& path);
/// {"code", "severity", "file", "line", "column", "pointer", "block", "message", "hint"}:
/// every key always, 0 for an unknown line or column, "" for what is unknown or empty.
nlohmann::ordered_json diagnostic_json(const Diagnostic& d);

// `formica run` ----------------------------------------------------------------------------

struct RunOptions {
  std::string file;
  std::optional<double> duration;         // s; a diagram runs 10 s, a scenario its duration
  std::vector<std::string> params;        // "name=value"; for scenarios "robot.name=value"
  std::vector<std::string> inputs;        // diagrams: "name=value[@seconds]"
  std::string trace_path;                 // a record per firing output
  std::vector<std::string> trace_robots;  // scenarios: whose waves to trace (none: all)
  std::string out_dir;                    // scenarios: trajectory.csv, summary.json, ...
  std::optional<uint64_t> seed;           // scenarios: instead of the file's seed
  bool quiet = false;
};
/// `formica run FILE`: a scenario or a diagram, by file_kind(). An option that does not
/// apply to the kind of file is refused (kExitUsage), never ignored.
int run(const RunOptions& options, std::ostream& out, std::ostream& err);
/// A diagram on its own: prints what its outputs produced.
int run_diagram(const RunOptions& options, std::ostream& out, std::ostream& err);
/// A scenario, headless: writes trajectory.csv and events.jsonl as it runs, summary.json and
/// trajectory.svg at the end (docs/runs.md) when out_dir is given; prints the summary.
/// Ctrl-C stops the run and finishes it as it stands (kExitInterrupted).
int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err);

// `formica test` ---------------------------------------------------------------------------

/// `formica test CASES...`: runs table-driven cases (format formica-cases/1).
int test_cases(const std::vector<std::string>& files, std::ostream& out);

// `formica fmt` ----------------------------------------------------------------------------

struct FmtOptions {
  std::vector<std::string> files;  // "-" reads stdin and prints its canonical text
  bool check = false;              // only say which files would change
  bool to_stdout = false;          // print the canonical text instead of rewriting
};
/// `formica fmt FILE...`: rewrites each file that is not in its canonical form
/// (docs/diagram-format.md) in place, atomically, and says so ("reformatted FILE"); a file
/// already canonical is not touched. Returns kExitFailed when a file cannot be read or is
/// not JSON with a format that has a canonical form (diagnostics on err), and with check
/// when a file would change ("would reformat FILE").
int fmt(const FmtOptions& options, std::istream& in, std::ostream& out, std::ostream& err);

// `formica blocks`, `formica diagnostics` --------------------------------------------------

enum class CatalogFormat { Text, Markdown, Json };
/// `formica blocks`: the block catalog, from the descriptors.
int blocks(CatalogFormat format, std::ostream& out);
/// docs/blocks.md.
std::string blocks_markdown();
/// The whole catalog for programs (docs/cli.md): every block with its ports and
/// parameters, and the expression functions.
nlohmann::ordered_json blocks_json();

/// `formica diagnostics`: every diagnostic code, one line each; docs/diagnostics.md with
/// markdown.
int diagnostics(bool markdown, std::ostream& out);
std::string diagnostics_text();
std::string diagnostics_markdown();

// `formica dot` ----------------------------------------------------------------------------

/// `formica dot DIAGRAM`: the compiled diagram as GraphViz DOT.
int dot(const std::string& file, std::ostream& out, std::ostream& err);

}  // namespace formica::cli
