// Scenario files (format formica-scenario/1): the world, the robots with their diagrams,
// the operator's timeline, world events, the duration and the seed. Loaded into a plain
// ScenarioSpec and checked with the same diagnostics machinery as diagrams.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/core/value.h"
#include "sim/obstacle.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace formica::sim {

inline constexpr const char* kScenarioFormat = "formica-scenario/1";

/// The keys each object of a scenario file may have: the loader reports any other as E009,
/// and `formica schema` (cli/schema.cpp) allows exactly these, each with its type and doc.
namespace scenario_keys {
inline constexpr std::string_view kScenario[] = {"format",   "name",           "doc",   "duration",
                                                 "seed",     "control_period", "world", "robots",
                                                 "operator", "events",         "expect"};
inline constexpr std::string_view kWorld[] = {"step", "ground_friction", "obstacles", "doc"};
inline constexpr std::string_view kObstacle[] = {"name",   "shape",    "length", "width",
                                                 "height", "radius",   "pose",   "movable",
                                                 "mass",   "friction", "doc"};
inline constexpr std::string_view kPose[] = {"x", "z", "heading", "heading_deg"};
inline constexpr std::string_view kRobot[] = {"name",    "model",  "start",   "colour", "color",
                                              "diagram", "params", "sensors", "doc"};
inline constexpr std::string_view kSensors[] = {"gps", "compass", "laser", "bumpers", "drive"};
inline constexpr std::string_view kGps[] = {"fitted",      "period",    "first",  "noise_sigma",
                                            "drift_sigma", "drift_tau", "dropout"};
inline constexpr std::string_view kCompass[] = {"fitted", "period", "first", "noise_sigma"};
inline constexpr std::string_view kLaser[] = {"fitted",      "period",    "first",
                                              "noise_sigma", "max_range", "rays"};
inline constexpr std::string_view kBumpers[] = {"fitted"};
inline constexpr std::string_view kDrive[] = {"max_wheel_speed", "max_wheel_accel",
                                              "max_wheel_torque"};
inline constexpr std::string_view kOperator[] = {"robot", "live", "timeline", "doc"};
inline constexpr std::string_view kTimelineStep[] = {"at", "axes", "buttons", "answer", "doc"};
inline constexpr std::string_view kEvent[] = {"at",   "do",      "robot", "obstacle", "pose",
                                              "with", "segment", "wheel", "factor",   "doc"};
inline constexpr std::string_view kExpect[] = {
    "max_collisions",  "min_clearance",  "max_formation_error", "max_formation_rms",
    "formations_seen", "steady_after",   "settle_after_switch", "doc",
    "filter_improves", "reach",          "max_distance_at_end", "events_seen",
    "events_never",    "max_faults",     "max_stopped",         "formation_recovers",
    "during",          "obstacle_at_end"};
inline constexpr std::string_view kReach[] = {"robot", "x", "z", "within", "by", "doc"};
inline constexpr std::string_view kObstacleAt[] = {"obstacle", "x", "z", "within", "doc"};
inline constexpr std::string_view kEndDistance[] = {"from", "within", "robots", "doc"};
inline constexpr std::string_view kDuring[] = {
    "after", "by", "robots", "doc", "max_speed", "min_travel", "max_formation_error"};
inline constexpr std::string_view kMaxStopped[] = {"while_moving", "seconds", "speed", "doc"};
inline constexpr std::string_view kRecovers[] = {"formation", "within", "by", "doc"};
/// An event expectation's own keys; the rest are the fields of its kind (run_event_kinds()).
inline constexpr std::string_view kEventMatch[] = {"kind", "after", "by", "doc"};
/// The values of "shape" and "model" the loader knows.
inline constexpr std::string_view kObstacleShapes[] = {"box", "cylinder"};
inline constexpr std::string_view kRobotModels[] = {"pioneer3dx"};
}  // namespace scenario_keys

struct RobotSpec {
  RobotDef def;
  std::string model = "pioneer3dx";
  std::string diagram;  // path, resolved relative to the scenario file
  std::map<std::string, Value> params;
  SourceLoc loc;
  SourceLoc diagram_loc;
  SourceLoc params_loc;
};

struct ObstacleSpec {
  ObstacleDef def;
  SourceLoc loc;
};

/// One entry of the operator's timeline: from `at` on, these axes and buttons hold; and
/// the person's answer to a prompt (ui.prompt), given to the earliest prompt still waiting.
struct OperatorStep {
  Time at = 0;
  std::map<std::string, double> axes;
  std::map<std::string, bool> buttons;
  std::optional<std::string> answer;
};

enum class EventKind {
  RemoveObstacle,
  MoveObstacle,
  KillRobot,
  GpsDropoutStart,
  GpsDropoutEnd,
  LaserFail,
  LaserRestore,
  RadioLoss,     // the robot's radio, or its link `with` one robot, goes silent both ways
  RadioRestore,  // that link, or the whole radio, hears again
  BumperStuck,   // bumper `segment` reads pressed whatever touches it
  BumperRelease,
  WheelSlip,    // a wheel grips with only `factor` of its surface speed (1: grips again)
  DriveHang,    // the drive stops answering; the robot coasts to a stop
  DriveResume,  // it answers again
};

struct ScenarioEvent {
  Time at = 0;
  EventKind kind = EventKind::RemoveObstacle;
  std::string target;  // robot or obstacle name
  Pose pose;           // move_obstacle
  std::string with;    // radio_loss, radio_restore: the other end of the link; empty: all
  int segment = 2;     // bumper_stuck, bumper_release: the front segment unless given
  int wheel = 0;       // wheel_slip: 0 left, 1 right
  double factor = 1;   // wheel_slip
  SourceLoc loc;
};

/// Declared expectations (the scenario's "expect" section, docs/runs.md), checked against
/// what a run measured by check_expectations() (sim/expectations.h): `formica test` and
/// PaperScenarioExpect.MeetsItsExpectations (tests/sim/paper_scenarios_test.cpp) both call it.
/// "reach": a robot is within `within` m of (x, z) at every trajectory row from `by` s on,
/// to the end of the run: it got there by then and stayed (a robot that stops on a waypoint).
struct ReachExpectation {
  std::string robot;
  double x = 0;
  double z = 0;
  double within = 0;  // m
  double by = 0;      // s
};

/// "max_distance_at_end": at the last trajectory row, every robot (or those listed) is
/// within `within` m of robot `from`, centre to centre.
struct EndDistanceExpectation {
  std::string from;
  double within = 0;                // m
  std::vector<std::string> robots;  // empty: every robot but `from`
};

/// "obstacle_at_end": at its last obstacles.csv row, the movable obstacle `obstacle` is
/// within `within` m of (x, z), centre to centre: a robot that moved it put it back.
struct ObstacleEndExpectation {
  std::string obstacle;
  double x = 0;
  double z = 0;
  double within = 0;  // m
};

/// An entry of "during": bounds on what the robots listed (empty: every robot) do in the
/// trajectory rows from `after` to `by` s, inclusive: each row's formation_error (rows
/// without one are left out), the speed between two successive rows of a robot (both in
/// the window), and the path length a robot covers in the window. A fault's window: a
/// robot that stops (max_speed), goes on (min_travel), keeps its place.
struct WindowExpectation {
  double after = 0;  // s
  double by = 0;     // s
  std::vector<std::string> robots;
  std::optional<double> max_formation_error;  // m
  std::optional<double> max_speed;            // m/s
  std::optional<double> min_travel;           // m
};

/// "max_stopped": no robot but `while_moving` stands still for more than `seconds` in a row
/// while `while_moving` moves (a robot stands still below `speed` m/s and 0.1 rad/s; speeds
/// from successive trajectory rows). Killed robots are left out from their death on.
struct StoppedExpectation {
  std::string while_moving;
  double seconds = 0;   // s
  double speed = 0.02;  // m/s
};

/// "formation_recovers": each time the leader switches to `formation` (its first
/// announcement, at the start, is no switch), every robot's formation_error is below
/// `within` m at every trajectory tick from `by` s after the switch to the next one (or the
/// end); a window that the next switch or the end cuts shorter than `by` is not judged.
struct RecoveryExpectation {
  std::string formation;
  double within = 0;  // m
  double by = 0;      // s
};

/// An entry of "events_seen" or "events_never": events.jsonl lines of `kind` whose fields
/// equal those given ("message" matches when the event's message contains the text),
/// between `after` and `by` s, inclusive.
struct EventExpectation {
  std::string kind;
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  std::optional<double> after;  // s
  std::optional<double> by;     // s
};

struct Expectations {
  bool declared = false;  // the file has an "expect" section
  std::optional<int> max_collisions;
  std::optional<double> min_clearance;        // m, robot to anything
  std::optional<double> max_formation_error;  // m, steady state
  std::optional<double> max_formation_rms;    // m, steady state
  std::vector<std::string> formations_seen;   // in order, e.g. ["square", "line", "square"]
  std::vector<ReachExpectation> reach;
  std::vector<EndDistanceExpectation> max_distance_at_end;
  std::vector<ObstacleEndExpectation> obstacle_at_end;
  std::vector<WindowExpectation> during;
  std::optional<StoppedExpectation> max_stopped;
  std::optional<RecoveryExpectation> formation_recovers;
  std::vector<EventExpectation> events_seen;
  std::vector<EventExpectation> events_never;
  int max_faults = 0;              // unhandled block faults; checked whenever declared
  double steady_after = 0;         // s: errors before this are the transient
  double settle_after_switch = 0;  // s after each formation switch left out of the error
  std::optional<std::string> filter_improves;  // a twin scenario; only the C++ test checks it
  nlohmann::ordered_json raw = nlohmann::ordered_json::object();  // all of it, for tests
};

struct ScenarioSpec {
  std::string file;
  std::string name;
  std::string doc;
  WorldDef world;
  Time duration = 10 * kSecond;
  Time control_period = 100 * kMillisecond;  // trajectory rows
  std::vector<ObstacleSpec> obstacles;
  std::vector<RobotSpec> robots;
  std::string operator_robot;  // who the operator drives
  // A human drives the operator's robot while the run goes (Formica Studio), through
  // ScenarioRunner::operator_input. The timeline still holds until an input replaces a value
  // (docs/runs.md, "The live operator"); a headless run of a live scenario has the timeline
  // alone.
  bool operator_live = false;
  std::vector<OperatorStep> operator_timeline;
  std::vector<ScenarioEvent> events;  // sorted by time, stable
  Expectations expect;
};

std::optional<ScenarioSpec> load_scenario_file(const std::string& path, Diagnostics& diags);
/// The same for text read from `path` already (the studio checks an editor's buffer so).
std::optional<ScenarioSpec> load_scenario_text(std::string_view text, const std::string& path,
                                               Diagnostics& diags);

const char* to_string(EventKind kind);
/// What an event's "do" may say, in the loader's order ("remove_obstacle", ...), and whether
/// that event names a "robot" (else an "obstacle").
struct EventTarget {
  std::string_view name;
  bool robot;
};
std::vector<EventTarget> event_targets();

}  // namespace formica::sim
