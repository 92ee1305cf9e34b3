// The command line: one function per subcommand registers its options and returns what it
// does, and run_command_line turns every way of getting the line wrong into exit code 2
// with one line that says what was wrong (CLI11's own exit codes never leave it).
#include <CLI/CLI.hpp>
#include <charconv>
#include <functional>
#include <iostream>
#include <memory>
#include <ostream>

#include "cli/commands.h"

namespace formica::cli {

namespace {

struct Io {
  std::ostream& out;
  std::ostream& err;
};

/// One subcommand: its CLI11 definition, and what it does once its line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

// Option values are checked by these rather than CLI11's Range, whose messages print the
// bounds with six decimals.
CLI::Validator seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size()) {
          return "'" + text + "' is not a number of seconds";
        }
        if (!(v >= 0) || v > 1e9) return "'" + text + "' is not between 0 and 1e9 seconds";
        return {};
      },
      "", "seconds");
}

CLI::Validator seed_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t v = 0;
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size()) {
          return "'" + text + "' is not a seed (a whole number, 0 or more)";
        }
        return {};
      },
      "", "seed");
}

std::string examples(std::initializer_list<const char*> lines) {
  std::string s = "\nExamples:\n";
  for (const char* line : lines) s += std::string("  ") + line + "\n";
  return s;
}

Command check_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* c = formica.add_subcommand(
      "check", "Check diagram, scenario and case files (by their format); print every diagnostic");
  c->add_option("FILE", o->files, "files to check")->required()->type_name("");
  c->add_flag("--werror", o->werror, "fail on warnings too");
  c->add_flag("--json", o->json,
              "one JSON object a diagnostic, a line each: code, severity, file, line, column, "
              "pointer, block, message, hint");
  c->footer(examples({
      "formica check diagrams/leader.diagram.json diagrams/follower.diagram.json",
      "formica check diagrams/scenarios/paper.scenario.json   # and every robot's diagram",
      "formica check --json --werror tests/data/rules/join.cases.json",
  }));
  return {c, [o, io] { return check(*o, io.out); }};
}

// A value that must be one of a few words.
CLI::Validator one_of(std::vector<std::string> words) {
  return CLI::Validator(
      [words](std::string& text) -> std::string {
        if (std::find(words.begin(), words.end(), text) != words.end()) return {};
        std::string list;
        for (const auto& w : words) list += (list.empty() ? "" : ", ") + w;
        return "'" + text + "' is not one of " + list;
      },
      "", "one of");
}

Command run_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<RunOptions>();
  auto seed = std::make_shared<uint64_t>(0);
  auto duration = std::make_shared<double>(0);
  CLI::App* c = formica.add_subcommand(
      "run", "Run a diagram and print its outputs, or a scenario headless and print its summary");
  c->add_option("FILE", o->file, "a diagram or a scenario file")->required()->type_name("");
  CLI::Option* d = c->add_option("--duration,-d", *duration,
                                 "simulated seconds to run (a diagram: 10, a scenario: its own)");
  d->check(seconds())->type_name("SECONDS");
  c->add_option("--param,-p", o->params,
                "override a parameter: name=value (a diagram), robot.name=value (a scenario's "
                "robot); repeatable")
      ->type_name("NAME=VALUE");
  c->add_option("--input,-i", o->inputs,
                "diagrams: send a message to an input, name=value[@seconds]; repeatable")
      ->type_name("NAME=VALUE[@S]");
  c->add_option("--inputs", o->inputs_file,
                "diagrams: a JSON-lines file of messages to inputs ({\"t\": 1, \"kind\": "
                "\"input\", \"name\": \"x\", \"value\": 2}) and answers to prompts "
                "({\"t\": 0, \"kind\": \"answer\", \"text\": \"3\"})")
      ->type_name("FILE");
  c->add_option("--trace", o->trace_path,
                "write a record per firing output to this file (wave, time, instance, "
                "block.port, value)")
      ->type_name("FILE");
  c->add_option("--trace-robot", o->trace_robots,
                "scenarios: trace only this robot's waves (repeatable; default every robot)")
      ->type_name("ROBOT");
  c->add_option("--out,-o", o->out_dir,
                "scenarios: write the run folder here: run.json, trajectory.csv, obstacles.csv, "
                "events.jsonl, inputs.jsonl, summary.json, trajectory.svg")
      ->type_name("DIR");
  CLI::Option* seeded = c->add_option("--seed", *seed, "scenarios: instead of the file's seed")
                            ->check(seed_number())
                            ->type_name("SEED");
  c->add_option("--record", o->record,
                "scenarios, with --out: also record laser (laser.jsonl: every 10th scan of each "
                "robot, ranges in mm); repeatable")
      ->check(one_of({"laser"}))
      ->type_name("WHAT");
  c->add_flag("--report,!--no-report", o->report,
              "scenarios, with --out: also write report.html, the run as one self-contained "
              "page (default: on)");
  c->add_option("--report-rows", o->report_rows,
                "scenarios: at most this many trajectory rows in report.html (default 200000; "
                "more are decimated, every k-th control tick)")
      ->check(CLI::PositiveNumber)
      ->type_name("N");
  auto progress = std::make_shared<bool>(false);
  CLI::Option* progressed = c->add_flag(
      "--progress,!--no-progress", *progress,
      "scenarios: show the progress line (default: when stderr is a terminal; forced off one, "
      "a line a second)");
  CLI::Option* quiet = c->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  c->add_flag("--verbose,-v", o->verbose,
              "print what is loaded, every event as it happens and the files written (stderr)")
      ->excludes(quiet);
  c->footer(examples({
      "formica run diagrams/examples/counter.diagram.json --duration 3 --param period=0.25",
      "formica run diagrams/scenarios/paper.scenario.json --out out/paper --record laser",
      "formica run diagrams/scenarios/wander.scenario.json --param r1.cruise=0.3 "
      "--trace r1.tsv --trace-robot r1",
  }));
  return {c, [o, seed, seeded, duration, d, progress, progressed, io] {
            if (seeded->count() > 0) o->seed = *seed;
            if (progressed->count() > 0) o->progress = *progress;
            if (d->count() > 0) o->duration = *duration;
            return run(*o, io.out, io.err);
          }};
}

CLI::Validator job_count() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        unsigned v = 0;
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || v < 1 || v > 256) {
          return "'" + text + "' is not a number of jobs (1 to 256)";
        }
        return {};
      },
      "", "jobs");
}

Command replay_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* c = formica.add_subcommand(
      "replay", "Run a recorded scenario run again, with its inputs, and say if it is identical");
  c->add_option("RUN_DIR", o->run_dir, "a run folder (formica run --out, or the studio's)")
      ->required()
      ->type_name("");
  c->add_option("--out,-o", o->out_dir, "write the replay's own run folder here")->type_name("DIR");
  c->add_flag("--quiet,-q", o->quiet, "print nothing when identical: the exit code says it");
  c->footer(
      "\nExits 0 when identical, 1 when the replay differs (the line says what, and the first "
      "time trajectory.csv differs), 2 when RUN_DIR is not a finished run.\n" +
      examples({
          "formica replay out/paper   # after formica run ... --out out/paper",
          "formica replay out/studio/drive --out out/drive-again",
          "formica replay -q out/paper || echo 'not reproducible'",
      }));
  return {c, [o, io] { return replay(*o, io.out, io.err); }};
}

Command test_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<TestOptions>();
  auto duration = std::make_shared<double>(0);
  CLI::App* c = formica.add_subcommand(
      "test", "Run scenarios and check their expectations; run case files (by their format)");
  c->add_option("FILE", o->files, "scenario and case files")->required()->type_name("");
  c->add_option("--junit", o->junit_path, "also write the results as JUnit XML to this file")
      ->type_name("FILE");
  c->add_option("--jobs,-j", o->jobs, "run this many files at once (default 1)")
      ->check(job_count())
      ->type_name("N");
  CLI::Option* d = c->add_option("--duration,-d", *duration,
                                 "scenarios: simulate this many seconds instead of their own");
  d->check(seconds())->type_name("SECONDS");
  c->footer(examples({
      "formica test diagrams/scenarios/waypoint.scenario.json",
      "formica test -j 2 --junit results.xml diagrams/scenarios/*.scenario.json",
      "formica test tests/data/rules/*.cases.json",
  }));
  return {c, [o, duration, d, io] {
            if (d->count() > 0) o->duration = *duration;
            return test(*o, io.out, io.err);
          }};
}

Command fmt_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<FmtOptions>();
  CLI::App* c = formica.add_subcommand(
      "fmt", "Rewrite diagram, scenario and case files in their canonical form");
  c->add_option("FILE", o->files, "files to format; - reads stdin and prints to stdout")
      ->required()
      ->type_name("");
  CLI::Option* check = c->add_flag(
      "--check", o->check, "change nothing: name each file that would change, and exit 1 if any");
  c->add_flag("--stdout", o->to_stdout, "print the canonical text instead of rewriting the files")
      ->excludes(check);
  c->footer(examples({
      "formica fmt diagrams/*.diagram.json diagrams/scenarios/*.scenario.json",
      "formica fmt --check diagrams/follower.diagram.json   # in CI: exit 1 if it would change",
      "formica fmt --stdout diagrams/leader.diagram.json | diff diagrams/leader.diagram.json -",
  }));
  return {c, [o, io] { return fmt(*o, std::cin, io.out, io.err); }};
}

Command layouts_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<LayoutsOptions>();
  CLI::App* c = formica.add_subcommand(
      "layouts", "Write random layouts of the paper's formation as scenario files to test");
  c->add_option("--out,-o", o->out_dir, "the folder to write to")->required()->type_name("DIR");
  c->add_option("--seed", o->seed, "the first layout's seed (default 1)")->type_name("N");
  c->add_option("--count,-n", o->count, "how many layouts (default 50)")->type_name("N");
  c->add_option("--diagrams", o->diagrams_dir,
                "the folder with leader.diagram.json and follower.diagram.json (default "
                "diagrams)")
      ->type_name("DIR");
  c->add_flag("--quiet,-q", o->quiet, "do not name the files written");
  c->footer(examples({
      "formica layouts --out out/layouts && formica test -j 2 out/layouts/*.scenario.json",
      "formica layouts --seed 1001 --count 500 --out out/layouts500 -q",
  }));
  return {c, [o, io] { return layouts(*o, io.out, io.err); }};
}

Command import_vpl_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<ImportVplOptions>();
  CLI::App* c = formica.add_subcommand(
      "import-vpl", "Import Microsoft Robotics Developer Studio VPL projects as diagram files");
  c->add_option("SRC", o->sources,
                "a .mvpl project, a Diagrams.xml.compressed / Dataflow.xml.compressed file, or a "
                "folder holding them")
      ->required()
      ->type_name("");
  c->add_option("--out,-o", o->out_dir,
                "the folder to write to (one SRC: its files; several: a folder per project)")
      ->required()
      ->type_name("DIR");
  c->add_flag("--json", o->json, "print import-report.json instead of the summary");
  c->footer(examples({
      "formica import-vpl ../shared/vpl-corpus/Lab4-DrawSquare --out imported/square",
      "formica import-vpl ../shared/vpl-corpus/Lab4-DrawSquare/DrawSquare.mvpl --out sq --json",
      "formica import-vpl ../shared/vpl-corpus/* --out imported",
  }));
  return {c, [o, io] { return import_vpl(*o, io.out, io.err); }};
}

Command blocks_command(CLI::App& formica, Io io) {
  auto markdown = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  CLI::App* c = formica.add_subcommand("blocks", "List the block catalog");
  CLI::Option* m = c->add_flag("--markdown", *markdown, "as docs/blocks.md");
  c->add_flag("--json", *json,
              "everything, for programs: ports, parameters, units, ranges, docs, the expression "
              "functions (docs/cli.md)")
      ->excludes(m);
  c->footer(examples({
      "formica blocks",
      "formica blocks --markdown > docs/blocks.md",
      "formica blocks --json > catalog.json",
  }));
  return {c, [markdown, json, io] {
            return blocks(*json       ? CatalogFormat::Json
                          : *markdown ? CatalogFormat::Markdown
                                      : CatalogFormat::Text,
                          io.out);
          }};
}

Command diagnostics_command(CLI::App& formica, Io io) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* c = formica.add_subcommand("diagnostics", "List every diagnostic code");
  c->add_flag("--markdown", *markdown, "as docs/diagnostics.md, with the explanations");
  c->footer(examples({
      "formica diagnostics",
      "formica diagnostics | grep E021",
      "formica diagnostics --markdown > docs/diagnostics.md",
  }));
  return {c, [markdown, io] { return diagnostics(*markdown, io.out); }};
}

Command dot_command(CLI::App& formica, Io io) {
  auto file = std::make_shared<std::string>();
  CLI::App* c = formica.add_subcommand("dot", "Print a compiled diagram as GraphViz DOT");
  c->add_option("FILE", *file, "a diagram file")->required()->type_name("");
  c->footer(examples({
      "formica dot diagrams/examples/counter.diagram.json",
      "formica dot diagrams/leader.diagram.json | dot -Tsvg > leader.svg",
  }));
  return {c, [file, io] { return dot(*file, io.out, io.err); }};
}

Command graph_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<GraphOptions>();
  CLI::App* c = formica.add_subcommand(
      "graph", "Draw a diagram for people: blocks with their parameters and ports, typed wires");
  c->add_option("FILE", o->file, "a diagram file")->required()->type_name("");
  c->add_option("--format,-f", o->format,
                "svg, png or dot (default: as --out's name ends, .png, .dot or .gv; else svg)")
      ->check(one_of({"svg", "png", "dot"}))
      ->type_name("FORMAT");
  c->add_option("--out,-o", o->out, "write the picture to this file (default: stdout)")
      ->type_name("FILE");
  c->add_option("--layout", o->layout,
                "dot: left to right, sub-diagrams as clusters (default); view: at the file's "
                "view positions, as the editor shows it")
      ->check(one_of({"dot", "view"}))
      ->type_name("LAYOUT");
  c->footer(examples({
      "formica graph diagrams/leader.diagram.json --out leader.svg",
      "formica graph diagrams/follower.diagram.json --layout view --out follower.png",
      "formica graph diagrams/examples/waypoint.diagram.json --format dot | less",
  }));
  return {c, [o, io] { return graph(*o, io.out, io.err); }};
}

Command schema_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<SchemaOptions>();
  CLI::App* c = formica.add_subcommand(
      "schema", "Print or write JSON Schema for diagram, scenario and case files (for editors)");
  c->add_option("KIND", o->kind,
                "diagram, scenario or cases (default: the diagram's; all three with --out)")
      ->check(CLI::Validator(
          [](std::string& kind) -> std::string {
            if (kind == "diagram" || kind == "scenario" || kind == "cases") return {};
            return "'" + kind + "' is not diagram, scenario or cases";
          },
          "", "kind"))
      ->type_name("");
  c->add_option("--out,-o", o->out_dir,
                "write formica-diagram-1.schema.json, formica-scenario-1.schema.json and "
                "formica-cases-1.schema.json (or KIND's) here")
      ->type_name("DIR");
  c->footer(examples({
      "formica schema > diagram.schema.json",
      "formica schema scenario",
      "formica schema --out docs/schema",
  }));
  return {c, [o, io] { return schema(*o, io.out, io.err); }};
}

Command studio_command(CLI::App& formica, Io io) {
  auto o = std::make_shared<StudioCommandOptions>();
  CLI::App* c = formica.add_subcommand(
      "studio", "Open Formica Studio in the browser: watch, drive and replay runs of DIR");
  c->add_option("DIR", o->dir, "the project folder (default: the current folder)")->type_name("");
  c->add_option("--port,-p", o->port, "the port (default 8765; 0: any free port, printed)")
      ->check(CLI::Range(0, 65535))
      ->type_name("N");
  c->add_option("--host", o->host,
                "the address to listen on (default 127.0.0.1; any other is open to the "
                "network, and says so)")
      ->type_name("H");
  c->add_flag("!--no-open", o->open, "print the URL only; do not start a browser");
  c->footer(examples({
      "formica studio",
      "formica studio diagrams --port 0 --no-open",
  }));
  return {c, [o, io] { return studio(*o, io.out, io.err); }};
}

// What CLI11 says, as the part of our one line after "formica: ".
std::string what_went_wrong(const CLI::ParseError& e) {
  std::string what = e.what();
  if (what.find('\n') != std::string::npos) what = what.substr(0, what.find('\n'));
  // "FILE is required", "--duration: 1 required FLOAT missing", "--seed: 'x' is not a seed"
  const std::string name = what.substr(0, what.find_first_of(": "));
  if (e.get_name() == "RequiredError") {
    return std::string("missing ") + (name.starts_with("-") ? "option " : "argument ") + name;
  }
  if (e.get_name() == "ArgumentMismatch") return "missing value for " + name;
  if (e.get_name() == "ValidationError" && what.starts_with(name + ": ")) {
    return "bad value for " + name + ": " + what.substr(name.size() + 2);
  }
  if (e.get_name() == "ConversionError") return "bad value: " + what;
  if (!what.empty()) what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
  return what;
}

// The first argument CLI11 could not place: an unknown option, or an argument too many.
std::string extra_argument(const std::string& extra, std::string_view command) {
  std::string where = command.empty() ? "" : " for '" + std::string(command) + "'";
  if (extra.starts_with("-")) return "unknown option '" + extra + "'" + where;
  return "unexpected argument '" + extra + "'" + where;
}

}  // namespace

std::string version_text() {
  return std::string("formica ") + FORMICA_VERSION +
         " (formica-diagram/1, formica-scenario/1, formica-cases/1)";
}

int usage_error(std::ostream& err, std::string_view command, std::string_view what) {
  err << "formica: " << what << "; see 'formica" << (command.empty() ? "" : " ") << command
      << " --help'\n";
  return kExitUsage;
}

int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Io io{out, err};
  CLI::App app{"formica: robot behaviours as dataflow diagrams, run deterministically", "formica"};
  app.set_version_flag("--version", version_text(), "print the version and exit");
  app.footer(
      "\nExit codes: 0 ok; 1 a check, test or run failed; 2 bad usage; 130 a run stopped by "
      "Ctrl-C (SIGINT), 143 by SIGTERM.\nSee 'formica COMMAND --help' for a command's options and "
      "examples.\n");
  // Unknown arguments are ours to report, with the command they were given to.
  app.allow_extras();
  std::vector<Command> commands = {
      check_command(app, io),   run_command(app, io),    test_command(app, io),
      replay_command(app, io),  blocks_command(app, io), diagnostics_command(app, io),
      dot_command(app, io),     graph_command(app, io),  schema_command(app, io),
      fmt_command(app, io),     studio_command(app, io), import_vpl_command(app, io),
      layouts_command(app, io),
  };
  std::vector<std::string> names;
  for (auto& c : commands) {
    c.app->allow_extras();
    names.push_back(c.app->get_name());
  }
  auto is_help = [](const std::string& a) {
    return a == "-h" || a == "--help" || a == "--version";
  };
  // The command is the first word: formica's own options take no value.
  std::string named;
  bool asks_for_help = false;
  for (const auto& a : args) {
    if (is_help(a)) asks_for_help = true;
    if (!a.starts_with("-")) {
      named = a;
      break;
    }
  }
  if (!named.empty() && std::find(names.begin(), names.end(), named) == names.end()) {
    return usage_error(err, "",
                       "unknown command '" + named + "' (" + did_you_mean(named, names) + ")");
  }
  if (named.empty() && !asks_for_help) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    if (!args.empty()) return usage_error(err, "", extra_argument(args.front(), ""));
    return usage_error(err, "", "no command given; the commands are " + list);
  }

  std::vector<const char*> argv{"formica"};
  for (const auto& a : args) argv.push_back(a.c_str());
  auto first_extra = [&]() -> std::string {
    auto extras = app.remaining(true);
    // An unknown option says more than the argument it left without a home.
    for (const auto& x : extras) {
      if (x.starts_with("-")) return x;
    }
    return extras.empty() ? "" : extras.front();
  };
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help, --version
    if (std::string x = first_extra(); !x.empty()) {
      return usage_error(err, named, extra_argument(x, named));
    }
    return usage_error(err, named, what_went_wrong(e));
  }
  if (std::string x = first_extra(); !x.empty()) {
    return usage_error(err, named, extra_argument(x, named));
  }
  for (const auto& c : commands) {
    if (c.app->parsed()) return c.action();
  }
  return usage_error(err, "", "no command given");
}

}  // namespace formica::cli
