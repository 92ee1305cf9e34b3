// Scenario files (format formica-scenario/1): the world, the robots with their diagrams,
// the operator's timeline, world events, the duration and the seed. Loaded into a plain
// ScenarioSpec and checked with the same diagnostics machinery as diagrams.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/core/value.h"
#include "sim/obstacle.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace formica::sim {

inline constexpr const char* kScenarioFormat = "formica-scenario/1";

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

/// One entry of the operator's timeline: from `at` on, these axes and buttons hold.
struct OperatorStep {
  Time at = 0;
  std::map<std::string, double> axes;
  std::map<std::string, bool> buttons;
};

enum class EventKind {
  RemoveObstacle,
  MoveObstacle,
  KillRobot,
  GpsDropoutStart,
  GpsDropoutEnd,
  LaserFail,
  LaserRestore,
};

struct ScenarioEvent {
  Time at = 0;
  EventKind kind = EventKind::RemoveObstacle;
  std::string target;  // robot or obstacle name
  Pose pose;           // move_obstacle
  SourceLoc loc;
};

/// Declared expectations, checked against the run's summary (summary.json; `formica run`
/// prints it) by PaperScenarioExpect.MeetsItsExpectations, tests/sim/paper_scenarios_test.cpp.
/// "reach": a robot is within `within` m of (x, z) at every trajectory row from `by` s on,
/// to the end of the run: it got there by then and stayed (a robot that stops on a waypoint).
struct ReachExpectation {
  std::string robot;
  double x = 0;
  double z = 0;
  double within = 0;  // m
  double by = 0;      // s
};

struct Expectations {
  std::optional<int> max_collisions;
  std::optional<double> min_clearance;        // m, robot to anything
  std::optional<double> max_formation_error;  // m, steady state
  std::optional<double> max_formation_rms;    // m, steady state
  std::vector<std::string> formations_seen;   // in order, e.g. ["square", "line", "square"]
  std::vector<ReachExpectation> reach;
  double steady_after = 0;  // s: errors before this are the transient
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
  std::vector<OperatorStep> operator_timeline;
  std::vector<ScenarioEvent> events;  // sorted by time, stable
  Expectations expect;
};

std::optional<ScenarioSpec> load_scenario_file(const std::string& path, Diagnostics& diags);

const char* to_string(EventKind kind);

}  // namespace formica::sim
