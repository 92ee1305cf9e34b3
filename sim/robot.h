// A simulated Pioneer 3-DX: a chassis box, two driven wheels on hinge joints with
// velocity motors, a frictionless rear caster, and its sensors. Each robot's collision geoms
// (the chassis box; any part added later goes there too) live in an ODE sub-space of their
// own, so the top-level space sees one entry per robot and never tests a robot against
// itself.
//
// The running gear touches nothing but the ground, the plane y = 0, so its contacts are
// made analytically (touch_ground) instead of through the collision spaces: exactly what
// ODE's sphere-plane collider would report, at a fraction of the cost with many robots.
// The chassis meets the ground the same way, through its bounding box, so the collision
// spaces only ever pair a robot with other robots and obstacles.
//
// Robot frame: the origin is the middle of the drive axle on the ground (the point the
// kinematic equations and pose() describe), +Z forward, +X left, +Y up.
#pragma once

#include <array>
#include <string>

#include "blocks/pioneer.h"
#include "blocks/services.h"
#include "sim/bumpers.h"
#include "sim/compass.h"
#include "sim/drive.h"
#include "sim/geometry2d.h"
#include "sim/gps.h"
#include "sim/laser.h"
#include "sim/odometry.h"

struct dxBody;
struct dxGeom;
struct dxJoint;
struct dxJointGroup;
struct dxSpace;
struct dxWorld;
struct dSurfaceParameters;

namespace formica::sim {

/// Body of a Pioneer 3-DX (docs/world.md gives the sources of each number).
struct ChassisDef {
  double length = 0.455;       // m, along the heading
  double width = 0.381;        // m, overall, wheels included
  double top = 0.237;          // m, overall height above the ground
  double clearance = 0.04;     // m, ground to the underside of the box
  double front = 0.210;        // m, axle to the front of the body
  double mass = 8.0;           // kg, everything but the two wheels
  double com_height = 0.12;    // m, batteries sit low
  double com_forward = -0.05;  // m, behind the axle so the caster carries some weight
  double friction = 0.3;       // chassis against obstacles and other robots
  double wheel_radius = 0.0975;
  double wheel_separation = pioneer3dx::kWheelSeparation;  // the paper
  double wheel_width = 0.047;   // inertia only: the wheel touches the ground as a sphere
  double wheel_mass = 0.5;      // kg each
  double wheel_friction = 1.0;  // rubber on the ground
  double caster_radius = 0.04;
  double caster_forward = -0.20;  // m, behind the axle
};

struct RobotDef {
  std::string name;
  Pose start;  // of the axle middle
  std::string colour = "grey";
  ChassisDef chassis;
  DriveDef drive;
  GpsDef gps;
  CompassDef compass;
  OdometryDef odometry;
  LaserDef laser;
  BumperDef bumpers;
};

/// Empty if the definition is usable, else what is wrong with it.
std::string validate(const RobotDef& def);

class Robot {
 public:
  Robot(const RobotDef& def, int index, WorldContext* context, dxWorld* world, dxSpace* space);
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  int index() const { return index_; }
  const std::string& name() const { return def_.name; }
  const RobotDef& def() const { return def_; }

  /// True pose of the axle middle, heading wrapped to (-pi, pi].
  Pose pose() const;
  /// Velocity of the axle middle in the ground plane (m/s).
  Vec2 velocity() const;
  /// Turn rate about +Y (rad/s); positive turns left (heading grows).
  double yaw_rate() const;
  /// Last accepted drive command, in [-1, 1] per wheel.
  WheelPair wheel_powers() const { return drive_.powers(); }
  /// Measured wheel surface speeds from the joints (m/s, positive forward).
  WheelPair wheel_speeds() const;
  /// Plan outline of the chassis and its height band.
  Footprint footprint() const;
  bool killed() const { return drive_.killed(); }

  Drive& drive() { return drive_; }
  const Drive& drive() const { return drive_; }
  Gps& gps() { return gps_; }
  const Gps& gps() const { return gps_; }
  Compass& compass() { return compass_; }
  const Compass& compass() const { return compass_; }
  Odometry& odometry() { return odometry_; }
  const Odometry& odometry() const { return odometry_; }
  Laser& laser() { return laser_; }
  const Laser& laser() const { return laser_; }
  Bumpers& bumpers() { return bumpers_; }
  const Bumpers& bumpers() const { return bumpers_; }

  /// The services a diagram instance of this robot uses. Radio and operator belong to the
  /// scenario runner and are left null; so are sensors the definition leaves unfitted.
  RobotServices services();

  // World side.
  void apply_drive(double dt);
  /// Contact joints between the robot and the ground plane `ground`: the running gear
  /// (two wheel spheres, the caster sphere) always, the chassis if it tips far enough.
  /// `surface` gives mode, ERP and CFM; friction is the robot's own.
  void touch_ground(dxWorld* world, dxJointGroup* group, dxGeom* ground,
                    const dSurfaceParameters& surface, double ground_friction);
  void after_step();      // integrates odometry
  void sample_sensors();  // GPS, compass and odometry readings due now
  void kill();
  /// A slipping wheel (0 left, 1 right): only `factor` in (0, 1] of its surface speed moves
  /// it over the ground (the rest slips at the contact, within the wheel's friction), so its
  /// encoder, and the odometry, count more travel than the robot makes. 1 grips again.
  /// Throws std::invalid_argument for another side or a factor outside (0, 1].
  void set_wheel_slip(int side, double factor);
  double wheel_slip(int side) const { return slip_.at(static_cast<size_t>(side)); }
  dxBody* chassis() const { return chassis_; }
  std::array<dxBody*, 3> bodies() const { return {chassis_, wheel_[0], wheel_[1]}; }
  /// Centre of the chassis box (bumper bearings are measured from here).
  Vec2 chassis_center() const;

 private:
  RobotDef def_;
  int index_;
  Drive drive_;
  Gps gps_;
  Compass compass_;
  Odometry odometry_;
  Laser laser_;
  Bumpers bumpers_;
  dxSpace* space_ = nullptr;
  dxBody* chassis_ = nullptr;
  dxGeom* box_ = nullptr;
  std::array<dxBody*, 2> wheel_{};  // left, right
  std::array<dxJoint*, 2> hinge_{};
  std::array<double, 2> last_angle_{};
  WheelPair applied_;                     // setpoints last written to the motors
  std::array<double, 2> slip_{1.0, 1.0};  // share of each wheel's surface speed that grips
  bool coasting_ = false;                 // motors unpowered: the drive hangs
};

}  // namespace formica::sim
