#include "sim/obstacle.h"

#include <cmath>
#include <numbers>

#include "sim/ode_support.h"

namespace formica::sim {

std::string validate(const ObstacleDef& def) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!std::isfinite(def.pose.x) || !std::isfinite(def.pose.z) ||
      !std::isfinite(def.pose.heading) || !std::isfinite(def.elevation)) {
    return "obstacle pose must be finite";
  }
  if (!positive(def.height)) return "obstacle height must be positive";
  if (def.shape == ObstacleShape::Box && (!positive(def.length) || !positive(def.width))) {
    return "box length and width must be positive";
  }
  if (def.shape == ObstacleShape::Cylinder && !positive(def.radius)) {
    return "cylinder radius must be positive";
  }
  if (def.movable && !positive(def.mass)) return "a movable obstacle needs a positive mass";
  if (!std::isfinite(def.friction) || def.friction < 0) return "friction must be >= 0";
  return {};
}

Obstacle::Obstacle(const ObstacleDef& def, uint32_t slot, uint32_t generation, dxWorld* world,
                   dxSpace* space)
    : def_(def), slot_(slot), generation_(generation) {
  if (def.shape == ObstacleShape::Box) {
    geom_ = dCreateBox(space, def.width, def.height, def.length);
  } else {
    geom_ = dCreateCylinder(space, def.radius, def.height);
  }
  dGeomSetData(geom_, ode::encode({ode::Part::Obstacle, slot}));
  if (def.movable) {
    body_ = dBodyCreate(world);
    dMass m;
    if (def.shape == ObstacleShape::Box) {
      dMassSetBoxTotal(&m, def.mass, def.width, def.height, def.length);
    } else {
      // ODE's cylinder axis is local Z; the geom is stood up by its rotation below, and
      // the mass is given in the same (body) frame, so direction 3 (Z) is right.
      dMassSetCylinderTotal(&m, def.mass, 3, def.radius, def.height);
    }
    dBodySetMass(body_, &m);
    dGeomSetBody(geom_, body_);
    // A resting box costs a step for nothing; ODE wakes it when something touches it.
    dBodySetAutoDisableFlag(body_, 1);
    dGeomSetCategoryBits(geom_, ode::kMovable);
    dGeomSetCollideBits(geom_, ode::kMovableCollides);
  } else {
    dGeomSetCategoryBits(geom_, ode::kStatic);
    dGeomSetCollideBits(geom_, ode::kStaticCollides);
  }
  place(def.pose);
}

Obstacle::~Obstacle() {
  if (geom_) dGeomDestroy(geom_);
  if (body_) dBodyDestroy(body_);
}

void Obstacle::place(Pose pose) {
  dMatrix3 r;
  if (def_.shape == ObstacleShape::Box) {
    ode::heading_rotation(r, pose.heading);
  } else {
    // Stand the cylinder up: local +Z onto world +Y. Its heading does not matter.
    dRFromAxisAndAngle(r, 1, 0, 0, -std::numbers::pi / 2);
  }
  const double y = def_.elevation + def_.height / 2;
  if (body_) {
    dBodySetPosition(body_, pose.x, y, pose.z);
    dBodySetRotation(body_, r);
    dBodySetLinearVel(body_, 0, 0, 0);
    dBodySetAngularVel(body_, 0, 0, 0);
    dBodyEnable(body_);
  } else {
    dGeomSetPosition(geom_, pose.x, y, pose.z);
    dGeomSetRotation(geom_, r);
  }
}

void Obstacle::move_to(Pose pose) {
  place(pose);
}

Pose Obstacle::pose() const {
  const dReal* p = dGeomGetPosition(geom_);
  const double heading =
      def_.shape == ObstacleShape::Box ? ode::heading_of(dGeomGetRotation(geom_)) : 0.0;
  return {p[0], p[2], heading};
}

Footprint Obstacle::footprint() const {
  const Pose p = pose();
  Footprint f = def_.shape == ObstacleShape::Box
                    ? Footprint::box({p.x, p.z}, p.heading, def_.length, def_.width)
                    : Footprint::circle({p.x, p.z}, def_.radius);
  // The height band comes from the live bounding box, so a lifted or toppled body is seen
  // at its real height; the outline itself assumes it is still upright.
  dReal aabb[6];
  dGeomGetAABB(geom_, aabb);
  f.y_min = aabb[2];
  f.y_max = aabb[3];
  f.owner = BodyRef::obstacle(id());
  return f;
}

}  // namespace formica::sim
