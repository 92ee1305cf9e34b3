// What every ODE-facing file of the world shares: process-wide ODE setup, the tags that
// tell the collision callback whose geom it holds, and the collision categories. Internal
// to sim/: public headers forward-declare ODE types instead of including this.
#pragma once

#include <ode/ode.h>

#include <cmath>
#include <cstdint>

namespace formica::sim::ode {

/// dInitODE2 once per process, and ODE's per-thread data once per calling thread (ODE asks
/// for it on every thread that steps or collides). Cheap after the first call.
void ensure_initialized();

/// How many "LCP internal error" messages ODE has raised in this process (they are
/// benign, see ode_support.cpp, and silenced).
int64_t lcp_messages();

/// Which part of which body a geom is, stored in the geom's user data as an integer, so
/// the callback needs no lookup and no pointer into our containers.
enum class Part : uint8_t { Ground, Chassis, Obstacle };

struct GeomTag {
  Part part;
  uint32_t index;  // robot index or obstacle slot
};

inline void* encode(GeomTag tag) {
  return reinterpret_cast<void*>(static_cast<uintptr_t>(tag.part) |
                                 (static_cast<uintptr_t>(tag.index) << 8));
}
inline GeomTag decode(dGeomID g) {
  const auto v = reinterpret_cast<uintptr_t>(dGeomGetData(g));
  return {static_cast<Part>(v & 0xff), static_cast<uint32_t>(v >> 8)};
}

// Collision categories. ODE tests a pair when either side's category meets the other's
// collide mask, so the masks below are kept symmetric. Static obstacles never meet each
// other or the ground. Robots meet the ground outside the spaces (Robot::touch_ground).
inline constexpr unsigned long kGround = 1;
inline constexpr unsigned long kChassis = 2;
inline constexpr unsigned long kStatic = 8;
inline constexpr unsigned long kMovable = 16;

inline constexpr unsigned long kGroundCollides = kMovable;
inline constexpr unsigned long kChassisCollides = kChassis | kStatic | kMovable;
inline constexpr unsigned long kStaticCollides = kChassis | kMovable;
inline constexpr unsigned long kMovableCollides = kGround | kChassis | kStatic | kMovable;

/// A rotation about +Y by `heading`: it turns local +Z onto (sin h, 0, cos h).
inline void heading_rotation(dMatrix3 r, double heading) {
  dRFromAxisAndAngle(r, 0, 1, 0, heading);
}

/// Heading of a body or geom rotation: the direction its local +Z points in the plane.
inline double heading_of(const dReal* r) {
  return std::atan2(r[2], r[10]);
}

}  // namespace formica::sim::ode
