// The physics world: ground, obstacles and Pioneer 3-DX robots in ODE, stepped at a fixed
// rate, with the robots' sensors sampled at their own rates and discrete events collected
// for the scenario runner.
//
// A World is self-contained: its own ODE world, spaces, contact group and threading
// implementation, so several Worlds can live in one process and be stepped on different
// threads (one thread per World at a time). Same definitions, same seed, same sequence of
// calls: bit-identical state, on any thread.
//
//   World world({.seed = 7});
//   world.add_obstacle({.shape = ObstacleShape::Box, .pose = {0, 3, 0}});
//   int r = world.add_robot({.name = "leader"});
//   world.robot(r).drive().set_power(0.5, 0.5);
//   world.step_until(2 * kSecond);
//   world.drain_events(events);
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim/contacts.h"
#include "sim/events.h"
#include "sim/obstacle.h"
#include "sim/robot.h"
#include "sim/spatial_grid.h"

struct dxGeom;
struct dxJointGroup;
struct dxSpace;
struct dxThreadingImplementation;
struct dxWorld;

namespace formica::sim {

struct Vec3 {
  double x = 0;
  double y = 0;
  double z = 0;
};

struct WorldDef {
  double step = 0.01;  // s; rounded to whole nanoseconds
  uint64_t seed = 0;   // every sensor's noise derives from it
  Vec3 gravity{0, -9.81, 0};
  double ground_friction = 1.0;
  double erp = 0.2;   // ODE joint error reduction
  double cfm = 1e-5;  // ODE constraint force mixing
  double contact_erp = 0.2;
  double contact_cfm = 1e-5;
  int contact_gap_steps = 10;  // a pair apart this long ends its collision episode
  double grid_cell = 2.0;      // m, cell of the footprint grid behind lasers and clearance
  bool profile = false;        // time each phase of step() into profile()
};

/// Empty if the definition is usable, else what is wrong with it.
std::string validate(const WorldDef& def);

/// Wall-clock seconds spent in each phase of step(), when WorldDef::profile is on.
struct WorldProfile {
  int64_t steps = 0;
  int64_t scans = 0;
  int64_t touches = 0;  // chassis contacts with robots or obstacles, summed over steps
  double drive = 0;     // motor setpoints
  double collide = 0;   // ODE collision detection and contact joints
  double physics = 0;   // dWorldStep
  double contacts = 0;  // bumpers and collision episodes
  double sensors = 0;   // GPS, compass, odometry
  double laser = 0;     // footprint grid and scans
};

/// How close a robot is to its surroundings, in the plane (0 when touching).
struct Clearance {
  double to_robot = std::numeric_limits<double>::infinity();
  int nearest_robot = -1;
  double to_obstacle = std::numeric_limits<double>::infinity();
  ObstacleId nearest_obstacle;
};

class World {
 public:
  /// Throws std::invalid_argument if validate(def) fails.
  explicit World(const WorldDef& def = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // --- Building --------------------------------------------------------------------------
  /// Adds a robot; its index (0, 1, ...) names it from then on and seeds its sensors.
  /// Throws std::invalid_argument if validate(def) fails.
  int add_robot(const RobotDef& def);
  /// Adds an obstacle. Throws std::invalid_argument if validate(def) fails.
  ObstacleId add_obstacle(const ObstacleDef& def);

  // --- Time ------------------------------------------------------------------------------
  /// Takes the readings due at the current time (t = 0 for a new world), so sensors read
  /// at first + k * period exactly. Call it once the world is built; step() calls it if
  /// you have not. A robot added later takes its first readings at the next step.
  void start();
  /// Advances one physics step: drive commands given since the last step act, physics
  /// runs, then bumpers, collisions and every sensor due at the new time are updated.
  void step();
  /// Steps until now() >= t; returns the number of steps taken.
  int64_t step_until(Time t);
  Time now() const { return context_.now; }
  Time step_length() const { return step_; }
  int64_t step_count() const { return steps_; }

  // --- Queries ---------------------------------------------------------------------------
  int robot_count() const { return static_cast<int>(robots_.size()); }
  /// Throws std::out_of_range for an index that names no robot (so does every function
  /// below that takes a robot index).
  Robot& robot(int index) { return *robots_[checked(index, "World::robot")]; }
  const Robot& robot(int index) const { return *robots_[checked(index, "World::robot")]; }
  /// The obstacle, or null if the handle is stale (removed) or invalid.
  const Obstacle* obstacle(ObstacleId id) const;
  /// Live obstacles in slot order.
  std::vector<ObstacleId> obstacles() const;
  /// Footprints of every robot (index order) then every live obstacle, as of now.
  const std::vector<Footprint>& footprints() const;
  /// Per robot, the nearest other robot and obstacle within `search_radius` (m, at least 0)
  /// of its outline, by plan distance between footprints whose height bands overlap.
  std::vector<Clearance> min_clearance(double search_radius = 10.0) const;
  /// FNV-1a over the bits of every body's position, orientation and velocities, and time.
  uint64_t state_hash() const;
  const WorldProfile& profile() const { return profile_; }
  const WorldDef& def() const { return def_; }

  // --- Outboxes --------------------------------------------------------------------------
  /// Appends the events since the last drain, in the order they happened, and forgets them.
  void drain_events(std::vector<WorldEvent>& out);
  /// Appends the sensor readings since the last drain (by time, then robot, then sensor).
  void drain_sensor_updates(std::vector<SensorUpdate>& out);

  // --- Scenario edits --------------------------------------------------------------------
  /// Removes an obstacle; false if the handle is stale.
  bool remove_obstacle(ObstacleId id);
  /// Teleports an obstacle and stops it; false if the handle is stale. Throws
  /// std::invalid_argument for a pose that is not finite.
  bool move_obstacle(ObstacleId id, Pose pose);
  /// Stops a robot dead: drive disabled for good, every body's velocity zeroed. The robot
  /// stays in the world as a body the others must avoid; its sensors keep working.
  void kill_robot(int index);
  void set_gps_dropout(int index, bool on) {
    robots_[checked(index, "World::set_gps_dropout")]->gps().set_dropout(on);
  }
  void set_laser_failed(int index, bool failed) {
    robots_[checked(index, "World::set_laser_failed")]->laser().set_failed(failed);
  }
  /// A bumper segment jammed pressed (Bumpers::set_stuck), or freed.
  void set_bumper_stuck(int index, int segment, bool stuck) {
    robots_[checked(index, "World::set_bumper_stuck")]->bumpers().set_stuck(segment, stuck);
  }
  /// A wheel that slips (Robot::set_wheel_slip); factor 1 grips again.
  void set_wheel_slip(int index, int side, double factor) {
    robots_[checked(index, "World::set_wheel_slip")]->set_wheel_slip(side, factor);
  }
  /// A drive that stops answering (Drive::set_hung), or answers again.
  void set_drive_hung(int index, bool hung) {
    robots_[checked(index, "World::set_drive_hung")]->drive().set_hung(hung);
  }

 private:
  // The index as a size_t, or std::out_of_range naming `fn`.
  size_t checked(int index, const char* fn) const {
    if (index < 0 || index >= robot_count()) [[unlikely]]
      no_robot(index, fn);
    return static_cast<size_t>(index);
  }
  [[noreturn]] void no_robot(int index, const char* fn) const;
  static void near_callback(void* data, dxGeom* a, dxGeom* b);
  void collide_pair(dxGeom* a, dxGeom* b);
  double friction_of(dxGeom* g) const;
  void ensure_grid() const;
  // Bumper states and odometry (after a step), then every sensor reading due now.
  void update_robots(bool stepped);

  WorldDef def_;
  Time step_;
  int64_t steps_ = 0;
  bool started_ = false;
  WorldContext context_;
  dxWorld* world_ = nullptr;
  dxSpace* space_ = nullptr;
  dxGeom* ground_ = nullptr;
  dxJointGroup* contact_group_ = nullptr;
  dxThreadingImplementation* threading_ = nullptr;
  std::vector<std::unique_ptr<Robot>> robots_;
  // Obstacle slots: a removed obstacle leaves a null slot whose generation moves on.
  std::vector<std::unique_ptr<Obstacle>> obstacles_;
  std::vector<uint32_t> generations_;
  std::vector<uint32_t> free_slots_;
  std::vector<ChassisContact> chassis_contacts_;
  CollisionEpisodes episodes_;
  // Footprints and their grid, rebuilt lazily once per step when a laser or a clearance
  // query needs them.
  mutable std::vector<Footprint> footprints_;
  mutable SpatialGrid grid_;
  mutable int64_t grid_step_ = -1;
  mutable bool grid_dirty_ = true;
  WorldProfile profile_;
};

}  // namespace formica::sim
