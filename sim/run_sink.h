// What a scenario run produces, as it happens. The runner talks to one RunSink while it
// runs and keeps nothing that grows with the run's length: every trajectory row and event
// goes to the sink the moment it is made, and the summary's figures are accumulated as the
// rows go by (docs/runs.md).
//
//   MemorySink memory;                 // or RunFileSink files("out/paper");
//   ScenarioRunner runner(spec, standard_library(), diags);
//   runner.add_sink(memory);
//   runner.run();                      // begin(), then row() and event() as they happen
//   runner.finish();                   // summary(), then end()
//
// The calls come in this order, on the thread that runs the scenario: begin once, rows,
// events, inputs and scans interleaved in time order (a row at t after every event and
// input up to t, the movable obstacles' rows after the robots'), then summary and end once,
// when the caller finishes the run. A run that is abandoned (a stopped run never
// finished, an exception) gives no summary and no end: a file sink's destructor still
// flushes what it has, so the files hold the run so far.
#pragma once

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "blocks/services.h"
#include "engine/core/time.h"
#include "sim/drive.h"
#include "sim/obstacle.h"
#include "sim/types.h"

namespace formica::sim {

/// The run folder's description of itself (run.json), and its format.
inline constexpr const char* kRunFormat = "formica-run/1";
/// This build's version ("0.1.0"), as run.json records it.
const char* formica_version();

/// A robot of the run, by index (TrajectoryRow::robot).
struct RunRobot {
  std::string name;
  std::string colour;   // SVG colour name or #rrggbb
  std::string diagram;  // its diagram file, as the scenario resolves it; empty for none
  Pose start;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();  // with the overrides
};

/// What the caller changed from the scenario file (`formica run`'s --param, --seed,
/// --duration): run.json keeps it so that `formica replay` makes the same run again.
struct RunOverrides {
  std::vector<std::string> params;  // "robot.name=value", as given
  std::optional<uint64_t> seed;
  std::optional<double> duration;  // s
};

/// What is known before the first step: enough to label rows, draw the world and run the
/// scenario again (run.json).
struct RunHeader {
  std::string scenario;                // ScenarioSpec::name
  std::string file;                    // the scenario file, as given
  std::string file_absolute;           // the same, absolute
  uint64_t seed = 0;                   // WorldDef::seed
  double physics_step = 0.01;          // s, WorldDef::step
  Time physics_step_ns = 0;            // the same, exact: World::step_length()
  Time control_period = 0;             // one trajectory row per robot this often
  Time duration = 0;                   // as planned; a stopped run ends earlier
  std::vector<RunRobot> robots;        // indexed by TrajectoryRow::robot
  std::vector<ObstacleDef> obstacles;  // at t = 0; timeline events move or remove them
  std::string operator_robot;          // empty: no operator
  bool operator_live = false;
  RunOverrides overrides;
};

/// One robot at one control tick: one line of trajectory.csv. The last three fields are
/// what the robot's diagram last said on its root outputs `target` and `formation_error`
/// (NaN until it says something; robot_outputs() in sim/runner.h).
struct TrajectoryRow {
  Time t = 0;
  int robot = 0;  // index into RunHeader::robots
  Pose pose;      // true pose of the axle middle
  WheelPair powers;
  std::string formation;  // root output `formation`, empty until it says one
  double target_x = NAN;
  double target_z = NAN;
  double formation_error = NAN;  // trajectory.csv's `error` column
};

/// A movable obstacle at one control tick: one line of obstacles.csv (`t,obstacle,x,z,heading`).
/// Static obstacles never move and get no rows; a removed one gets none after its removal.
struct ObstacleRow {
  Time t = 0;
  int obstacle = 0;  // index into RunHeader::obstacles
  Pose pose;         // of the base centre
};

/// What came into the run from outside the scenario file: one line of inputs.jsonl, `json`
/// the whole line. Kinds: "operator" (a live operator's axes and buttons,
/// ScenarioRunner::operator_input), "param" and "diagram" (a live edit of a robot's diagram,
/// ScenarioRunner::edit_param and the others; docs/runs.md).
/// `t` is the physics step it took effect at, exact; the line has it as "t" (seconds) and
/// "t_ns" (integer nanoseconds, what a replay reads).
struct RunInput {
  Time t = 0;
  nlohmann::ordered_json json;
  std::string kind() const { return json.value("kind", ""); }
};

/// A robot's laser scan as it is taken (RunSink::scan). Valid during the call only.
struct RobotScan {
  Time t = 0;
  int robot = 0;
  const LaserScan* scan = nullptr;
};

/// One line of events.jsonl: `json` is the whole line, {"t": s, "kind": .., ...} (the kinds
/// are listed in docs/runs.md); `t` is the same time, exact.
struct RunEvent {
  Time t = 0;
  nlohmann::ordered_json json;
  std::string kind() const { return json.value("kind", ""); }
};

/// A kind of events.jsonl line and the fields it has besides "t" and "kind" (docs/runs.md).
/// The runner logs only these; expectations on events ("events_seen") are checked against
/// this table when a scenario loads.
struct RunEventKind {
  const char* kind;
  std::vector<const char*> fields;
};
const std::vector<RunEventKind>& run_event_kinds();
/// The table's entry for a kind, or null.
const RunEventKind* find_run_event_kind(std::string_view kind);

/// A robot's steady-state formation error (summary.json formation_error.per_robot).
struct RobotErrorStats {
  std::string robot;
  double rms = 0;
  double max = 0;
  size_t samples = 0;
};

/// The figures of summary.json, exact (to_json() rounds them as the file does). Infinite
/// clearances and empty optionals are null in the file.
struct RunSummary {
  std::string scenario;
  uint64_t seed = 0;
  double duration = 0;         // s simulated: the planned duration, or less for a stopped run
  bool stopped_early = false;  // the run ended before its planned duration
  double physics_step = 0;
  size_t robots = 0;
  int collisions = 0;                     // collision episodes begun
  double min_robot_clearance = INFINITY;  // m, between chassis outlines, over every row
  double min_obstacle_clearance = INFINITY;
  // Formation error: root output `formation_error` after steady_after, leaving out the
  // settle_after_switch seconds that follow every formation switch.
  double steady_after = 0;
  double settle_after_switch = 0;
  std::optional<double> error_rms;  // over every robot's samples; none without samples
  std::optional<double> error_max;
  std::vector<RobotErrorStats> per_robot;  // robots with samples, by index
  std::vector<RunEvent> formation_switches;
  int faults = 0;  // unhandled block faults
  int bumper_presses = 0;
  uint64_t waves = 0;
  double wall_seconds = 0;
  double real_time_factor = 0;
  std::string trajectory_hash;  // FNV-1a of every row's t, pose and powers, exact bits
  std::string world_hash;       // World::state_hash() at the end

  /// summary.json, as written (`to_json().dump(2)` plus a newline).
  nlohmann::ordered_json to_json() const;
};

/// Receives a run as it happens. Every call has a default that does nothing, so a sink
/// overrides only what it needs. Calls must return quickly: the run waits for them.
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual void begin(const RunHeader& header) { (void)header; }
  virtual void row(const TrajectoryRow& row) { (void)row; }
  virtual void event(const RunEvent& event) { (void)event; }
  /// Movable obstacles, after the robots' rows of the same tick.
  virtual void obstacle(const ObstacleRow& row) { (void)row; }
  /// An input, when it takes effect (before the waves of that time).
  virtual void input(const RunInput& input) { (void)input; }
  /// Every laser scan, to a sink that wants them (asked once, when the run starts): they
  /// come often (each robot's every 250 ms by default), so only sinks that record them pay.
  virtual bool wants_scans() const { return false; }
  virtual void scan(const RobotScan& scan) { (void)scan; }
  virtual void summary(const RunSummary& summary) { (void)summary; }
  virtual void end() {}
};

/// Keeps everything it is given: for tests and short runs. Its memory grows with the run.
class MemorySink : public RunSink {
 public:
  void begin(const RunHeader& h) override { header = h; }
  void row(const TrajectoryRow& r) override { rows.push_back(r); }
  void event(const RunEvent& e) override { events.push_back(e); }
  void obstacle(const ObstacleRow& r) override { obstacle_rows.push_back(r); }
  void input(const RunInput& i) override { inputs.push_back(i); }
  void summary(const RunSummary& s) override { final_summary = s; }
  void end() override { ended = true; }

  /// The text the file sink writes for what this sink holds.
  std::string trajectory_csv() const;
  std::string events_jsonl() const;
  std::string obstacles_csv() const;
  std::string inputs_jsonl() const;

  RunHeader header;
  std::vector<TrajectoryRow> rows;
  std::vector<RunEvent> events;
  std::vector<ObstacleRow> obstacle_rows;
  std::vector<RunInput> inputs;
  std::optional<RunSummary> final_summary;
  bool ended = false;
};

/// Hands every call to several sinks, in the order they were added. Does not own them.
class FanOutSink : public RunSink {
 public:
  void add(RunSink& sink) { sinks_.push_back(&sink); }
  bool empty() const { return sinks_.empty(); }

  void begin(const RunHeader& h) override;
  void row(const TrajectoryRow& r) override;
  void event(const RunEvent& e) override;
  void obstacle(const ObstacleRow& r) override;
  void input(const RunInput& i) override;
  bool wants_scans() const override;
  void scan(const RobotScan& s) override;
  void summary(const RunSummary& s) override;
  void end() override;

 private:
  std::vector<RunSink*> sinks_;
};

/// The lines of the files, shared by every sink that writes them.
std::string trajectory_csv_header();  // "t,robot,x,z,...,error\n"
std::string trajectory_csv_line(const RunHeader& header, const TrajectoryRow& row);
std::string events_jsonl_line(const RunEvent& event);  // one JSON object and "\n"
std::string obstacles_csv_header();                    // "t,obstacle,x,z,heading\n"
std::string obstacles_csv_line(const RunHeader& header, const ObstacleRow& row);
std::string inputs_jsonl_line(const RunInput& input);
/// {"t", "robot", "angle_min", "angle_max", "max_range", "ranges": [mm, ...]} and "\n".
std::string laser_jsonl_line(const RunHeader& header, const RobotScan& scan);
/// run.json: the format, the version, the scenario file, seed, duration, overrides, the
/// operator, the robots and the obstacles at t = 0, the control period and physics step.
nlohmann::ordered_json run_json(const RunHeader& header);
/// An operator input line: {"t", "t_ns", "kind": "operator", "robot", "axes", "buttons"}.
RunInput operator_input_line(Time t, const std::string& robot,
                             const std::map<std::string, double>& axes,
                             const std::map<std::string, bool>& buttons);

}  // namespace formica::sim
