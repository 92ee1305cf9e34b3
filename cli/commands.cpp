#include "cli/commands.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/json/json_source.h"
#include "engine/load/loader.h"
#include "engine/run/cases.h"
#include "engine/run/runtime.h"
#include "engine/run/trace.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::cli {

namespace {

std::optional<Value> parse_literal(const std::string& text, Diagnostics& diags,
                                   const std::string& what) {
  Diagnostics local;
  auto doc = parse_json(text, what, local);
  if (!doc) {
    // A bare word is a string, so `--param name=leader` works without shell quoting.
    return Value(text);
  }
  auto v = value_from_json(doc->root);
  if (!v) diags.add("E031", {what, 0, 0, ""}, "'" + text + "' is not a value");
  return v;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

int check(const std::vector<std::string>& files, bool werror, std::ostream& out) {
  size_t errors = 0;
  size_t warnings = 0;
  for (const auto& file : files) {
    Diagnostics diags;
    compile_file(file, standard_library(), diags);
    out << format_diagnostics(diags);
    errors += diags.error_count();
    warnings += diags.warning_count();
    if (!diags.has_errors() && diags.warning_count() == 0) out << file << ": ok\n";
  }
  out << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << errors
      << (errors == 1 ? " error, " : " errors, ") << warnings
      << (warnings == 1 ? " warning\n" : " warnings\n");
  return errors > 0 || (werror && warnings > 0) ? 1 : 0;
}

int run_diagram(const RunOptions& options, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  CompileOptions compile_options;
  compile_options.params_loc = SourceLoc{"--param", 0, 0, ""};
  for (const auto& [name, text] : options.params) {
    if (auto v = parse_literal(text, diags, "--param " + name)) compile_options.params[name] = *v;
  }
  auto schedule = diags.has_errors()
                      ? nullptr
                      : compile_file(options.file, standard_library(), diags, compile_options);
  err << format_diagnostics(diags);
  if (!schedule) return 1;

  Runtime runtime;
  InstanceId id = runtime.add(schedule, schedule->name.empty() ? "main" : schedule->name);
  std::unique_ptr<TextTrace> trace;
  if (!options.trace_path.empty()) {
    trace = std::make_unique<TextTrace>(options.trace_path);
    if (!trace->ok()) {
      err << "error: cannot write trace file " << options.trace_path << "\n";
      return 1;
    }
    runtime.set_trace(trace.get());
  }
  size_t messages = 0;
  runtime.on_output([&](InstanceId, const std::string& output, Instant at, const Value& v) {
    ++messages;
    if (!options.quiet)
      out << "t=" << fixed(to_seconds(at.t), 3) << "  " << output << " = " << v.str() << "\n";
  });
  size_t faults = 0;
  runtime.on_fault([&](InstanceId, const FaultRecord& f) {
    ++faults;
    if (!options.quiet) {
      out << "t=" << fixed(to_seconds(f.at.t), 3) << "  fault[" << f.code << "] in " << f.block
          << ": " << f.message << "\n";
    }
  });
  runtime.start();
  for (const auto& spec : options.inputs) {
    // name=VALUE or name=VALUE@t
    size_t eq = spec.find('=');
    size_t at = spec.rfind('@');
    if (eq == std::string::npos) {
      err << "error: --input expects name=value[@seconds], got '" << spec << "'\n";
      return 1;
    }
    std::string name = spec.substr(0, eq);
    std::string text =
        spec.substr(eq + 1, at != std::string::npos && at > eq ? at - eq - 1 : std::string::npos);
    double t = at != std::string::npos && at > eq ? std::atof(spec.c_str() + at + 1) : 0.0;
    Diagnostics idiags;
    auto v = parse_literal(text, idiags, "--input " + name);
    if (!v || schedule->find_input(name) < 0) {
      std::vector<std::string> names;
      for (const auto& [n, b] : schedule->inputs) names.push_back(n);
      err << "error: the diagram has no input '" << name << "'; "
          << did_you_mean(name, names, "one of") << "\n";
      return 1;
    }
    try {
      runtime.post_input(id, name, from_seconds(t), *v);
    } catch (const std::invalid_argument& e) {
      err << "error: --input " << spec << ": " << e.what() << "\n";
      return 1;
    }
  }
  runtime.run_until(from_seconds(options.duration));
  out << "ran " << fixed(options.duration, 3) << " s: " << runtime.waves() << " waves, " << messages
      << " output messages, " << faults << " unhandled faults\n";
  return 0;
}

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
  return failed > 0 || errors ? 1 : 0;
}

namespace {

// Ctrl-C stops a scenario run between two physics steps; the run is then finished as it
// stands, so its files hold everything up to there and a summary of it.
std::atomic<sim::ScenarioRunner*> g_interrupted_run{nullptr};

extern "C" void stop_the_run(int) {
  if (sim::ScenarioRunner* runner = g_interrupted_run.load()) runner->request_stop();
}

}  // namespace

int run_scenario(const ScenarioOptions& options, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  auto spec = sim::load_scenario_file(options.file, diags);
  if (!spec || diags.has_errors()) {
    err << format_diagnostics(diags);
    return 1;
  }
  if (options.duration) spec->duration = from_seconds(*options.duration);
  if (options.seed) spec->world.seed = *options.seed;
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!runner.ok()) return 1;
  // The files are written as the run goes; the picture is drawn from what a sink keeps of
  // the rows (sim/run_files.h).
  std::optional<sim::RunFileSink> files;
  std::optional<sim::TrajectorySvgSink> picture;
  if (!options.out_dir.empty()) {
    files.emplace(options.out_dir);
    picture.emplace((std::filesystem::path(options.out_dir) / "trajectory.svg").string());
    runner.add_sink(*files);
    runner.add_sink(*picture);
  }
  auto problem = [&] {
    if (files && !files->error().empty()) return files->error();
    if (picture && !picture->error().empty()) return picture->error();
    return std::string();
  };
  runner.start();
  if (!problem().empty()) {
    err << "error: " << problem() << "\n";
    return 1;
  }
  g_interrupted_run.store(&runner);
  auto previous = std::signal(SIGINT, stop_the_run);
  runner.run();
  std::signal(SIGINT, previous);
  g_interrupted_run.store(nullptr);
  runner.finish();
  if (!problem().empty()) {
    err << "error: " << problem() << "\n";
    return 1;
  }
  auto summary = runner.summary();
  if (!options.quiet) out << summary.dump(2) << "\n";
  if (!options.out_dir.empty()) {
    out << "wrote " << options.out_dir
        << "/{trajectory.csv, events.jsonl, summary.json, trajectory.svg}\n";
  }
  if (runner.stop_requested()) {
    err << "stopped at t = " << fixed(to_seconds(runner.world().now()), 3) << " s\n";
    return 130;
  }
  return 0;
}

std::string blocks_markdown() {
  std::ostringstream s;
  s << "# Block catalog\n\n"
    << "Generated from the block descriptors by `formica blocks --markdown`; do not edit.\n"
    << "`tests/cli/catalog_test.cpp` fails when this file is stale.\n\n"
    << "Every block also has an `error` output (type `fault`) on which it reports invalid "
       "input, invalid maths and refused commands.\n";
  std::string family;
  for (const auto& b : standard_library().all()) {
    if (b.family != family) {
      family = b.family;
      s << "\n## " << family << "\n";
    }
    s << "\n### `" << b.type << "`\n\n" << b.doc << "\n";
    if (b.rule == FireRule::Any) s << "\nFires when any input arrives.\n";
    if (b.is_layout_only) s << "\nLayout only: never runs.\n";
    auto ports = [&](const char* title, const std::vector<PortInfo>& list) {
      bool any = false;
      for (const auto& p : list) any = any || !p.is_fault;
      if (!any) return;
      s << "\n| " << title << " | type | |\n| --- | --- | --- |\n";
      for (const auto& p : list) {
        if (p.is_fault) continue;
        s << "| `" << p.name << "` | " << p.type.short_str() << " | " << p.doc
          << (p.deferred   ? " *(read at the end of the wave)*"
              : p.optional ? " *(optional)*"
                           : "")
          << " |\n";
      }
    };
    ports("input", b.inputs);
    ports("output", b.outputs);
    if (!b.params.empty()) {
      s << "\n| parameter | type | default | unit | range | |\n| --- | --- | --- | --- | --- | --- "
           "|\n";
      for (const auto& p : b.params) {
        s << "| `" << p.name << "` | " << p.type.short_str() << " | "
          << (p.required() ? "*required*" : "`" + p.default_value.str() + "`") << " | " << p.unit
          << " | " << (p.has_range() ? p.range_str() : "") << " | " << p.doc << " |\n";
      }
    }
    if (b.ports) s << "\nSome ports depend on the parameters (see above).\n";
  }
  return s.str();
}

int blocks(bool markdown, std::ostream& out) {
  if (markdown) {
    out << blocks_markdown();
    return 0;
  }
  for (const auto& b : standard_library().all()) {
    out << std::left << std::setw(32) << b.type << b.doc << "\n";
  }
  return 0;
}

std::string diagnostics_markdown() {
  std::ostringstream s;
  s << "# Diagnostics\n\n"
    << "Generated by `formica diagnostics --markdown` from `engine/core/diagnostic_codes.cpp`; do "
       "not "
       "edit. Codes are stable. Each code has a case that produces it: a file named after it "
       "in `tests/data/bad/` or `tests/data/bad-scenarios/`, or a case generated in "
       "`tests/engine/diagnostics_test.cpp` (checked by `DiagnosticCodes.EveryCodeHasATest`).\n\n"
    << "Diagnostics print like a compiler's:\n\n```\n"
    << "diagrams/follower.diagram.json:14:9: error[E021]: block 'target' has no input 'mastr'\n"
    << "  block: target\n  at: /wires/3/to\n"
    << "  hint: inputs of formation.follower_target are: master, self (did you mean 'master'?)\n"
    << "```\n\n| code | severity | what | explanation |\n| --- | --- | --- | --- |\n";
  for (const auto& c : diagnostic_codes()) {
    s << "| " << c.code << " | "
      << (c.severity == Severity::Error     ? "error"
          : c.severity == Severity::Warning ? "warning"
                                            : "note")
      << " | " << c.title << " | " << c.explanation << " |\n";
  }
  s << "\nRun-time faults are not diagnostics: they are events on a block's `error` output "
       "(see docs/semantics.md).\n";
  return s.str();
}

int dot(const std::string& file, std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  auto schedule = compile_file(file, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!schedule) return 1;
  out << schedule_to_dot(*schedule);
  return 0;
}

}  // namespace formica::cli
