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
#include "sim/catalog.h"
#include "sim/file_check.h"

namespace formica::sim {
struct ScenarioSpec;
}

namespace formica::cli {

/// What every subcommand exits with.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;         // a check, test or run failed
inline constexpr int kExitUsage = 2;          // bad usage: unknown option or command, bad value
inline constexpr int kExitInterrupted = 130;  // Ctrl-C (SIGINT) stopped a run
inline constexpr int kExitTerminated = 143;   // SIGTERM stopped a run

/// The whole command line, without the program name: parses it, runs the subcommand and
/// returns its exit code. Help and --version go to `out`, every error to `err`.
int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// "formica: <what>; see 'formica <command> --help'" on err (one line); returns kExitUsage.
/// An empty command points to 'formica --help'.
int usage_error(std::ostream& err, std::string_view command, std::string_view what);

/// "formica 0.1.0", and the file formats it reads.
std::string version_text();

// `formica check` --------------------------------------------------------------------------

// What a file is and what the checker says of it (sim/file_check.h), under the names the
// subcommands have always used.
using sim::check_file;
using sim::diagnostic_json;
using sim::file_kind;
using sim::FileKind;

struct CheckOptions {
  std::vector<std::string> files;
  bool werror = false;  // warnings fail the check too
  bool json = false;    // one JSON object a diagnostic, a line each, and nothing else
};
/// `formica check FILE...`: every diagnostic of each file, by its kind: a diagram; a
/// scenario and every robot's diagram with the robot's parameters; a case file and its
/// diagram. Returns kExitFailed on any error (or warning, with werror).
int check(const CheckOptions& options, std::ostream& out);

// `formica run` ----------------------------------------------------------------------------

struct RunOptions {
  std::string file;
  std::optional<double> duration;         // s; a diagram runs 10 s, a scenario its duration
  std::vector<std::string> params;        // "name=value"; for scenarios "robot.name=value"
  std::vector<std::string> inputs;        // diagrams: "name=value[@seconds]"
  std::string inputs_file;                // diagrams: JSON lines of inputs and prompt answers
  std::string trace_path;                 // a record per firing output
  std::vector<std::string> trace_robots;  // scenarios: whose waves to trace (none: all)
  std::string out_dir;                    // scenarios: trajectory.csv, summary.json, ...
  std::optional<uint64_t> seed;           // scenarios: instead of the file's seed
  bool quiet = false;                     // nothing but errors
  bool verbose = false;                   // what was loaded, events as they happen, files
  std::optional<bool> progress;           // scenarios: the progress line; unset: if err is a
                                          // terminal (std::cerr on a tty)
  std::vector<std::string> record;        // scenarios, with out_dir: "laser" (laser.jsonl)
  bool report = true;                     // scenarios, with out_dir: report.html (cli/report.h)
  size_t report_rows = 200000;            // at most this many trajectory rows in report.html
};
/// `formica run FILE`: a scenario or a diagram, by file_kind(). An option that does not
/// apply to the kind of file is refused (kExitUsage), never ignored.
int run(const RunOptions& options, std::ostream& out, std::ostream& err);
/// A diagram on its own: prints what its outputs produced.
int run_diagram(const RunOptions& options, std::ostream& out, std::ostream& err);
/// A scenario, headless: writes trajectory.csv and events.jsonl as it runs, summary.json and
/// trajectory.svg at the end (docs/runs.md) when out_dir is given; prints the summary.
/// SIGINT or SIGTERM stops the run at a wave boundary and finishes it as it stands
/// (kExitInterrupted, kExitTerminated).
int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err);

/// Applies `formica run`'s scenario --param overrides ("robot.name=value") to the robots'
/// parameters, each checked against the robot's diagram; false with the reason in `why`.
bool apply_scenario_params(sim::ScenarioSpec& spec, const std::vector<std::string>& params,
                           std::string& why);

// `formica replay` -------------------------------------------------------------------------

struct ReplayOptions {
  std::string run_dir;  // a folder `formica run --out` (or the studio) wrote
  std::string out_dir;  // the replay's own files, if given
  bool quiet = false;   // nothing on stdout: the exit code says it
};
/// `formica replay RUN_DIR`: runs the scenario of RUN_DIR/run.json again, headless, with its
/// overrides and RUN_DIR/inputs.jsonl given back at their exact times, to the duration the
/// run reached, and compares the trajectory and world hashes with RUN_DIR/summary.json.
/// kExitOk when identical, kExitFailed when not (or the scenario no longer builds),
/// kExitUsage for a folder that is not a finished run.
int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

// `formica test` ---------------------------------------------------------------------------

struct TestOptions {
  std::vector<std::string> files;  // scenarios and case files, by file_kind()
  std::string junit_path;          // JUnit XML here too (written atomically) when given
  unsigned jobs = 1;               // files run at once, on threads
  std::optional<double> duration;  // s: scenarios run this long instead of their own
};
/// `formica test FILE...`: runs each scenario headless and checks its "expect" section
/// (sim/expectations.h), and runs each case file's cases (formica-cases/1). Prints a line
/// per check, grouped by file in the order given, and "N passed, N failed"; returns
/// kExitFailed if any check fails, a file does not load, or a scenario declares nothing.
int test(const TestOptions& options, std::ostream& out, std::ostream& err);
/// test() on case files, errors on `out` too.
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

// `formica layouts` -----------------------------------------------------------------------

struct LayoutsOptions {
  std::string out_dir;                    // where the scenario files go
  uint64_t seed = 1;                      // the first layout's seed
  uint64_t count = 50;                    // layouts, seeds seed .. seed + count - 1
  std::string diagrams_dir = "diagrams";  // holds leader.diagram.json and follower.diagram.json
  bool quiet = false;                     // do not name the files written
};
/// `formica layouts --out DIR`: writes `count` random layouts of the paper's formation
/// (sim::random_layout), layout-SEED.scenario.json each, in canonical form, naming the
/// leader's and the followers' diagrams relative to DIR. Returns kExitFailed when a file
/// cannot be written.
int layouts(const LayoutsOptions& options, std::ostream& out, std::ostream& err);

// `formica import-vpl` ---------------------------------------------------------------------

struct ImportVplOptions {
  std::vector<std::string> sources;  // .mvpl files, *.xml.compressed files or their folders
  std::string out_dir;               // one source: the files go here; several: OUT/NAME/
  bool json = false;                 // print import-report.json instead of the summary
};
/// `formica import-vpl SRC... --out DIR`: each MRDS VPL project as Formica files in their
/// canonical form (docs/vpl-import.md), with import-report.json. Returns kExitFailed when a
/// source could not be imported (diagnostics on err).
int import_vpl(const ImportVplOptions& options, std::ostream& out, std::ostream& err);

// `formica blocks`, `formica diagnostics` --------------------------------------------------

enum class CatalogFormat { Text, Markdown, Json };
/// `formica blocks`: the block catalog, from the descriptors.
int blocks(CatalogFormat format, std::ostream& out);
/// docs/blocks.md.
std::string blocks_markdown();
/// The whole catalog for programs (docs/cli.md): every block with its ports and
/// parameters, and the expression functions (sim/catalog.h, which the studio serves too).
using sim::blocks_json;

/// `formica diagnostics`: every diagnostic code, one line each; docs/diagnostics.md with
/// markdown.
int diagnostics(bool markdown, std::ostream& out);
std::string diagnostics_text();
std::string diagnostics_markdown();

// `formica schema` -------------------------------------------------------------------------

/// Where the schemas' "$id"s live: an identifier of ours, never fetched (docs/cli.md).
inline constexpr const char* kSchemaIdBase = "https://formica.dev/schema/";

/// JSON Schema (draft 2020-12) of each file format, from the block catalog and the loaders'
/// key tables: editors complete and check files with them (docs/diagram-format.md).
nlohmann::ordered_json diagram_schema();
nlohmann::ordered_json scenario_schema();
nlohmann::ordered_json cases_schema();

struct SchemaFile {
  std::string kind;  // "diagram", "scenario", "cases"
  std::string file;  // "formica-diagram-1.schema.json", as docs/schema/ holds it
  nlohmann::ordered_json schema;
};
/// The three, in that order.
std::vector<SchemaFile> schema_files();
/// A schema as its file holds it: dump(2) and a newline.
std::string schema_text(const nlohmann::ordered_json& schema);

struct SchemaOptions {
  std::string kind;     // one of SchemaFile::kind, or empty
  std::string out_dir;  // empty: print one schema to out
};
/// `formica schema [KIND] [--out DIR]`: with --out, writes KIND's file, or all three, into
/// DIR and prints their paths; without, prints KIND's schema (the diagram's by default).
int schema(const SchemaOptions& options, std::ostream& out, std::ostream& err);

// `formica dot` ----------------------------------------------------------------------------

/// `formica dot DIAGRAM`: the compiled diagram as GraphViz DOT.
int dot(const std::string& file, std::ostream& out, std::ostream& err);

// `formica studio` -------------------------------------------------------------------------

struct StudioCommandOptions {
  std::string dir = ".";  // the project folder
  int port = 8765;        // 0: any free port
  std::string host = "127.0.0.1";
  bool open = true;  // open the URL in the desktop's browser (xdg-open), where there is one
};
/// `formica studio [DIR]`: serves Formica Studio for the folder until SIGINT or SIGTERM
/// (docs/studio.md). Prints the URL, with its access token, on `out`. kExitFailed for a
/// port that cannot be had, kExitUsage for a DIR that is not a folder.
int studio(const StudioCommandOptions& options, std::ostream& out, std::ostream& err);

// `formica graph` --------------------------------------------------------------------------

struct GraphOptions {
  std::string file;
  std::string format;  // "svg", "png" or "dot"; "" for the one --out's name ends in, else svg
  std::string out;     // a file to write (atomically); "" for stdout
  std::string layout = "dot";  // "dot": left to right; "view": at the file's view positions
};
/// `formica graph DIAGRAM`: the diagram drawn for people (engine/compile/diagram_dot.h),
/// as DOT, or as SVG or PNG through Graphviz's `dot` program. A diagram with errors is
/// drawn as far as it goes, and exits kExitFailed.
int graph(const GraphOptions& options, std::ostream& out, std::ostream& err);
/// The format graph() writes: the option's, else the one --out's name ends in (.svg,
/// .png, .dot, .gv), else svg.
std::string graph_format(const GraphOptions& options);

}  // namespace formica::cli
