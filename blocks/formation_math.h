// Formation geometry, the reference paper's equations 6-10, the arc controller that uses
// eq. 10, and the formation tables (square, line and the opening step between them), as
// pure functions. Conventions as in engine/core/geometry.h: headings from +Z towards +X, and a
// positive angle, rotation or curvature turns left.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "engine/core/geometry.h"

namespace formica::formation {

using geometry::Vec2;

/// Eq. 6 with the leader's heading alpha added to theta: the point at distance L and at
/// angle theta in the master's own frame (theta = 0 straight ahead of it, pi behind it,
/// +pi/2 on its left, -pi/2 on its right). With alpha = 0 it is the paper's eq. 6 literally.
inline Vec2 target_eq6(Vec2 master, double alpha, double distance, double theta) {
  return {master.x + distance * std::sin(theta + alpha),
          master.z + distance * std::cos(theta + alpha)};
}

/// Eq. 7 with the same compensation: X = Xm - L cos(theta + alpha), Z = Zm + L sin(theta +
/// alpha). It is eq. 6 at theta - pi/2, a quarter turn to the master's right of it.
inline Vec2 target_eq7(Vec2 master, double alpha, double distance, double theta) {
  return {master.x - distance * std::cos(theta + alpha),
          master.z + distance * std::sin(theta + alpha)};
}

/// Eq. 8: distance between the robots.
inline double distance(Vec2 self, Vec2 master) {
  return std::hypot(master.x - self.x, master.z - self.z);
}

/// Eq. 9 done with atan2 under the heading convention: the heading from self towards the
/// master, atan2(Xm - Xs, Zm - Zs). The paper's atan((Zm - Zs)/(Xm - Xs)) is the same
/// direction measured from +X (pi/2 minus this). Undefined when the robots coincide.
inline double bearing(Vec2 self, Vec2 master) {
  return std::atan2(master.x - self.x, master.z - self.z);
}

/// Eq. 10: the circle through both robots that is tangent to the follower's heading.
struct Arc {
  bool straight = true;  // the circle degenerates to a line: no finite radius
  double radius = 0;     // signed, positive left; only when !straight
  double curvature = 0;  // signed 1/R, 0 when straight: always defined
};

/// R = c / (2 sin(theta/2)) for a chord c > 0 subtending the central angle theta, which is the
/// heading change along the arc, or twice the angle between the heading and the chord (the
/// tangent-chord angle). Computed as the curvature 2 sin(theta/2)/c, which never divides by
/// zero; straight when |R| would reach straight_radius.
inline Arc circumscribed_arc(double chord, double theta, double straight_radius) {
  double twice_sin = 2 * std::sin(0.5 * theta);
  Arc a;
  a.curvature = twice_sin / chord;
  a.straight = std::abs(twice_sin) * straight_radius <= chord;
  if (!a.straight) a.radius = chord / twice_sin;
  return a;
}

// Go to a point along the arc ---------------------------------------------------------------

struct GoToParams {
  double gain = 1.0;                      // 1/s: speed = gain * distance, up to max_speed
  double max_speed = 1.0;                 // m/s (the paper's cap on vT)
  double max_omega = 2.0;                 // rad/s
  double tolerance = 0.05;                // m: closer than this counts as arrived
  double turn_angle = geometry::kPi / 2;  // rad: a target further off the heading is
                                          // first faced by turning in place
  bool reverse = false;                   // targets behind are reached backwards instead
};

struct GoToCommand {
  double speed = 0;          // m/s, negative when reversing
  double omega = 0;          // rad/s, positive left
  double curvature = 0;      // 1/m: the arc's, 2 sin(beta)/d (0 once arrived)
  double distance = 0;       // m
  double bearing_error = 0;  // rad, the target's bearing from the heading (0 once arrived)
  bool arrived = false;
};

/// Drives on the circle through the current position, tangent to the heading, that passes
/// through the target: eq. 10 with chord d and central angle 2 beta, so k = 2 sin(beta)/d.
/// Following it reaches the target without the spiral that steering straight at a point
/// gives. The speed is gain * d, capped at max_speed and lowered so that |omega| stays within
/// max_omega without leaving the arc.
inline GoToCommand go_to_point(Vec2 position, double heading, Vec2 target, const GoToParams& p) {
  GoToCommand cmd;
  Vec2 to_target = target - position;
  cmd.distance = geometry::norm(to_target);
  if (cmd.distance <= p.tolerance) {
    cmd.arrived = true;
    return cmd;
  }
  double beta = geometry::wrap_angle(geometry::heading_of(to_target) - heading);
  cmd.bearing_error = beta;
  cmd.curvature = 2 * std::sin(beta) / cmd.distance;
  bool behind = std::abs(beta) > geometry::kPi / 2;
  if (!p.reverse && std::abs(beta) > p.turn_angle) {
    cmd.omega = beta >= 0 ? p.max_omega : -p.max_omega;
    return cmd;
  }
  double speed = std::min(p.max_speed, p.gain * cmd.distance);
  if (std::abs(cmd.curvature) * speed > p.max_omega) speed = p.max_omega / std::abs(cmd.curvature);
  // Backwards on the same circle: the curvature keeps its sign, omega = v k changes its.
  cmd.speed = (p.reverse && behind) ? -speed : speed;
  cmd.omega = cmd.speed * cmd.curvature;
  return cmd;
}

// Obstacle ahead -----------------------------------------------------------------------------

struct ScanHit {
  bool any = false;    // some ray lies in the watched region
  double closest = 0;  // m, its shortest range (its forward distance when half_width > 0)
  double angle = 0;    // rad, the angle of that ray from the heading, positive left
};

/// The nearest return among rays i = 0..n-1 at angle first + i step (from the heading,
/// positive left) with |angle| <= half_angle and, when half_width > 0, inside the corridor
/// |r sin(angle)| <= half_width ahead of the robot, where the forward distance r cos(angle)
/// is what counts.
template <class RangeAt>
ScanHit closest_ahead(size_t n, RangeAt range_at, double first, double step, double half_angle,
                      double half_width) {
  ScanHit hit;
  for (size_t i = 0; i < n; ++i) {
    double a = geometry::wrap_angle(first + static_cast<double>(i) * step);
    if (std::abs(a) > half_angle) continue;
    double r = range_at(i);
    double d = r;
    if (half_width > 0) {
      if (std::abs(r * std::sin(a)) > half_width) continue;
      d = r * std::cos(a);
      if (d < 0) continue;
    }
    if (!hit.any || d < hit.closest) hit = {true, d, a};
  }
  return hit;
}

// Formation tables -------------------------------------------------------------------------

/// Formations by index. Opening is the square with the robot behind the leader (slot 2, the
/// paper's "purple") dropped back by `gap`: the second step of the square-to-line switch.
enum class Shape { Square = 0, Line = 1, Opening = 2 };
inline constexpr int kShapeCount = 3;
inline constexpr std::string_view kShapeNames[kShapeCount] = {"square", "line", "opening"};

inline std::optional<Shape> shape_from_name(std::string_view name) {
  for (int i = 0; i < kShapeCount; ++i) {
    if (name == kShapeNames[i]) return static_cast<Shape>(i);
  }
  return std::nullopt;
}
inline std::optional<Shape> shape_from_index(long long i) {
  if (i < 0 || i >= kShapeCount) return std::nullopt;
  return static_cast<Shape>(i);
}

struct Layout {
  double spacing = 1.0;       // m between neighbours in the square
  double line_spacing = 1.0;  // m between robots in the line
  double gap = 1.0;           // m slot 2 drops back by in the opening step
};

/// Whom a slot follows, and where: eq. 6 with this L and theta in the master's frame.
struct SlotRelation {
  int master = -1;  // -1: the leader, who follows nobody
  double distance = 0;
  double theta = 0;
};

/// Slots count from 0, the leader. The square is two columns with the leader at the front
/// right: slot k sits in row k/2, on the right (k even) or the left (k odd). A left robot
/// follows the one on its right (theta = pi/2, its master's left side); a right robot
/// follows the one ahead (theta = pi). In the line, slot k follows slot k - 1 at theta = pi.
inline SlotRelation slot_relation(Shape shape, int slot, const Layout& f) {
  if (slot <= 0) return {};
  if (shape == Shape::Line) return {slot - 1, f.line_spacing, geometry::kPi};
  if (slot % 2 == 1) return {slot - 1, f.spacing, geometry::kPi / 2};
  double distance = f.spacing + (shape == Shape::Opening && slot == 2 ? f.gap : 0.0);
  return {slot - 2, distance, geometry::kPi};
}

/// Position of a slot in the leader's frame (leader at the origin facing +Z, every robot
/// keeping its place), built by chaining eq. 6 along the masters.
inline Vec2 slot_position(Shape shape, int slot, const Layout& f) {
  Vec2 p;
  // Each slot's master has a smaller index, so the chain ends at the leader.
  while (slot > 0) {
    SlotRelation r = slot_relation(shape, slot, f);
    p = p + r.distance * geometry::direction(r.theta);
    slot = r.master;
  }
  return p;
}

/// Avoidance method 1: the leader takes the whole formation's size as its own.
struct Footprint {
  double radius = 0;  // smallest circle about the leader holding every robot
  double left = 0;    // extent to the leader's left (+X when it faces +Z)
  double right = 0;   // extent to its right
  double ahead = 0;   // extent ahead of its centre
  double behind = 0;  // extent behind it
};

/// Every robot is a disc of robot_radius (plus margin) at its slot position.
inline Footprint footprint(Shape shape, int robots, const Layout& f, double robot_radius) {
  Footprint fp;
  for (int k = 0; k < robots; ++k) {
    Vec2 p = slot_position(shape, k, f);
    fp.radius = std::max(fp.radius, geometry::norm(p) + robot_radius);
    fp.left = std::max(fp.left, p.x + robot_radius);
    fp.right = std::max(fp.right, -p.x + robot_radius);
    fp.ahead = std::max(fp.ahead, p.z + robot_radius);
    fp.behind = std::max(fp.behind, -p.z + robot_radius);
  }
  return fp;
}

}  // namespace formica::formation
