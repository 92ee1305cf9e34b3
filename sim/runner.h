// The scenario runner: couples the ODE world to the dataflow engine. One diagram instance
// per robot, all in one event queue; the world posts sensor notifications on their
// channels, diagrams command the drives, and commands act from the next physics step.
//
//   Diagnostics diags;
//   auto spec = load_scenario_file("diagrams/scenarios/paper.scenario.json", diags);
//   ScenarioRunner runner(*spec, standard_library(), diags);
//   runner.run();
//   runner.write_outputs("out/paper");   // trajectory.csv, events.jsonl, summary.json
//
// Root outputs a robot diagram may declare, which the runner records per control tick:
// `formation` (string), `target` (vec2: where the robot wants to be) and `error` (number:
// its distance to the target). They fill trajectory.csv and the summary's metrics.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/core/diagnostics.h"
#include "engine/run/runtime.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace formica::sim {

struct TrajectoryRow {
  Time t = 0;
  int robot = 0;
  Pose2 pose;
  WheelPair powers;
  std::string formation;
  double target_x = NAN;
  double target_z = NAN;
  double error = NAN;
};

struct LoggedEvent {
  Time t = 0;
  nlohmann::ordered_json json;  // {"t": .., "kind": .., ...}
};

class ScenarioRunner {
 public:
  /// Builds the world and compiles every robot's diagram. Check ok() afterwards; problems
  /// are in diags (E109 wraps a robot diagram's own diagnostics).
  ScenarioRunner(const ScenarioSpec& spec, const BlockRegistry& registry, Diagnostics& diags);
  ~ScenarioRunner();
  ScenarioRunner(const ScenarioRunner&) = delete;
  ScenarioRunner& operator=(const ScenarioRunner&) = delete;

  bool ok() const { return ok_; }
  /// Runs until the scenario's duration (or `until`, if given and earlier). Throws
  /// std::logic_error if the runner is not ok(), std::invalid_argument if `until` is before
  /// the world's now().
  void run(std::optional<Time> until = std::nullopt);

  const ScenarioSpec& spec() const { return spec_; }
  World& world() { return *world_; }
  Runtime& runtime() { return *runtime_; }
  const std::vector<TrajectoryRow>& trajectory() const { return rows_; }
  const std::vector<LoggedEvent>& events() const { return events_; }
  /// The metrics of summary.json (collisions, clearance, formation error, switches).
  nlohmann::ordered_json summary() const;
  /// Writes trajectory.csv, events.jsonl, summary.json and trajectory.svg into dir, each
  /// atomically.
  /// Returns an empty string, or what went wrong.
  std::string write_outputs(const std::string& dir) const;
  std::string trajectory_csv() const;
  /// Obstacles, every robot's path, and the robots drawn every `every` seconds.
  std::string trajectory_svg(double every = 5.0) const;
  std::string events_jsonl() const;

  /// Wall seconds spent stepping the world and running the diagrams' waves.
  double world_seconds() const { return world_seconds_; }
  double diagram_seconds() const { return diagram_seconds_; }

  // Used by the per-robot services. Throws std::out_of_range if `from_robot` is no robot.
  void publish(int from_robot, const std::string& topic, const Value& v);

 private:
  struct RobotState;
  void apply_due(Time t);
  void drain_world();
  void record(Time t);
  void log(Time t, nlohmann::ordered_json event);

  ScenarioSpec spec_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Runtime> runtime_;
  std::vector<std::unique_ptr<RobotState>> robots_;
  std::vector<ObstacleId> obstacles_;
  std::vector<Time> killed_at_;  // per robot, -1 while alive
  std::vector<TrajectoryRow> rows_;
  std::vector<LoggedEvent> events_;
  std::vector<WorldEvent> world_events_;
  std::vector<SensorUpdate> updates_;
  size_t next_event_ = 0;
  size_t next_operator_ = 0;
  int operator_robot_ = -1;
  Time next_row_ = 0;
  double wall_seconds_ = 0;
  double world_seconds_ = 0;
  double diagram_seconds_ = 0;
  int collisions_ = 0;
  double min_robot_clearance_ = INFINITY;
  double min_obstacle_clearance_ = INFINITY;
  int channel_gps_ = 0;
  int channel_compass_ = 0;
  int channel_laser_ = 0;
  int channel_bumper_ = 0;
  int channel_operator_ = 0;
  bool ok_ = false;
};

}  // namespace formica::sim
