#include "sim/robot.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/ode_support.h"

namespace formica::sim {

namespace {

bool finite(double v) {
  return std::isfinite(v);
}
bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

// Robot-frame point to world, for a robot standing at `pose`.
void to_world(const dMatrix3 r, Pose pose, double x, double y, double z, dVector3 out) {
  const dVector3 local{x, y, z, 0};
  dMultiply0_331(out, r, local);
  out[0] += pose.x;
  out[2] += pose.z;
}

std::string validate_period(const char* what, bool fitted, Time period) {
  if (fitted && period <= 0) return std::string(what) + " period must be positive";
  return {};
}

}  // namespace

std::string validate(const RobotDef& def) {
  const ChassisDef& c = def.chassis;
  if (!finite(def.start.x) || !finite(def.start.z) || !finite(def.start.heading)) {
    return "robot start pose must be finite";
  }
  if (!positive(c.length) || !positive(c.width) || !positive(c.top) || !positive(c.mass) ||
      !positive(c.wheel_radius) || !positive(c.wheel_separation) || !positive(c.wheel_width) ||
      !positive(c.wheel_mass) || !positive(c.caster_radius)) {
    return "chassis sizes and masses must be positive";
  }
  if (!finite(c.clearance) || c.clearance < 0 || c.clearance >= c.top) {
    return "chassis clearance must lie in [0, top)";
  }
  if (!finite(c.front) || c.front <= 0 || c.front >= c.length) {
    return "chassis front must lie in (0, length)";
  }
  if (c.wheel_separation >= c.width) return "wheel separation must be less than the width";
  if (!finite(c.com_height) || !finite(c.com_forward) || !finite(c.caster_forward)) {
    return "chassis offsets must be finite";
  }
  if (!(c.friction >= 0) || !(c.wheel_friction >= 0)) return "friction must be >= 0";
  const DriveDef& d = def.drive;
  if (!positive(d.max_wheel_speed) || !positive(d.max_wheel_accel) ||
      !positive(d.max_wheel_torque)) {
    return "drive speed, acceleration and torque limits must be positive";
  }
  if (!(d.coast_torque >= 0) || !finite(d.coast_torque)) return "coast torque must be >= 0";
  for (const std::string& e : {validate_period("gps", def.gps.fitted, def.gps.period),
                               validate_period("compass", def.compass.fitted, def.compass.period),
                               validate_period("odometry", true, def.odometry.period),
                               validate_period("laser", def.laser.fitted, def.laser.period)}) {
    if (!e.empty()) return e;
  }
  if (!(def.gps.noise_sigma >= 0) || !(def.gps.drift_sigma >= 0) || !positive(def.gps.drift_tau) ||
      !(def.compass.noise_sigma >= 0) || !(def.laser.noise_sigma >= 0)) {
    return "noise sigmas must be >= 0 and the drift time constant positive";
  }
  const LaserDef& l = def.laser;
  if (l.rays < 1 || !positive(l.max_range) || !positive(l.field_of_view) ||
      l.field_of_view > 2 * std::numbers::pi || !finite(l.forward) || !finite(l.height)) {
    return "laser needs >= 1 ray, a positive range and a field of view in (0, 2 pi]";
  }
  if (!(def.bumpers.half_arc >= 0) || def.bumpers.release_steps < 1) {
    return "bumper half arc must be >= 0 and release_steps >= 1";
  }
  return {};
}

Robot::Robot(const RobotDef& def, int index, WorldContext* context, dxWorld* world, dxSpace* space)
    : def_(def),
      index_(index),
      drive_(def.drive, index, context, def.chassis.wheel_separation),
      gps_(def.gps, index, context),
      compass_(def.compass, index, context),
      odometry_(def.odometry, index, def.start, def.chassis.wheel_separation, context),
      laser_(def.laser, index, context),
      bumpers_(def.bumpers, index, context) {
  const ChassisDef& c = def.chassis;
  const Pose start = def.start;
  dMatrix3 r;
  ode::heading_rotation(r, start.heading);

  space_ = dSimpleSpaceCreate(space);
  dGeomSetCategoryBits(reinterpret_cast<dGeomID>(space_), ode::kChassis);
  dGeomSetCollideBits(reinterpret_cast<dGeomID>(space_), ode::kChassisCollides);

  // ODE wants a body's origin at its centre of mass, so the chassis body sits at the
  // centre of mass and its geoms are offset from it.
  const double box_height = c.top - c.clearance;
  const dVector3 com{0, c.com_height, c.com_forward, 0};
  chassis_ = dBodyCreate(world);
  dMass m;
  dMassSetBoxTotal(&m, c.mass, c.width, box_height, c.length);
  dBodySetMass(chassis_, &m);
  dVector3 p;
  to_world(r, start, com[0], com[1], com[2], p);
  dBodySetPosition(chassis_, p[0], p[1], p[2]);
  dBodySetRotation(chassis_, r);

  box_ = dCreateBox(space_, c.width, box_height, c.length);
  dGeomSetBody(box_, chassis_);
  dGeomSetOffsetPosition(box_, 0, c.clearance + box_height / 2 - com[1],
                         c.front - c.length / 2 - com[2]);
  dGeomSetData(box_, ode::encode({ode::Part::Chassis, static_cast<uint32_t>(index)}));
  dGeomSetCategoryBits(box_, ode::kChassis);
  dGeomSetCollideBits(box_, ode::kChassisCollides);

  dVector3 axle;
  const dVector3 local_x{1, 0, 0, 0};
  dMultiply0_331(axle, r, local_x);
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? c.wheel_separation / 2 : -c.wheel_separation / 2;
    dBodyID w = dBodyCreate(world);
    dMass wm;
    dMassSetCylinderTotal(&wm, c.wheel_mass, 1, c.wheel_radius, c.wheel_width);
    dBodySetMass(w, &wm);
    to_world(r, start, x, c.wheel_radius, 0, p);
    dBodySetPosition(w, p[0], p[1], p[2]);
    dBodySetRotation(w, r);
    // Wheel first: ODE's hinge rate is body1 minus body2 about the axis, so with the axis
    // pointing left a positive rate rolls the robot forward.
    dJointID j = dJointCreateHinge(world, nullptr);
    dJointAttach(j, w, chassis_);
    dJointSetHingeAnchor(j, p[0], p[1], p[2]);
    dJointSetHingeAxis(j, axle[0], axle[1], axle[2]);
    dJointSetHingeParam(j, dParamFMax, def.drive.max_wheel_torque);
    dJointSetHingeParam(j, dParamVel, 0);
    wheel_[side] = w;
    hinge_[side] = j;
    last_angle_[side] = dJointGetHingeAngle(j);
  }
}

Pose Robot::pose() const {
  const ChassisDef& c = def_.chassis;
  dVector3 p;
  dBodyGetRelPointPos(chassis_, 0, -c.com_height, -c.com_forward, p);
  return {p[0], p[2], ode::heading_of(dBodyGetRotation(chassis_))};
}

Vec2 Robot::velocity() const {
  const ChassisDef& c = def_.chassis;
  dVector3 v;
  dBodyGetRelPointVel(chassis_, 0, -c.com_height, -c.com_forward, v);
  return {v[0], v[2]};
}

double Robot::yaw_rate() const {
  return dBodyGetAngularVel(chassis_)[1];
}

WheelPair Robot::wheel_speeds() const {
  const double r = def_.chassis.wheel_radius;
  return {dJointGetHingeAngleRate(hinge_[0]) * r, dJointGetHingeAngleRate(hinge_[1]) * r};
}

Vec2 Robot::chassis_center() const {
  const dReal* p = dGeomGetPosition(box_);
  return {p[0], p[2]};
}

Footprint Robot::footprint() const {
  const ChassisDef& c = def_.chassis;
  Footprint f = Footprint::box(chassis_center(), ode::heading_of(dBodyGetRotation(chassis_)),
                               c.length, c.width);
  dReal aabb[6];
  dGeomGetAABB(box_, aabb);
  f.y_min = aabb[2];
  f.y_max = aabb[3];
  f.owner = BodyRef::robot(index_);
  return f;
}

RobotServices Robot::services() {
  RobotServices s;
  s.drive = &drive_;
  s.gps = def_.gps.fitted ? &gps_ : nullptr;
  s.compass = def_.compass.fitted ? &compass_ : nullptr;
  s.odometry = &odometry_;
  s.laser = def_.laser.fitted ? &laser_ : nullptr;
  s.bumpers = def_.bumpers.fitted ? &bumpers_ : nullptr;
  return s;
}

void Robot::touch_ground(dxWorld* world, dxJointGroup* group, dxGeom* ground,
                         const dSurfaceParameters& surface, double ground_friction) {
  const ChassisDef& c = def_.chassis;
  // The chassis reaches the ground only when the robot tips; its bounding box says when,
  // and only then is ODE's box-plane collider asked.
  dReal aabb[6];
  dGeomGetAABB(box_, aabb);
  if (aabb[2] <= 0) {
    dContact contacts[4];
    const int n = dCollide(box_, ground, 4, &contacts[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      contacts[i].surface = surface;
      contacts[i].surface.mu = std::sqrt(c.friction * ground_friction);
      dJointAttach(dJointCreateContact(world, group, &contacts[i]), chassis_, nullptr);
    }
  }
  // What ODE's sphere-plane collider would report against the plane y = 0: the lowest
  // point of the sphere, the plane's normal, and a contact as soon as the depth is >= 0.
  const auto touch = [&](dBodyID body, const dVector3 center, double radius, double mu,
                         const dReal* axle, double slip_speed) {
    const double depth = radius - center[1];
    if (depth < 0) return;
    dContact contact{};
    contact.surface = surface;
    contact.surface.mu = mu;
    contact.geom.pos[0] = center[0];
    contact.geom.pos[1] = center[1] - radius;
    contact.geom.pos[2] = center[2];
    contact.geom.normal[1] = 1;
    contact.geom.depth = depth;
    if (axle) {
      // First friction direction along the axle, projected onto the ground: sideways grip
      // and rolling are then the friction pyramid's two independent axes.
      const double len = std::sqrt(axle[0] * axle[0] + axle[2] * axle[2]);
      if (len > 1e-6) {
        contact.surface.mode |= dContactFDir1;
        contact.fdir1[0] = axle[0] / len;
        contact.fdir1[2] = axle[2] / len;
        if (slip_speed != 0) {
          // ODE's second friction direction is normal x fdir1: backwards for a wheel whose
          // axle points left. The contact patch moving back at the slipping share of the
          // surface speed leaves the robot the gripping share.
          contact.surface.mode |= dContactMotion2;
          contact.surface.motion2 = slip_speed;
        }
      }
    }
    dJointAttach(dJointCreateContact(world, group, &contact), body, nullptr);
  };
  const double wheel_mu = std::sqrt(c.wheel_friction * ground_friction);
  for (int side = 0; side < 2; ++side) {
    dBodyID w = wheel_[side];
    const dReal* r = dBodyGetRotation(w);
    const dReal axle[3] = {r[0], r[4], r[8]};  // the wheel's local X, its spin axis
    const double slip_speed =
        slip_[side] < 1 ? (1 - slip_[side]) * dJointGetHingeAngleRate(hinge_[side]) * c.wheel_radius
                        : 0.0;
    touch(w, dBodyGetPosition(w), c.wheel_radius, wheel_mu, axle, slip_speed);
  }
  // The caster is a frictionless sphere fixed to the chassis: it carries weight but never
  // resists motion in any direction, which is what a free swivel caster does on average.
  dVector3 caster;
  dBodyGetRelPointPos(chassis_, 0, c.caster_radius - c.com_height, c.caster_forward - c.com_forward,
                      caster);
  touch(chassis_, caster, c.caster_radius, 0.0, nullptr, 0.0);
}

void Robot::apply_drive(double dt) {
  if (drive_.hung() != coasting_) {
    // A hung drive's motors are unpowered: what holds the wheels is the gearbox's drag.
    coasting_ = drive_.hung();
    const double torque = coasting_ ? def_.drive.coast_torque : def_.drive.max_wheel_torque;
    for (dJointID j : hinge_) {
      dJointSetHingeParam(j, dParamFMax, torque);
      dJointSetHingeParam(j, dParamVel, 0);
    }
    applied_ = {};
  }
  if (coasting_) return;
  const WheelPair sp = drive_.advance(dt);
  if (sp == applied_) return;  // a cruising robot needs no joint writes
  applied_ = sp;
  const double r = def_.chassis.wheel_radius;
  dJointSetHingeParam(hinge_[0], dParamVel, sp.left / r);
  dJointSetHingeParam(hinge_[1], dParamVel, sp.right / r);
}

void Robot::after_step() {
  const double r = def_.chassis.wheel_radius;
  double travel[2];
  for (int side = 0; side < 2; ++side) {
    // Joint angles wrap at +-pi; a wheel turns far less than pi in one step (12 rad/s at
    // full speed is 0.12 rad per 10 ms), so the wrapped difference is the true one.
    const double a = dJointGetHingeAngle(hinge_[side]);
    travel[side] = wrap_angle(a - last_angle_[side]) * r;
    last_angle_[side] = a;
  }
  odometry_.integrate(travel[0], travel[1]);
  drive_.observe(travel[0], travel[1]);
}

void Robot::sample_sensors() {
  const bool gps = def_.gps.fitted && gps_.due();
  const bool compass = def_.compass.fitted && compass_.due();
  if (gps || compass) {
    const Pose p = pose();
    if (gps) gps_.sample({p.x, p.z});
    if (compass) compass_.sample(p.heading);
  }
  odometry_.sample();
}

void Robot::set_wheel_slip(int side, double factor) {
  if (side != 0 && side != 1) {
    throw std::invalid_argument("Robot::set_wheel_slip: side " + std::to_string(side) +
                                " (0 is the left wheel, 1 the right)");
  }
  if (!(factor > 0 && factor <= 1)) {
    throw std::invalid_argument("Robot::set_wheel_slip: factor " + std::to_string(factor) +
                                " (it must lie in (0, 1])");
  }
  slip_[static_cast<size_t>(side)] = factor;
}

void Robot::kill() {
  drive_.kill();
  for (dBodyID b : bodies()) {
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
  }
  dJointSetHingeParam(hinge_[0], dParamVel, 0);
  dJointSetHingeParam(hinge_[1], dParamVel, 0);
  applied_ = {};
}

}  // namespace formica::sim
