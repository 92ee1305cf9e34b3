// The scenario runner: couples the ODE world to the dataflow engine. One diagram instance
// per robot, all in one event queue; the world posts sensor notifications on their
// channels, diagrams command the drives, and commands act from the next physics step.
//
//   Diagnostics diags;
//   auto spec = load_scenario_file("diagrams/scenarios/paper.scenario.json", diags);
//   ScenarioRunner runner(*spec, standard_library(), diags);
//   RunFileSink files("out/paper");      // sim/run_files.h
//   runner.add_sink(files);
//   runner.run();                        // rows and events reach the sinks as they happen
//   runner.finish();                     // the summary, then end()
//
// The runner keeps nothing that grows with the run: rows and events go to its sinks
// (sim/run_sink.h), and the summary's figures are accumulated as the rows go by.
//
// What a robot diagram tells the runner is a declared interface: robot_outputs() below,
// the root outputs the runner reads by name, each with the type it must have. The runner
// checks them when it compiles the diagrams (E110 for a wrong type, W111 for the retired
// name `error`).
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/compile/compiler.h"
#include "engine/core/diagnostics.h"
#include "engine/run/runtime.h"
#include "sim/run_sink.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace formica::sim {

/// A root output of a robot diagram that the runner reads (docs/runs.md). A diagram
/// declares any of them it has something to say on; an output the runner does not know
/// is left alone.
struct RobotOutput {
  const char* name;
  Type type;        // the declared type must be assignable to it (int widens to number)
  const char* doc;  // what the diagram says on it
  const char* use;  // what the runner does with it
};
const std::vector<RobotOutput>& robot_outputs();
/// The runner's entry for a root output name, or null.
const RobotOutput* find_robot_output(std::string_view name);

/// A live operator's input (ScenarioRunner::operator_input): only the axes and buttons named
/// change; the others keep what they held.
struct OperatorInput {
  std::map<std::string, double> axes;  // each in [-1, 1]
  std::map<std::string, bool> buttons;
};

/// An edit of a running robot's diagram that does not check (ScenarioRunner::edit_param and
/// the others): the run is unchanged. diagnostics() are the edited diagram's own (with E110
/// for a root output of a type the runner cannot read).
class EditRefused : public std::runtime_error {
 public:
  EditRefused(const std::string& what, Diagnostics diagnostics)
      : std::runtime_error(what), diagnostics_(std::move(diagnostics)) {}
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

/// What the latest edit did (ScenarioRunner::last_edit).
struct EditReport {
  int robot = -1;
  Time at = 0;           // the physics step from which the robot runs the edited diagram
  bool applied = false;  // false while it waits for that step (given mid-step or for later)
  ScheduleReplacement replacement;         // once applied
  nlohmann::ordered_json to_json() const;  // {"t", "t_ns", "applied", "kept": {...}}
};

/// One wave that ScenarioRunner::step_wave() (or run() with a wave watch) ran.
struct WaveRun {
  InstanceId instance = 0;  // the robot's diagram instance in runtime()
  int robot = -1;           // index in spec().robots
  Instant at;               // the wave's time
  uint64_t wave = 0;        // Runtime::waves() after it: the wave's global number
  bool watch_hit = false;   // the wave watch returned true after it
};

class ScenarioRunner {
 public:
  /// Builds the world and compiles every robot's diagram. Check ok() afterwards; problems
  /// are in diags (E109 wraps a robot diagram's own diagnostics, E110 is a root output of
  /// the wrong type).
  ScenarioRunner(const ScenarioSpec& spec, const BlockRegistry& registry, Diagnostics& diags);
  ~ScenarioRunner();
  ScenarioRunner(const ScenarioRunner&) = delete;
  ScenarioRunner& operator=(const ScenarioRunner&) = delete;

  bool ok() const { return ok_; }

  /// Sends the run to `sink` too (not owned; it must outlive the run). Add sinks before
  /// the run starts: one added later misses what came before.
  void add_sink(RunSink& sink) { sinks_.add(sink); }
  /// Starts the world and the diagrams, sends begin() to the sinks and records t = 0.
  /// run() does this if you did not; calling it again does nothing.
  void start();
  /// Runs until the scenario's duration (or `until`, if given and earlier), or until
  /// request_stop(). Call it again to go on. Throws std::logic_error if the runner is not
  /// ok(), std::invalid_argument if `until` is before the world's now().
  void run(std::optional<Time> until = std::nullopt);
  /// Asks run() to return after the next physics step that records trajectory rows (at
  /// most one control period later): every wave up to that time has run, and the last
  /// rows' time is the world's. From any thread, a signal handler's flag or a sink. A
  /// stopped run stays stopped: finish() it to give the summary of the run so far.
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }
  /// Runs exactly one wave of one robot's diagram, stepping the world first (physics,
  /// scenario events, sensors) when no wave is due at the current physics step, and
  /// recording the rows of a step whose waves are all done. Nothing at the end of the
  /// scenario. Calls the wave watch if one is set. Waves run one at a time give exactly
  /// the run run() gives (same rows, events and hashes). Throws as run() does.
  std::optional<WaveRun> step_wave();
  /// Called after every wave with the instance it ran in; true stops the run there.
  using WaveWatch = std::function<bool(InstanceId)>;
  /// With a watch, run() goes wave by wave (Runtime::step) and returns as soon as the
  /// watch returns true, leaving the rest of that physics step's waves for the next run()
  /// or step_wave(). Without one (an empty function, the default) run() runs each physics
  /// step's waves with Runtime::run_until, as fast as before.
  void set_wave_watch(WaveWatch after_wave) { watch_ = std::move(after_wave); }
  bool has_wave_watch() const { return static_cast<bool>(watch_); }
  /// The last run() or step_wave() ended because the watch returned true.
  bool watch_hit() const { return watch_hit_; }
  /// Some waves of the current physics step have not run yet (after a watch stopped).
  bool mid_step() const { return in_step_; }
  /// The index in spec().robots of the robot named `name`, or -1.
  int find_robot(std::string_view name) const;
  /// The diagram instance of robot `robot`; nothing for a robot without a diagram. Throws
  /// std::out_of_range if there is no such robot.
  std::optional<InstanceId> robot_instance(int robot) const;
  /// The robot whose diagram instance is `id`, or -1.
  int robot_of_instance(InstanceId id) const;
  bool stop_requested() const { return stop_requested_.load(std::memory_order_relaxed); }
  /// What the caller changed from the scenario file (--param, --seed, --duration), for
  /// run.json (RunHeader::overrides). Before start(); it changes nothing of the run itself.
  void set_overrides(RunOverrides overrides) { header_.overrides = std::move(overrides); }

  /// The operator's input from outside the scenario file, from the next physics step on
  /// (world now + one step); returns that step's time. Every input reaches the sinks
  /// (RunSink::input, inputs.jsonl) with the time it took effect, after the timeline's steps
  /// of the same time, so a live input overrides them. Call it on the thread that runs the
  /// scenario, between run() calls or from a sink (the runner is not thread-safe). Works for
  /// any scenario with an operator, live or not. Throws std::logic_error without an
  /// operator or once finished, std::invalid_argument for an axis outside [-1, 1].
  Time operator_input(OperatorInput input);
  /// The same from the first physics step at or after `at`: how a replay gives the recorded
  /// inputs back at their times. `at` must be after now() and no earlier than an input
  /// already waiting (std::invalid_argument otherwise); returns the step's time.
  Time operator_input_at(Time at, OperatorInput input);

  // Live tuning: a robot's diagram edited while it runs (docs/runs.md, "Editing a running
  // diagram"). Each edit recompiles that robot's diagram alone, with every edit it had
  // before, checks it as at construction, and from the next physics step (returned) the
  // robot runs it: Runtime::replace_schedule carries state, events and variables over at
  // the wave boundary before that step. Given between two physics steps it is applied at
  // once (as it would be at the start of the next); given mid-step (a wave watch stopped
  // the run) it waits for the next step. Every edit reaches the sinks as an input (kinds
  // `param` and `diagram`) and an `edit` event. Throws EditRefused, changing nothing, for
  // an edit that does not check; std::out_of_range for no such robot; std::logic_error for
  // a robot without a diagram or a finished run. On the thread that runs the scenario.
  /// The robot's root diagram parameter (what the scenario's per-robot params set).
  Time edit_param(int robot, std::string name, Value value);
  /// A block's parameter, by block path (BlockMeta::path: "formation/target").
  Time edit_block_param(int robot, std::string block, std::string name, Value value);
  /// The text of the robot's diagram file or of a sub-diagram file it uses, in place of the
  /// file on disk (which is not touched).
  Time edit_diagram(int robot, std::string file, std::string text);
  /// The same from the first physics step at or after `at` (a replay's recorded edits):
  /// `at` must be after now() and no earlier than an edit already waiting.
  Time edit_param_at(Time at, int robot, std::string name, Value value);
  Time edit_block_param_at(Time at, int robot, std::string block, std::string name, Value value);
  Time edit_diagram_at(Time at, int robot, std::string file, std::string text);
  /// The latest edit, or null.
  const EditReport* last_edit() const { return last_edit_ ? &*last_edit_ : nullptr; }
  /// What the robot's diagram is compiled with now: the scenario's params and every edit.
  const CompileOptions& robot_options(int robot) const;
  /// The robots whose diagram is `file` or uses it as a sub-diagram (at any depth).
  std::vector<int> robots_using(const std::string& file) const;

  /// Sends the summary and end() to the sinks, once; later calls do nothing.
  void finish();
  bool finished() const { return finished_; }

  const ScenarioSpec& spec() const { return spec_; }
  World& world() { return *world_; }
  Runtime& runtime() { return *runtime_; }
  const RunHeader& header() const { return header_; }
  /// Trajectory rows recorded so far (one per robot per control tick).
  size_t rows_recorded() const { return rows_recorded_; }
  /// The figures of summary.json as of now (collisions, clearance, formation error...).
  RunSummary summary_figures() const;
  /// summary.json as of now: summary_figures().to_json().
  nlohmann::ordered_json summary() const { return summary_figures().to_json(); }

  /// Wall seconds spent stepping the world and running the diagrams' waves.
  double world_seconds() const { return world_seconds_; }
  double diagram_seconds() const { return diagram_seconds_; }

  // Used by the per-robot services. Throws std::out_of_range if `from_robot` is no robot.
  void publish(int from_robot, const std::string& topic, const Value& v);
  /// Whether a message from robot `from` reaches robot `to` (radio_loss, radio_restore):
  /// neither radio is off and their link is not down. Throws std::out_of_range for a robot
  /// that does not exist.
  bool radio_link_up(int from, int to) const;

 private:
  struct RobotState;
  // Running sums of one robot's steady-state formation error, in row order.
  struct ErrorSums {
    double sum = 0;
    double max = 0;
    size_t n = 0;
  };
  struct PendingInput {
    Time at = 0;
    OperatorInput input;
  };
  struct PendingEdit {
    Time at = 0;
    int robot = -1;
    std::shared_ptr<const Schedule> schedule;
    RunInput line;
  };
  using EditFn = std::function<void(CompileOptions&)>;
  Time edit(std::optional<Time> at, int robot, const EditFn& change, nlohmann::ordered_json line);
  Time edit_param_at_or_now(std::optional<Time> at, int robot, std::string name, Value value);
  Time edit_block_param_at_or_now(std::optional<Time> at, int robot, std::string block,
                                  std::string name, Value value);
  Time edit_diagram_at_or_now(std::optional<Time> at, int robot, std::string file,
                              std::string text);
  std::shared_ptr<const Schedule> compile_robot(int robot, const CompileOptions& options,
                                                Diagnostics& diags) const;
  void apply_edit(PendingEdit& edit);
  void apply_edits(Time t);
  void fill_header();
  void begin();
  void begin_step();
  bool run_waves();
  bool end_step();
  bool wave_due() const;
  WaveRun run_one_wave();
  void apply_due(Time t);
  void apply_event(const ScenarioEvent& e, nlohmann::ordered_json& line);
  void set_radio(const ScenarioEvent& e, int robot, bool up);
  void apply_inputs(Time t);
  void drain_world();
  void notify_motion(const WorldEvent& e);
  void dialog_message(int robot, DialogKind kind, const std::string& text);
  int64_t prompt(int robot, const std::string& text);
  static std::vector<PromptAnswers::Given> timeline_answers(const ScenarioSpec& spec);
  void record_obstacles(Time t);
  void record(Time t);
  void log(Time t, nlohmann::ordered_json event);

  ScenarioSpec spec_;
  RunHeader header_;
  FanOutSink sinks_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Runtime> runtime_;
  std::vector<std::unique_ptr<RobotState>> robots_;
  std::vector<ObstacleId> obstacles_;
  std::vector<WorldEvent> world_events_;
  std::vector<SensorUpdate> updates_;
  size_t next_event_ = 0;
  std::vector<bool> radio_off_;               // per robot: its whole radio is silent
  std::set<std::pair<int, int>> links_down_;  // (lower index, higher): that link is silent
  size_t next_operator_ = 0;
  int operator_robot_ = -1;
  std::deque<PendingInput> pending_inputs_;  // by time; a live operator's few at a time
  std::deque<PendingEdit> pending_edits_;    // by time
  std::optional<EditReport> last_edit_;
  const BlockRegistry* registry_ = nullptr;
  bool sinks_want_scans_ = false;
  Time next_row_ = 0;
  bool started_ = false;
  bool finished_ = false;
  // A physics step whose waves are not all run yet: its time.
  bool in_step_ = false;
  Time step_time_ = 0;
  WaveWatch watch_;
  bool watch_hit_ = false;
  std::vector<int> robot_of_instance_;  // per instance: index in robots_
  std::atomic<bool> stop_requested_{false};
  double wall_seconds_ = 0;
  double world_seconds_ = 0;
  double diagram_seconds_ = 0;

  // The summary's figures, accumulated as the run goes.
  size_t rows_recorded_ = 0;
  int collisions_ = 0;
  int faults_ = 0;
  int bumper_presses_ = 0;
  double min_robot_clearance_ = INFINITY;
  double min_obstacle_clearance_ = INFINITY;
  Time steady_after_ = 0;
  double settle_after_switch_ = 0;
  std::optional<Time> last_switch_;                    // the latest formation switch so far
  std::vector<RunEvent> formation_switches_;           // grows with switches only, not with time
  std::vector<ErrorSums> error_sums_;                  // per robot
  uint64_t trajectory_hash_ = 1469598103934665603ull;  // FNV-1a offset basis

  int channel_gps_ = 0;
  int channel_compass_ = 0;
  int channel_laser_ = 0;
  int channel_bumper_ = 0;
  int channel_operator_ = 0;
  int channel_motion_ = 0;
  int channel_answer_ = 0;
  PromptAnswers answers_;  // the operator timeline's answers to prompts
  bool ok_ = false;
};

}  // namespace formica::sim
