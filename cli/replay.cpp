// `formica replay RUN_DIR`: a recorded run made again, headless, from run.json (the scenario,
// seed, duration and overrides) and inputs.jsonl (what came from outside the scenario file,
// at the exact times it took effect), then compared with summary.json's hashes.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/load/loader.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr std::string_view kReplay = "replay";

// One line of inputs.jsonl, read back.
struct RecordedInput {
  Time t = 0;
  std::string kind;  // operator, param, diagram
  sim::OperatorInput input;
  std::string robot;
  std::string block;  // a param edit of a block's parameter
  std::string name;
  Value value;
  std::string file;
  std::string text;
};

// What a run folder holds for a replay.
struct RecordedRun {
  json run;      // run.json
  json summary;  // summary.json
  std::vector<RecordedInput> inputs;
};

// The file as JSON, or why not ("DIR/run.json is missing").
std::string read_json(const fs::path& file, const char* what, json& into) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    return file.parent_path().string() + " is not a finished run: it has no " +
           file.filename().string() + " (" + what + ")";
  }
  std::ifstream in(file, std::ios::binary);
  into = json::parse(in, nullptr, false);
  if (into.is_discarded() || !into.is_object()) return file.string() + " is not a JSON object";
  return {};
}

std::string check_run_json(const fs::path& file, const json& run) {
  if (run.value("format", "") != sim::kRunFormat) {
    return file.string() + " is not " + sim::kRunFormat + " (its \"format\" is " +
           run.value("format", json("none")).dump() + ")";
  }
  const bool ok = run.contains("file") && run["file"].is_string() &&
                  run.contains("file_absolute") && run["file_absolute"].is_string() &&
                  run.contains("seed") && run["seed"].is_number_unsigned() &&
                  run.contains("duration_ns") && run["duration_ns"].is_number_integer() &&
                  run.contains("overrides") && run["overrides"].is_object() &&
                  run["overrides"].value("params", json::array()).is_array();
  if (!ok) {
    return file.string() +
           " lacks what a replay needs: \"file\", \"file_absolute\", \"seed\", "
           "\"duration_ns\" and \"overrides\"";
  }
  for (const auto& p : run["overrides"].value("params", json::array())) {
    if (!p.is_string()) return file.string() + ": overrides.params must be strings";
  }
  return {};
}

std::string check_summary(const fs::path& file, const json& s) {
  for (const char* key : {"trajectory_hash", "world_hash"}) {
    if (!s.contains(key) || !s[key].is_string()) {
      return file.string() + " has no \"" + key + "\" to compare with";
    }
  }
  if (!s.contains("duration") || !s["duration"].is_number() || s["duration"] < 0) {
    return file.string() + " has no \"duration\" (the simulated seconds the run reached)";
  }
  return {};
}

// An operator line's axes and buttons; false when one is not a number or a boolean.
bool operator_values(const json& line, sim::OperatorInput& in) {
  const json axes = line.value("axes", json::object());
  const json buttons = line.value("buttons", json::object());
  if (!axes.is_object() || !buttons.is_object()) return false;
  for (const auto& [k, v] : axes.items()) {
    if (!v.is_number()) return false;
    in.axes[k] = v.get<double>();
  }
  for (const auto& [k, v] : buttons.items()) {
    if (!v.is_boolean()) return false;
    in.buttons[k] = v.get<bool>();
  }
  return true;
}

bool string_field(const json& line, const char* key, std::string& into) {
  if (!line.contains(key) || !line[key].is_string()) return false;
  into = line[key].get<std::string>();
  return true;
}

// A `param` line's robot, block, name and value, or a `diagram` line's robot, file and text.
std::string edit_values(const json& line, const std::string& where, RecordedInput& into) {
  if (!string_field(line, "robot", into.robot)) return where + ": no \"robot\" (a string)";
  if (into.kind == "diagram") {
    if (!string_field(line, "file", into.file) || !string_field(line, "text", into.text)) {
      return where + ": a diagram edit needs \"file\" and \"text\" (strings)";
    }
    return {};
  }
  if (!string_field(line, "name", into.name)) return where + ": no \"name\" (a string)";
  if (line.contains("block") && !string_field(line, "block", into.block)) {
    return where + ": \"block\" must be a string (a block path)";
  }
  auto value = line.contains("value")
                   ? value_from_json(nlohmann::ordered_json::parse(line["value"].dump()))
                   : std::nullopt;
  if (!value) return where + ": no \"value\" (a Formica value)";
  into.value = *value;
  return {};
}

// Line `n` of inputs.jsonl, or why it cannot be replayed.
std::string read_input_line(const std::string& text, const std::string& where, Time after,
                            RecordedInput& into) {
  const json line = json::parse(text, nullptr, false);
  if (line.is_discarded() || !line.is_object()) return where + ": not a JSON object";
  if (!line.contains("t_ns") || !line["t_ns"].is_number_integer()) {
    return where + ": no \"t_ns\" (the time in whole nanoseconds)";
  }
  into.t = line["t_ns"].get<Time>();
  if (into.t <= 0 || into.t < after) {
    return where + ": t_ns " + std::to_string(into.t) +
           " is not after 0 and the line before (inputs are in time order)";
  }
  into.kind = line.value("kind", "");
  if (into.kind == "param" || into.kind == "diagram") return edit_values(line, where, into);
  if (into.kind != "operator")
    return where + ": unknown kind " + line.value("kind", json("none")).dump();
  if (!operator_values(line, into.input)) {
    return where + ": \"axes\" must map names to numbers and \"buttons\" names to booleans";
  }
  return {};
}

std::string read_inputs(const fs::path& file, std::vector<RecordedInput>& inputs) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    return file.parent_path().string() +
           " is not a run Formica can replay: it has no inputs.jsonl (every run folder has one, "
           "empty when nothing came from outside)";
  }
  std::ifstream in(file, std::ios::binary);
  size_t n = 0;
  for (std::string text; std::getline(in, text);) {
    ++n;
    if (text.empty()) continue;
    RecordedInput input;
    const Time after = inputs.empty() ? 0 : inputs.back().t;
    auto why = read_input_line(text, file.string() + ":" + std::to_string(n), after, input);
    if (!why.empty()) return why;
    inputs.push_back(std::move(input));
  }
  return {};
}

// Everything of the folder a replay reads, or why it is not a run.
std::string read_recorded(const fs::path& dir, RecordedRun& rec) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "'" + dir.string() + "' is not a folder";
  if (auto why = read_json(dir / "run.json", "what was run: formica run --out writes it", rec.run);
      !why.empty()) {
    return why;
  }
  if (auto why = check_run_json(dir / "run.json", rec.run); !why.empty()) return why;
  if (auto why = read_json(dir / "summary.json", "the run did not finish", rec.summary);
      !why.empty()) {
    return why;
  }
  if (auto why = check_summary(dir / "summary.json", rec.summary); !why.empty()) return why;
  return read_inputs(dir / "inputs.jsonl", rec.inputs);
}

// Compares each row with the recorded trajectory.csv's line, as the rows come: the first
// time they differ (to its 6 decimals).
class TrajectoryComparer : public sim::RunSink {
 public:
  explicit TrajectoryComparer(const fs::path& csv) : in_(csv, std::ios::binary) {
    std::string header;
    if (in_) std::getline(in_, header);
  }
  void begin(const sim::RunHeader& header) override { header_ = header; }
  void row(const sim::TrajectoryRow& row) override {
    if (first_difference_ || !in_) return;
    std::string recorded;
    const bool have = static_cast<bool>(std::getline(in_, recorded));
    if (!have || recorded + "\n" != sim::trajectory_csv_line(header_, row)) {
      first_difference_ = row.t;
      robot_ = header_.robots[static_cast<size_t>(row.robot)].name;
    }
  }
  bool readable() const { return in_.is_open(); }
  const std::optional<Time>& first_difference() const { return first_difference_; }
  const std::string& robot() const { return robot_; }

 private:
  std::ifstream in_;
  sim::RunHeader header_;
  std::optional<Time> first_difference_;
  std::string robot_;
};

// The scenario of run.json with its overrides, or null (the reason on err).
std::optional<sim::ScenarioSpec> recorded_scenario(const json& run, std::ostream& err) {
  std::string file = run["file_absolute"].get<std::string>();
  std::error_code ec;
  if (!fs::exists(file, ec)) file = run["file"].get<std::string>();
  Diagnostics diags;
  auto spec = sim::load_scenario_file(file, diags);
  if (!spec || diags.has_errors()) {
    err << format_diagnostics(diags) << "formica: replay: the scenario " << file
        << " does not load as it did\n";
    return std::nullopt;
  }
  const auto params = run["overrides"].value("params", std::vector<std::string>{});
  if (std::string why; !apply_scenario_params(*spec, params, why)) {
    err << "formica: replay: the run's override no longer applies: " << why << "\n";
    return std::nullopt;
  }
  spec->world.seed = run["seed"].get<uint64_t>();
  spec->duration = run["duration_ns"].get<Time>();
  return spec;
}

sim::RunOverrides recorded_overrides(const json& run) {
  const json& o = run["overrides"];
  sim::RunOverrides out;
  out.params = o.value("params", std::vector<std::string>{});
  if (o.contains("seed") && o["seed"].is_number_unsigned()) out.seed = o["seed"].get<uint64_t>();
  if (o.contains("duration") && o["duration"].is_number()) {
    out.duration = o["duration"].get<double>();
  }
  return out;
}

std::string seconds_text(Time t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << to_seconds(t);
  return s.str();
}

// "trajectory_hash 1f36.. (recorded 5e2c..)", or "trajectory_hash same".
std::string hash_difference(const char* key, const std::string& got, const json& recorded) {
  const std::string was = recorded[key].get<std::string>();
  return std::string(key) + (got == was ? " same" : " " + got + " (recorded " + was + ")");
}

// The verdict line: identical (stdout) or what differs (stderr).
int verdict(const RecordedRun& rec, const nlohmann::ordered_json& got,
            const TrajectoryComparer& rows, const ReplayOptions& options, std::ostream& out,
            std::ostream& err) {
  const std::string trajectory = got["trajectory_hash"].get<std::string>();
  const std::string world = got["world_hash"].get<std::string>();
  if (trajectory == rec.summary["trajectory_hash"] && world == rec.summary["world_hash"]) {
    if (!options.quiet) {
      out << "replay: identical (trajectory_hash " << trajectory << ", world_hash " << world
          << ")\n";
    }
    return kExitOk;
  }
  err << "replay: differs: " << hash_difference("trajectory_hash", trajectory, rec.summary) << ", "
      << hash_difference("world_hash", world, rec.summary);
  if (rows.first_difference()) {
    err << "; trajectory.csv first differs at t = " << seconds_text(*rows.first_difference())
        << " s (" << rows.robot() << ")";
  } else if (rows.readable()) {
    err << "; trajectory.csv is the same to its 6 decimals";
  }
  const std::string version = rec.run.value("formica", "");
  if (version != sim::formica_version()) {
    err << " (recorded by formica " << version << ", replayed by " << sim::formica_version() << ")";
  }
  err << "\n";
  return kExitFailed;
}

// A recorded input given back to the runner at its time.
void give_back(sim::ScenarioRunner& runner, RecordedInput& in) {
  if (in.kind == "operator") {
    runner.operator_input_at(in.t, std::move(in.input));
    return;
  }
  const int robot = runner.find_robot(in.robot);
  if (robot < 0) throw std::invalid_argument("the scenario has no robot '" + in.robot + "'");
  if (in.kind == "diagram") {
    runner.edit_diagram_at(in.t, robot, std::move(in.file), std::move(in.text));
  } else if (in.block.empty()) {
    runner.edit_param_at(in.t, robot, std::move(in.name), std::move(in.value));
  } else {
    runner.edit_block_param_at(in.t, robot, std::move(in.block), std::move(in.name),
                               std::move(in.value));
  }
}

}  // namespace

int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err) {
  const fs::path dir = options.run_dir;
  std::error_code ec;
  if (!options.out_dir.empty() && fs::exists(options.out_dir, ec) &&
      fs::equivalent(options.out_dir, dir, ec)) {
    return usage_error(err, kReplay, "--out " + options.out_dir + " is RUN_DIR itself");
  }
  RecordedRun rec;
  if (auto why = read_recorded(dir, rec); !why.empty()) {
    err << "formica: " << why << "\n";
    return kExitUsage;
  }
  auto spec = recorded_scenario(rec.run, err);
  if (!spec) return kExitFailed;
  Diagnostics diags;
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  err << format_diagnostics(diags);
  if (!runner.ok()) return kExitFailed;
  runner.set_overrides(recorded_overrides(rec.run));
  try {
    for (auto& in : rec.inputs) give_back(runner, in);
  } catch (const sim::EditRefused& e) {
    err << format_diagnostics(e.diagnostics())
        << "formica: replay: " << (dir / "inputs.jsonl").string() << ": " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    err << "formica: replay: " << (dir / "inputs.jsonl").string() << ": " << e.what() << "\n";
    return kExitFailed;
  }
  TrajectoryComparer rows(dir / "trajectory.csv");
  runner.add_sink(rows);
  std::optional<sim::RunFileSink> files;
  std::optional<sim::TrajectorySvgSink> picture;
  if (!options.out_dir.empty()) {
    files.emplace(options.out_dir);
    picture.emplace((fs::path(options.out_dir) / "trajectory.svg").string());
    runner.add_sink(*files);
    runner.add_sink(*picture);
  }
  // A run stopped early is replayed to where it stopped.
  const Time reached = from_seconds(rec.summary["duration"].get<double>());
  runner.run(std::min(reached, spec->duration));
  runner.finish();
  if (files && !files->error().empty()) {
    err << "formica: " << files->error() << "\n";
    return kExitFailed;
  }
  return verdict(rec, runner.summary(), rows, options, out, err);
}

}  // namespace formica::cli
