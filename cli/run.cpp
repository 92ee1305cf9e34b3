// `formica run`: a diagram on its own, or a scenario in the world. Every option is either
// honoured for the kind of file or refused with a usage error; none is ignored.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "blocks/library.h"
#include "blocks/services.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/run_console.h"
#include "engine/compile/compiler.h"
#include "engine/json/json_source.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"
#include "engine/run/trace.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::cli {

namespace {

constexpr std::string_view kRun = "run";
constexpr double kDiagramSeconds = 10.0;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// A value written on the command line: JSON, or else a bare word as a string, so that
// `--param name=leader` needs no shell quoting. JSON null is no value.
std::optional<Value> parse_literal(const std::string& text) {
  Diagnostics ignored;
  auto doc = parse_json(text, "", ignored);
  if (!doc) return Value(text);
  return value_from_json(doc->root);
}

// One --param as typed: "name=value", or for a scenario "robot.name=value".
struct ParamArg {
  std::string robot;  // scenarios only
  std::string name;
  Value value;
};

// Splits "name=value" or "robot.name=value"; an empty string, or a usage error in `why`.
std::optional<ParamArg> parse_param(const std::string& text, bool for_scenario, std::string& why) {
  size_t eq = text.find('=');
  std::string left = text.substr(0, eq);
  const char* form = for_scenario ? "robot.name=value" : "name=value";
  if (eq == std::string::npos || left.empty()) {
    why = "--param expects " + std::string(form) + ", got '" + text + "'";
    return std::nullopt;
  }
  ParamArg p;
  p.name = left;
  if (for_scenario) {
    size_t dot = left.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == left.size()) {
      why = "--param " + text + ": a scenario's parameters belong to its robots: write " + form;
      return std::nullopt;
    }
    p.robot = left.substr(0, dot);
    p.name = left.substr(dot + 1);
  }
  auto v = parse_literal(text.substr(eq + 1));
  if (!v) {
    why = "--param " + text + ": '" + text.substr(eq + 1) + "' is not a value";
    return std::nullopt;
  }
  p.value = *v;
  return p;
}

// Whether `diagram` declares the parameter with a type the value fits; else why not.
bool check_param(const DiagramSpec& diagram, const ParamArg& p, const std::string& text,
                 std::string& why) {
  const DeclSpec* decl = diagram.find_param(p.name);
  if (!decl) {
    std::vector<std::string> declared;
    for (const auto& d : diagram.params) declared.push_back(d.name);
    why = "--param " + text + ": diagram '" + diagram.name + "' has no parameter '" + p.name +
          "' (" +
          (declared.empty() ? std::string("it declares none")
                            : did_you_mean(p.name, declared, "one of its parameters")) +
          ")";
    return false;
  }
  if (!assignable(p.value.type(), decl->type)) {
    why = "--param " + text + ": parameter '" + p.name + "' is " + decl->type.short_str() +
          ", not " + p.value.type().short_str();
    return false;
  }
  return true;
}

// One --input: name=VALUE or name=VALUE@seconds.
struct InputArg {
  std::string name;
  Value value;
  double at = 0;
  std::string source;  // "--input x=2@1", "--inputs FILE:3": what an error names
  std::string option;  // "--input", "--inputs FILE:3": what a wrong name's error names
};

std::optional<InputArg> parse_input(const std::string& spec, std::string& why) {
  size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    why = "--input expects name=value[@seconds], got '" + spec + "'";
    return std::nullopt;
  }
  InputArg in;
  in.name = spec.substr(0, eq);
  std::string text = spec.substr(eq + 1);
  size_t at = text.rfind('@');
  if (at != std::string::npos) {
    std::string seconds = text.substr(at + 1);
    auto [end, ec] = std::from_chars(seconds.data(), seconds.data() + seconds.size(), in.at);
    if (ec != std::errc() || end != seconds.data() + seconds.size() || seconds.empty()) {
      why = "--input " + spec + ": '" + seconds + "' is not a time in seconds";
      return std::nullopt;
    }
    text = text.substr(0, at);
  }
  auto v = parse_literal(text);
  if (!v) {
    why = "--input " + spec + ": '" + text + "' is not a value";
    return std::nullopt;
  }
  in.value = *v;
  in.source = "--input " + spec;
  in.option = "--input";
  return in;
}

// What an --inputs file holds: messages to inputs (as --input gives them) and answers to
// prompts, each line one JSON object with its time "t" in seconds.
struct InputsFile {
  std::vector<InputArg> inputs;
  std::vector<PromptAnswers::Given> answers;  // by time
};

// The fields of one line, after its "t" and "kind"; false with the reason in `why`.
bool read_inputs_line(const nlohmann::ordered_json& j, double t, const std::string& where,
                      InputsFile& file, std::string& why) {
  const std::string kind = j["kind"].get<std::string>();
  auto only = [&](std::initializer_list<const char*> keys) {
    for (const auto& [key, v] : j.items()) {
      if (key == "t" || key == "kind" ||
          std::count_if(keys.begin(), keys.end(), [&](auto k) { return key == k; })) {
        continue;
      }
      why = "a line of kind '" + kind + "' has no key '" + key + "'";
      return false;
    }
    return true;
  };
  if (kind == "answer") {
    if (!j.contains("text") || !j["text"].is_string()) {
      why = "an answer needs \"text\": a string";
      return false;
    }
    file.answers.push_back({from_seconds(t), j["text"].get<std::string>()});
    return only({"text"});
  }
  if (kind == "input") {
    auto v = j.contains("value") ? value_from_json(j["value"]) : std::nullopt;
    if (!j.contains("name") || !j["name"].is_string() || !v) {
      why = "an input needs \"name\" (a string) and \"value\"";
      return false;
    }
    file.inputs.push_back(
        {j["name"].get<std::string>(), *v, t, "--inputs " + where, "--inputs " + where});
    return only({"name", "value"});
  }
  why = "unknown kind '" + kind + "' (an --inputs line is of kind answer or input)";
  return false;
}

// Reads an --inputs file; an error names file:line.
std::optional<InputsFile> read_inputs_file(const std::string& path, std::string& why) {
  std::ifstream in(path);
  if (!in) {
    why = "--inputs " + path + ": cannot read the file";
    return std::nullopt;
  }
  InputsFile file;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto j = nlohmann::ordered_json::parse(text, nullptr, false);
    std::string problem;
    if (j.is_discarded() || !j.is_object()) {
      problem = "not a JSON object";
    } else if (!j.contains("t") || !j["t"].is_number() || !(j["t"].get<double>() >= 0)) {
      problem = "\"t\" must be a time in seconds, >= 0";
    } else if (!j.contains("kind") || !j["kind"].is_string()) {
      problem = "\"kind\" must be answer or input";
    } else {
      read_inputs_line(j, j["t"].get<double>(), path + ":" + std::to_string(line), file, problem);
    }
    if (!problem.empty()) {
      why = path + ":" + std::to_string(line) + ": " + problem;
      return std::nullopt;
    }
  }
  std::stable_sort(file.answers.begin(), file.answers.end(),
                   [](const auto& a, const auto& b) { return a.at < b.at; });
  return file;
}

// The dialogs of a diagram run on its own: printed as outputs are, answered from --inputs.
class PrintedDialog final : public DialogService {
 public:
  PrintedDialog(std::ostream& out, bool quiet, Runtime& runtime,
                std::vector<PromptAnswers::Given> answers)
      : out_(out), quiet_(quiet), runtime_(runtime), answers_(std::move(answers)) {}
  void set_instance(InstanceId id) { instance_ = id; }
  void message(DialogKind kind, const std::string& text) override {
    static constexpr const char* kNames[] = {"dialog.alert", "speech", "dialog.prompt",
                                             "dialog.answer"};
    if (quiet_) return;
    out_ << "t=" << fixed(to_seconds(runtime_.now().t), 3) << "  " << kNames[static_cast<int>(kind)]
         << " = " << Value(text).str() << "\n";
  }
  int64_t prompt(const std::string& text) override {
    message(DialogKind::Prompt, text);
    const int64_t ticket = answers_.next_ticket();
    if (auto a = answers_.take(runtime_.now().t)) {
      runtime_.notify(instance_, runtime_.channel(kChannelPromptAnswer), a->at,
                      PromptAnswer{ticket, a->text}.to_value());
    }
    return ticket;
  }

 private:
  std::ostream& out_;
  bool quiet_;
  Runtime& runtime_;
  PromptAnswers answers_;
  InstanceId instance_ = 0;
};

// --input and --inputs together, in that order; nothing with the reason in `why`.
std::optional<InputsFile> diagram_inputs(const RunOptions& options, std::string& why) {
  InputsFile given;
  for (const auto& text : options.inputs) {
    auto in = parse_input(text, why);
    if (!in) return std::nullopt;
    given.inputs.push_back(*in);
  }
  if (options.inputs_file.empty()) return given;
  auto file = read_inputs_file(options.inputs_file, why);
  if (!file) return std::nullopt;
  given.inputs.insert(given.inputs.end(), file->inputs.begin(), file->inputs.end());
  given.answers = std::move(file->answers);
  return given;
}

// The refusals shared by both kinds of file: an option given for the other kind.
int refuse(std::ostream& err, std::string_view option, std::string_view reason) {
  return usage_error(err, kRun, std::string(option) + " " + std::string(reason));
}

// --verbose: what was loaded.
void describe_diagram(const std::string& file, const Schedule& schedule, std::ostream& err) {
  auto names = [](const auto& ports) {
    std::string list;
    for (const auto& [name, block] : ports) list += (list.empty() ? "" : ", ") + name;
    return list.empty() ? std::string("none") : list;
  };
  err << "diagram '" << schedule.name << "' from " << file << ": " << schedule.blocks.size()
      << " blocks; inputs: " << names(schedule.inputs) << "; outputs: " << names(schedule.outputs)
      << "\n";
}

// Runs to `end` a simulated second at a time, so that SIGINT or SIGTERM stops the run
// between two waves. Returns the signal that stopped it, or 0.
int run_in_slices(Runtime& runtime, Time end) {
  StopSignals signals;
  Time t = runtime.now().t;
  do {
    // Straight to the next event when it is more than a second away, or to the end.
    const auto next = runtime.next_event();
    t = next ? std::min(end, std::max(t + kSecond, next->t)) : end;
    runtime.run_until(t);
  } while (t < end && StopSignals::received() == 0);
  return StopSignals::received();
}

}  // namespace

int run(const RunOptions& options, std::ostream& out, std::ostream& err) {
  return file_kind(options.file) == FileKind::Scenario ? run_scenario(options, out, err)
                                                       : run_diagram(options, out, err);
}

int run_diagram(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const char* reason = "is for scenarios; this is a diagram";
  if (!options.out_dir.empty()) return refuse(err, "--out", reason);
  if (options.seed) return refuse(err, "--seed", reason);
  if (!options.trace_robots.empty()) return refuse(err, "--trace-robot", reason);
  if (options.progress.value_or(false)) return refuse(err, "--progress", reason);
  if (!options.record.empty()) return refuse(err, "--record", reason);
  if (!options.report) return refuse(err, "--no-report", reason);
  if (options.report_rows != RunOptions{}.report_rows) return refuse(err, "--report-rows", reason);

  Diagnostics diags;
  auto spec = load_diagram_file(options.file, diags);
  CompileOptions compile_options;
  compile_options.params_loc = SourceLoc{"--param", 0, 0, ""};
  compile_options.for_running = true;
  for (const auto& text : options.params) {
    std::string why;
    auto p = parse_param(text, false, why);
    if (!p || (spec && !check_param(*spec, *p, text, why))) return usage_error(err, kRun, why);
    compile_options.params[p->name] = p->value;
  }
  std::string why;
  auto given = diagram_inputs(options, why);
  if (!given) return usage_error(err, kRun, why);
  const std::vector<InputArg>& inputs = given->inputs;
  std::shared_ptr<const Schedule> schedule;
  if (spec) schedule = compile(*spec, standard_library(), diags, compile_options);
  err << format_diagnostics(diags);
  if (!schedule || diags.has_errors()) return kExitFailed;
  for (const auto& in : inputs) {
    if (schedule->find_input(in.name) < 0) {
      std::vector<std::string> names;
      for (const auto& [n, b] : schedule->inputs) names.push_back(n);
      return usage_error(err, kRun,
                         in.option + ": the diagram has no input '" + in.name + "' (" +
                             (names.empty() ? std::string("it declares none")
                                            : did_you_mean(in.name, names, "one of")) +
                             ")");
    }
  }

  std::unique_ptr<TextTrace> trace;  // outlives the runtime, which points to it
  Runtime runtime;
  PrintedDialog dialog(out, options.quiet, runtime, given->answers);
  RobotServices services;  // a diagram on its own has no robot, but a person to talk to
  services.dialog = &dialog;
  InstanceId id =
      runtime.add(schedule, schedule->name.empty() ? "main" : schedule->name, &services);
  dialog.set_instance(id);
  if (!options.trace_path.empty()) {
    trace = std::make_unique<TextTrace>(options.trace_path);
    if (!trace->ok()) {
      err << "formica: cannot write the trace file " << options.trace_path << "\n";
      return kExitFailed;
    }
    runtime.set_trace(trace.get());
  }
  if (options.verbose && !options.quiet) describe_diagram(options.file, *schedule, err);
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
  for (size_t i = 0; i < inputs.size(); ++i) {
    try {
      runtime.post_input(id, inputs[i].name, from_seconds(inputs[i].at), inputs[i].value);
    } catch (const std::invalid_argument& e) {
      // The runtime's own check (a time in the past, a value of the wrong type).
      return usage_error(err, kRun, inputs[i].source + ": " + e.what());
    }
  }
  const int stopped_by =
      run_in_slices(runtime, from_seconds(options.duration.value_or(kDiagramSeconds)));
  if (!options.quiet) {
    out << "ran " << fixed(to_seconds(runtime.now().t), 3) << " s: " << runtime.waves()
        << " waves, " << messages << " output messages, " << faults << " unhandled faults"
        << (stopped_by == SIGINT    ? " (stopped by SIGINT)"
            : stopped_by == SIGTERM ? " (stopped by SIGTERM)"
                                    : "")
        << "\n";
  }
  return stopped_by ? StopSignals::exit_code(stopped_by) : kExitOk;
}

namespace {

// The trace of the robots asked for: the runtime's instances are named after the robots.
class RobotTrace final : public TraceSink {
 public:
  RobotTrace(TraceSink& to, std::set<std::string> robots) : to_(to), robots_(std::move(robots)) {}
  void record(const TraceRecord& r) override {
    if (robots_.empty() || robots_.count(r.instance)) to_.record(r);
  }

 private:
  TraceSink& to_;
  std::set<std::string> robots_;
};

template <class Spec>  // ScenarioSpec, const or not
auto* find_robot(Spec& spec, const std::string& name) {
  decltype(&spec.robots.front()) found = nullptr;
  for (auto& r : spec.robots) {
    if (!found && r.def.name == name) found = &r;
  }
  return found;
}

// "robot 'r9' is not in the scenario (did you mean 'r1'?)", or empty when it is and has a
// diagram to override or trace.
std::string robot_problem(const sim::ScenarioSpec& spec, const std::string& name) {
  const sim::RobotSpec* robot = find_robot(spec, name);
  if (!robot) {
    std::vector<std::string> names;
    for (const auto& r : spec.robots) names.push_back(r.def.name);
    return "scenario '" + spec.name + "' has no robot '" + name + "' (" +
           did_you_mean(name, names, "one of") + ")";
  }
  if (robot->diagram.empty()) return "robot '" + name + "' has no diagram";
  return {};
}

}  // namespace

bool apply_scenario_params(sim::ScenarioSpec& spec, const std::vector<std::string>& params,
                           std::string& why) {
  std::map<std::string, std::optional<DiagramSpec>> diagrams;  // by file, loaded once
  for (const auto& text : params) {
    auto p = parse_param(text, true, why);
    if (!p) return false;
    if (std::string problem = robot_problem(spec, p->robot); !problem.empty()) {
      why = "--param " + text + ": " + problem;
      return false;
    }
    sim::RobotSpec& robot = *find_robot(spec, p->robot);
    auto& diagram = diagrams[robot.diagram];
    if (!diagram) {
      Diagnostics ignored;  // the runner reports a diagram that does not load
      diagram = load_diagram_file(robot.diagram, ignored);
    }
    if (diagram && !check_param(*diagram, *p, text, why)) return false;
    robot.params[p->name] = p->value;
    if (robot.params_loc.file.empty()) robot.params_loc = SourceLoc{"--param", 0, 0, ""};
  }
  return true;
}

namespace {

// Whether `err` is the process's stderr and that is a terminal.
bool is_terminal(const std::ostream& err) {
  return &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
}

ConsoleOptions console_options(const RunOptions& options, const std::ostream& err) {
  ConsoleOptions c;
  c.rewrite = is_terminal(err);
  c.progress = !options.quiet && options.progress.value_or(c.rewrite);
  c.verbose = options.verbose && !options.quiet;
  return c;
}

// --verbose: each robot, its diagram and the parameters it is given.
void describe_robots(const sim::ScenarioSpec& spec, std::ostream& err) {
  for (const auto& r : spec.robots) {
    err << "robot " << r.def.name << ": "
        << (r.diagram.empty() ? std::string("no diagram") : "diagram " + r.diagram);
    for (const auto& [name, value] : r.params) err << " " << name << "=" << value.str();
    err << "\n";
  }
}

// After finish(): the summary (stdout), where the files are, how the run stopped.
int report_scenario(sim::ScenarioRunner& runner, const RunOptions& options,
                    const std::string& problem, int stopped_by, bool page, std::ostream& out,
                    std::ostream& err) {
  if (!problem.empty()) {
    err << "formica: " << problem << "\n";
    return kExitFailed;
  }
  if (!options.quiet) out << runner.summary().dump(2) << "\n";
  if (!options.out_dir.empty() && !options.quiet) {
    const bool laser = !options.record.empty();
    out << "wrote " << options.out_dir
        << "/{run.json, trajectory.csv, obstacles.csv, events.jsonl, inputs.jsonl, "
           "summary.json, trajectory.svg"
        << (laser ? ", laser.jsonl" : "") << (page ? ", report.html" : "") << "}\n";
  }
  if (options.verbose && !options.quiet && !options.out_dir.empty()) {
    err << "wrote " << runner.rows_recorded() << " rows to "
        << (std::filesystem::path(options.out_dir) / "trajectory.csv").string() << "\n";
  }
  if (stopped_by == 0) return kExitOk;
  if (!options.quiet) {
    err << "stopped at t = " << fixed(to_seconds(runner.world().now()), 3) << " s by "
        << (stopped_by == SIGTERM ? "SIGTERM" : "SIGINT") << "\n";
  }
  return StopSignals::exit_code(stopped_by);
}

// report.html after summary.json (cli/report.h): whether it was written; a problem only
// when it could not be written. Warnings (no bundle, no dot) never fail the run.
bool write_page(const sim::ScenarioSpec& spec, const RunOptions& options, std::string& problem,
                std::ostream& err) {
  if (options.out_dir.empty() || !options.report) return false;
  ReportOptions report;
  report.max_rows = options.report_rows;
  ReportResult r = write_report(options.out_dir, diagrams_used(spec), report);
  // --quiet prints nothing but errors: a page that could not be made is not one.
  if (!options.quiet) {
    for (const auto& w : r.warnings) err << "formica: warning: " << w << "\n";
  }
  problem = r.error;
  return r.written;
}

}  // namespace

int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.inputs_file.empty()) {
    return refuse(err, "--inputs",
                  "is for diagrams: a scenario's prompts take the answers of its operator "
                  "timeline (\"answer\"), and its inputs are the timeline's steps");
  }
  if (!options.inputs.empty()) {
    return refuse(err, "--input",
                  "is for diagrams: a scenario's robots hear the world and the operator's "
                  "timeline; write the message into the scenario's operator timeline instead");
  }
  if (!options.trace_robots.empty() && options.trace_path.empty()) {
    return refuse(err, "--trace-robot", "needs --trace FILE");
  }
  if (!options.record.empty() && options.out_dir.empty()) {
    return refuse(err, "--record", "needs --out DIR: the recording is a file of the run folder");
  }
  if ((!options.report || options.report_rows != RunOptions{}.report_rows) &&
      options.out_dir.empty()) {
    return refuse(err, options.report ? "--report-rows" : "--no-report",
                  "needs --out DIR: report.html is a file of the run folder");
  }
  Diagnostics diags;
  auto spec = sim::load_scenario_file(options.file, diags);
  if (!spec || diags.has_errors()) {
    err << format_diagnostics(diags);
    return kExitFailed;
  }
  if (std::string why; !apply_scenario_params(*spec, options.params, why)) {
    return usage_error(err, kRun, why);
  }
  for (const auto& name : options.trace_robots) {
    if (std::string problem = robot_problem(*spec, name); !problem.empty()) {
      return usage_error(err, kRun, "--trace-robot " + name + ": " + problem);
    }
  }
  if (options.duration) spec->duration = from_seconds(*options.duration);
  if (options.seed) spec->world.seed = *options.seed;
  // The trace outlives the runner, whose runtime points to it.
  std::unique_ptr<TextTrace> trace_file;
  std::optional<RobotTrace> trace;
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!runner.ok()) return kExitFailed;
  if (!options.trace_path.empty()) {
    trace_file = std::make_unique<TextTrace>(options.trace_path);
    if (!trace_file->ok()) {
      err << "formica: cannot write the trace file " << options.trace_path << "\n";
      return kExitFailed;
    }
    trace.emplace(*trace_file,
                  std::set<std::string>(options.trace_robots.begin(), options.trace_robots.end()));
    runner.runtime().set_trace(&*trace);
  }
  // The files are written as the run goes; the picture is drawn from what a sink keeps of
  // the rows (sim/run_files.h).
  runner.set_overrides({options.params, options.seed, options.duration});
  std::optional<sim::RunFileSink> files;
  std::optional<sim::TrajectorySvgSink> picture;
  std::optional<sim::LaserFileSink> laser;
  if (!options.out_dir.empty()) {
    files.emplace(options.out_dir);
    picture.emplace((std::filesystem::path(options.out_dir) / "trajectory.svg").string());
    runner.add_sink(*files);  // first: its begin() makes the folder
    runner.add_sink(*picture);
  }
  if (std::count(options.record.begin(), options.record.end(), "laser")) {
    laser.emplace((std::filesystem::path(options.out_dir) / "laser.jsonl").string());
    runner.add_sink(*laser);
  }
  auto problem = [&] {
    if (files && !files->error().empty()) return files->error();
    if (picture && !picture->error().empty()) return picture->error();
    if (laser && !laser->error().empty()) return laser->error();
    return std::string();
  };
  if (options.verbose) describe_robots(*spec, err);
  // SIGINT and SIGTERM stop the run at a wave boundary (the console's row() asks the
  // runner); it is then finished as it stands, so its files hold the run so far.
  RunConsole console(err, runner, console_options(options, err));
  runner.add_sink(console);
  int stopped_by = 0;
  {
    StopSignals signals;  // until the run returns: a second Ctrl-C while finishing kills
    runner.start();
    if (problem().empty()) runner.run();
    stopped_by = StopSignals::received();
  }
  console.clear();
  if (!problem().empty()) {
    err << "formica: " << problem() << "\n";
    return kExitFailed;
  }
  runner.finish();
  std::string page_problem = problem();
  const bool page = page_problem.empty() && write_page(*spec, options, page_problem, err);
  return report_scenario(runner, options, page_problem, stopped_by, page, out, err);
}

}  // namespace formica::cli
