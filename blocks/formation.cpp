// The formation family: the paper's equations 6-10 (where a follower should be, how far
// and in which direction its master is, the circle it turns on), the arc controller that
// drives to a point, the square and line formations, the three-step switch between them,
// and the two obstacle-avoidance helpers (an obstacle detector on the laser scan and the
// formation's footprint).
//
// A non-finite input or result raises formation.non_finite and the block emits nothing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "blocks/block_util.h"
#include "blocks/formation_math.h"
#include "blocks/library.h"
#include "engine/core/geometry.h"

namespace formica {
namespace {

using blocks::all_finite;
using blocks::inputs_finite;
using formation::Shape;
using geometry::Vec2;

constexpr std::string_view kNonFinite = "formation.non_finite";
constexpr std::string_view kUnknown = "formation.unknown";

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}
std::string str(double v) {
  return Value(v).str();
}

// Formations arrive by name ("square") or index (0) ----------------------------------------

// `name` is the input's name in the descriptor, for the message.
bool check_shape_input(SetupContext& s, In<Value> in, std::string_view name) {
  const Type& t = s.input_type(in);
  if (t.is_any() || t.kind() == Kind::String || t.kind() == Kind::Int) return true;
  s.error("E040",
          "input '" + std::string(name) + "' takes a formation name (string) or index (int), not " +
              t.short_str(),
          "formations: square (0), line (1), opening (2)");
  return false;
}

std::optional<Shape> shape_of(const Value& v) {
  if (v.is_string()) return formation::shape_from_name(v.as_string());
  if (v.is_int()) return formation::shape_from_index(v.as_int());
  return std::nullopt;
}

void fault_unknown(FireContext& c, const Value& v) {
  c.fault(kUnknown, "no formation " + v.str() + "; formations: square (0), line (1), opening (2)");
}

// Shared layout parameters of formation_table and footprint, declared in this order from
// the block's parameter `first` on.
struct LayoutParams {
  Param<double> spacing;
  Param<double> line_spacing;
  Param<double> gap;
};

constexpr LayoutParams layout_params(uint16_t first) {
  return {{first}, {static_cast<uint16_t>(first + 1)}, {static_cast<uint16_t>(first + 2)}};
}

BlockInfo with_layout(BlockInfo b, const LayoutParams& lp) {
  return b
      .param(lp.spacing, "spacing", Type::number(), 1.0, "m",
             "distance between neighbours in the square")
      .positive()
      .param(lp.line_spacing, "line_spacing", Type::number(), 1.0, "m",
             "distance between robots in the line")
      .positive()
      .param(lp.gap, "gap", Type::number(), 1.0, "m",
             "how far the robot behind the leader (slot 2) drops back in the opening step")
      .non_negative();
}

formation::Layout layout_of(const FireContext& c, const LayoutParams& lp) {
  return {c[lp.spacing], c[lp.line_spacing], c[lp.gap]};
}

// Equations 6 and 7 -------------------------------------------------------------------------

struct FollowerTarget {
  static constexpr In<geometry::Pose> master{0};
  static constexpr Out<Vec2> target{0};
  static constexpr Param<double> L{0};
  static constexpr Param<double> theta{1};
  static constexpr Param<std::string> variant{2};
  static BlockInfo info() {
    return BlockInfo("formation.follower_target",
                     "Where a follower should be (paper eq. 6, or eq. 7 with variant \"eq7\"), "
                     "with theta compensated by the master's heading alpha: eq. 6 gives X = Xm + "
                     "L sin(theta + alpha), Z = Zm + L cos(theta + alpha), so theta is measured in "
                     "the master's frame like a heading: 0 ahead of it, pi behind, +pi/2 on its "
                     "left, -pi/2 on its right. Eq. 7 (X = Xm - L cos(theta + alpha), Z = Zm + L "
                     "sin(theta + alpha)) is eq. 6 at theta - pi/2")
        .category("formation")
        .input(master, "master", Type::pose(), "the master's pose: position and heading alpha")
        .output(target, "target", Type::vec2(), "the follower's desired position (m)")
        .param(L, "L", Type::number(), 1.0, "m", "distance to the master")
        .non_negative()
        .param(theta, "theta", Type::number(), geometry::kPi, "rad",
               "angle of the follower in the master's frame (default: right behind it)")
        .param(variant, "variant", Type::string(), "eq6", "",
               "\"eq6\" or \"eq7\" (the paper's left robot)")
        // The config: true for eq. 7.
        .config<bool>()
        .on_setup([](SetupContext& s) {
          const std::string& v = s[variant];
          if (v != "eq6" && v != "eq7") {
            return blocks::param_error(s, variant, "E032", "parameter 'variant' is '" + v + "'",
                                       "variant is \"eq6\" or \"eq7\"");
          }
          s.set_config(v == "eq7");
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geometry::Pose m = c[master];
          Vec2 master_position{m.x, m.z};
          double alpha = m.heading;
          Vec2 t = c.config<bool>() ? formation::target_eq7(master_position, alpha, c[L], c[theta])
                                    : formation::target_eq6(master_position, alpha, c[L], c[theta]);
          if (!all_finite({t.x, t.z})) return blocks::fault_result(c, kNonFinite);
          c.emit(target, t);
        });
  }
};

// Equations 8 and 9 -------------------------------------------------------------------------

struct Distance {
  static constexpr In<Vec2> self{0};
  static constexpr In<Vec2> master{1};
  static constexpr Out<double> distance{0};
  static BlockInfo info() {
    return BlockInfo("formation.distance",
                     "Distance between two robots (paper eq. 8): D = sqrt((Xm - Xs)^2 + (Zm - "
                     "Zs)^2)")
        .category("formation")
        .input(self, "self", Type::vec2(), "this robot's position (m)")
        .input(master, "master", Type::vec2(), "the master's position (m)")
        .output(distance, "distance", Type::number(), "D (m)")
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          blocks::emit_finite(c, distance, formation::distance(c[self], c[master]), kNonFinite);
        });
  }
};

struct BearingState {
  bool has = false;
  double last = 0;
};

struct Bearing {
  static constexpr In<Vec2> self{0};
  static constexpr In<Vec2> master{1};
  static constexpr Out<double> bearing{0};
  static constexpr Out<bool> defined{1};
  static constexpr Param<double> min_distance{0};
  static BlockInfo info() {
    return BlockInfo("formation.bearing",
                     "Heading from this robot towards its master (paper eq. 9 done with atan2 "
                     "under the +Z towards +X convention): atan2(Xm - Xs, Zm - Zs) in (-pi, pi]. "
                     "When the robots are closer than min_distance the direction is undefined: "
                     "the block then holds the last defined bearing (nothing before the first) "
                     "and emits defined = false")
        .category("formation")
        .input(self, "self", Type::vec2(), "this robot's position (m)")
        .input(master, "master", Type::vec2(), "the master's position (m)")
        .output(bearing, "bearing", Type::number(), "heading towards the master (rad)")
        .output(defined, "defined", Type::boolean(), "false while the robots coincide")
        .param(min_distance, "min_distance", Type::number(), 1e-6, "m",
               "closer than this, the bearing is held instead of computed")
        .non_negative()
        .state<BearingState>()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          Vec2 self_position = c[self];
          Vec2 master_position = c[master];
          // State private to this block, committed in fire.
          auto& s = c.state<BearingState>();
          double d = formation::distance(self_position, master_position);
          bool is_defined = d > c[min_distance] && d > 0;
          if (is_defined) s = {true, formation::bearing(self_position, master_position)};
          if (s.has) c.emit(bearing, s.last);
          c.emit(defined, is_defined);
        });
  }
};

// Equation 10 -------------------------------------------------------------------------------

struct CircleRadius {
  static constexpr In<double> chord{0};
  static constexpr In<double> angle{1};
  static constexpr Out<double> radius{0};
  static constexpr Out<double> curvature{1};
  static constexpr Out<bool> straight{2};
  static constexpr Param<double> straight_radius{0};
  static BlockInfo info() {
    return BlockInfo("formation.circle_radius",
                     "Radius of the circle through both robots (paper eq. 10): R = c / (2 "
                     "sin(theta/2)), c the chord between them and theta the central angle, i.e. "
                     "the heading change along the arc (twice the angle between the heading and "
                     "the chord). Computed as the curvature 2 sin(theta/2)/c, so sin(theta/2) = 0 "
                     "is straight motion, not a division by zero. A zero chord has no circle and "
                     "raises formation.coincident; a negative one formation.domain")
        .category("formation")
        .input(chord, "chord", Type::number(), "distance c between the robots (m), positive")
        .input(angle, "angle", Type::number(), "central angle theta (rad), positive left")
        .output(radius, "radius", Type::number(),
                "signed radius (m, positive left); only when not straight")
        .output(curvature, "curvature", Type::number(), "signed 1/R (1/m), 0 when straight")
        .output(straight, "straight", Type::boolean(), "true when |R| would reach straight_radius")
        .param(straight_radius, "straight_radius", Type::number(), 1e6, "m",
               "radius from which the arc is straight")
        .positive()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          double length = c[chord];
          if (length < 0) {
            c.fault("formation.domain", "negative chord " + str(length));
            return;
          }
          if (length == 0) {
            c.fault("formation.coincident", "the robots coincide: no circle through both");
            return;
          }
          formation::Arc a = formation::circumscribed_arc(length, c[angle], c[straight_radius]);
          if (!all_finite({a.curvature, a.radius})) return blocks::fault_result(c, kNonFinite);
          if (!a.straight) c.emit(radius, a.radius);
          c.emit(curvature, a.curvature);
          c.emit(straight, a.straight);
        });
  }
};

struct GoToPoint {
  static constexpr In<geometry::Pose> self{0};
  static constexpr In<Vec2> target{1};
  static constexpr Out<double> speed{0};
  static constexpr Out<double> omega{1};
  static constexpr Out<double> curvature{2};
  static constexpr Out<bool> arrived{3};
  static constexpr Out<double> distance{4};
  static constexpr Out<double> bearing_error{5};
  static constexpr Param<double> gain{0};
  static constexpr Param<double> max_speed{1};
  static constexpr Param<double> max_omega{2};
  static constexpr Param<double> tolerance{3};
  static constexpr Param<double> turn_angle{4};
  static constexpr Param<bool> reverse{5};
  static BlockInfo info() {
    return BlockInfo("formation.go_to_point",
                     "Drives to a point along the circle through the robot, tangent to its "
                     "heading, that passes through the target (paper eq. 10 with chord d and "
                     "central angle 2 beta: curvature 2 sin(beta)/d, beta the target's bearing "
                     "from the heading), which does not spiral. speed = gain * d up to max_speed, "
                     "lowered so that |omega| <= max_omega. A target more than turn_angle off the "
                     "heading is first faced by turning in place (or, with reverse, reached "
                     "backwards on the same circle). Feed speed and omega to "
                     "drive.wheels_from_rate; speed and curvature (drive.wheels_from_curvature) "
                     "follow the arc but cannot turn in place")
        .category("formation")
        .input(self, "self", Type::pose(), "this robot's pose")
        .input(target, "target", Type::vec2(), "the point to reach (m)")
        .output(speed, "speed", Type::number(),
                "centre speed vT (m/s); 0 when arrived or turning in place")
        .output(omega, "omega", Type::number(), "rotation rate (rad/s, positive left)")
        .output(curvature, "curvature", Type::number(), "the arc's curvature (1/m, positive left)")
        .output(arrived, "arrived", Type::boolean(), "within tolerance of the target")
        .output(distance, "distance", Type::number(), "distance d to the target (m)")
        .output(bearing_error, "bearing_error", Type::number(),
                "the target's bearing from the heading, in (-pi, pi] (0 once arrived)")
        .param(gain, "gain", Type::number(), 1.0, "1/s", "speed per metre of distance")
        .positive()
        .param(max_speed, "max_speed", Type::number(), 1.0, "m/s",
               "largest centre speed (the paper: 1 m/s)")
        .positive()
        .param(max_omega, "max_omega", Type::number(), 2.0, "rad/s", "largest rotation rate")
        .positive()
        .param(tolerance, "tolerance", Type::number(), 0.05, "m", "arrival distance")
        .non_negative()
        .param(turn_angle, "turn_angle", Type::number(), geometry::kPi / 2, "rad",
               "a target further off the heading than this is faced by turning in place")
        .range(0, geometry::kPi, true, false)
        .param(reverse, "reverse", Type::boolean(), false, "",
               "reach targets behind (|beta| > pi/2) backwards instead of turning round")
        .config<formation::GoToParams>()
        .on_setup([](SetupContext& s) {
          formation::GoToParams p;
          p.gain = s[gain];
          p.max_speed = s[max_speed];
          p.max_omega = s[max_omega];
          p.tolerance = s[tolerance];
          p.turn_angle = s[turn_angle];
          p.reverse = s[reverse];
          s.set_config(p);
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geometry::Pose pose = c[self];
          Vec2 position{pose.x, pose.z};
          auto cmd = formation::go_to_point(position, pose.heading, c[target],
                                            c.config<formation::GoToParams>());
          if (!all_finite({cmd.speed, cmd.omega, cmd.curvature, cmd.distance})) {
            return blocks::fault_result(c, kNonFinite);
          }
          c.emit(speed, cmd.speed);
          c.emit(omega, cmd.omega);
          c.emit(curvature, cmd.curvature);
          c.emit(arrived, cmd.arrived);
          c.emit(distance, cmd.distance);
          c.emit(bearing_error, cmd.bearing_error);
        });
  }
};

// Formations ----------------------------------------------------------------------------------

struct TableState {
  bool has_shape = false;
  Shape shape = Shape::Square;
  bool has_slot = false;
  int64_t slot = 0;
};

struct FormationTable {
  static constexpr In<Value> formation{0};
  static constexpr In<int64_t> slot_in{1};
  static constexpr Out<int64_t> master{0};
  static constexpr Out<double> L{1};
  static constexpr Out<double> theta{2};
  static constexpr Out<bool> leader{3};
  static constexpr Param<int64_t> slot_param{0};
  static constexpr LayoutParams layout = layout_params(1);
  static BlockInfo info() {
    return with_layout(
               BlockInfo("formation.formation_table",
                         "Whom a robot follows, and where (L and theta for "
                         "formation.follower_target, eq. 6). Square: two columns, the leader (slot "
                         "0) at the front right; odd slots on the left follow the robot on their "
                         "right (theta = pi/2), even slots follow the robot ahead (theta = pi). "
                         "Line: slot k follows k - 1 at theta = pi. Opening: the square with slot "
                         "2 dropped back by gap. Either input arrives on its own; the latest of "
                         "each is used")
                   .category("formation")
                   .input(formation, "formation", Type::any(),
                          "formation name (square, line, opening) or index (0, 1, 2)")
                   .optional_input(slot_in, "slot", Type::integer(),
                                   "this robot's slot (overrides the parameter)")
                   .output(master, "master", Type::integer(),
                           "slot of the robot to follow; -1 for the leader")
                   .output(L, "L", Type::number(), "distance to the master (m); 0 for the leader")
                   .output(theta, "theta", Type::number(), "angle in the master's frame (rad)")
                   .output(leader, "leader", Type::boolean(),
                           "true for slot 0, which follows nobody")
                   .param(slot_param, "slot", Type::integer(), 0, "",
                          "this robot's slot, 0 = leader")
                   .non_negative(),
               layout)
        .fires_on_any()
        .state<TableState>()
        .on_setup([](SetupContext& s) { return check_shape_input(s, formation, "formation"); })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<TableState>();
          if (c.has(formation)) {
            auto shape = shape_of(c[formation]);
            if (!shape) return fault_unknown(c, c[formation]);
            s.shape = *shape;
            s.has_shape = true;
          }
          if (c.has(slot_in)) {
            if (c[slot_in] < 0) {
              c.fault("formation.domain", "negative slot " + Value(c[slot_in]).str());
              return;
            }
            s.slot = c[slot_in];
            s.has_slot = true;
          }
          if (!s.has_shape) return;
          int64_t slot = s.has_slot ? s.slot : c[slot_param];
          auto r = formation::slot_relation(
              s.shape, static_cast<int>(std::min<int64_t>(slot, 1 << 30)), layout_of(c, layout));
          c.emit(master, static_cast<int64_t>(r.master));
          c.emit(L, r.distance);
          c.emit(theta, r.theta);
          c.emit(leader, slot == 0);
        });
  }
};

struct Footprint {
  static constexpr In<Value> formation{0};
  static constexpr Out<double> radius{0};
  static constexpr Out<double> left{1};
  static constexpr Out<double> right{2};
  static constexpr Out<double> ahead{3};
  static constexpr Out<double> behind{4};
  static constexpr Param<int64_t> robots{0};
  static constexpr LayoutParams layout = layout_params(1);
  static constexpr Param<double> robot_radius{4};
  static constexpr Param<double> margin{5};
  static BlockInfo info() {
    return with_layout(
               BlockInfo("formation.footprint",
                         "The formation's size seen from the leader (avoidance method 1: the "
                         "leader keeps this clearance as if it were its own size). Every robot is "
                         "a disc of robot_radius + margin at its slot's position, with the leader "
                         "facing +Z at the origin")
                   .category("formation")
                   .input(formation, "formation", Type::any(),
                          "formation name (square, line, opening) or index (0, 1, 2)")
                   .output(radius, "radius", Type::number(),
                           "radius of the smallest circle about the leader holding every robot (m)")
                   .output(left, "left", Type::number(), "extent to the leader's left (m)")
                   .output(right, "right", Type::number(), "extent to the leader's right (m)")
                   .output(ahead, "ahead", Type::number(),
                           "extent ahead of the leader's centre (m)")
                   .output(behind, "behind", Type::number(),
                           "extent behind the leader's centre (m)")
                   .param(robots, "robots", Type::integer(), 4, "",
                          "robots in the formation, leader included")
                   .range(1, 1000),
               layout)
        .param(robot_radius, "robot_radius", Type::number(), 0.3, "m",
               "radius of one robot (Pioneer 3-DX body 0.455 x 0.381 m: half-diagonal 0.3 m)")
        .non_negative()
        .param(margin, "margin", Type::number(), 0.0, "m", "extra clearance added to every robot")
        .non_negative()
        .on_setup([](SetupContext& s) { return check_shape_input(s, formation, "formation"); })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto shape = shape_of(c[formation]);
          if (!shape) return fault_unknown(c, c[formation]);
          auto fp = formation::footprint(*shape, static_cast<int>(c[robots]), layout_of(c, layout),
                                         c[robot_radius] + c[margin]);
          c.emit(radius, fp.radius);
          c.emit(left, fp.left);
          c.emit(right, fp.right);
          c.emit(ahead, fp.ahead);
          c.emit(behind, fp.behind);
        });
  }
};

// The square-to-line switch ---------------------------------------------------------------------

enum class Phase : uint8_t { Square = 0, Recognised = 1, DropBack = 2, Line = 3 };

struct TransitionState {
  Phase phase = Phase::Square;
  Time since = 0;  // when the phase began
  bool obstacle = false;
  bool seen_obstacle = false;
  Time last_obstacle = 0;  // last time the obstacle input said true
  bool operator_line = false;
  bool has_gap = false;
  double gap = 0;
  bool told_phase = false;  // phase_changed has been sent, last with told
  Phase told = Phase::Square;
};

struct TransitionParams {
  Time recognise = 0;
  Time drop_back = 0;
  double gap_open = 0;
  Time clear = 0;
};

// The formation each phase asks the followers for.
Shape shape_in(Phase p) {
  switch (p) {
    case Phase::Square:
    case Phase::Recognised:
      return Shape::Square;
    case Phase::DropBack:
      return Shape::Opening;
    case Phase::Line:
      return Shape::Line;
  }
  return Shape::Square;
}

// One step of the state machine; returns true when the phase changed.
bool step(TransitionState& s, const TransitionParams& p, Time now, bool gap_wired) {
  bool recent = s.seen_obstacle && now - s.last_obstacle < p.clear;
  bool want_line = s.operator_line || s.obstacle || recent;
  Phase next = s.phase;
  switch (s.phase) {
    case Phase::Square:
      // An operator's request needs no recognition. The memory of a recent obstacle only
      // keeps a line; it never starts one.
      if (s.obstacle) {
        next = Phase::Recognised;
      } else if (s.operator_line) {
        next = Phase::DropBack;
      }
      break;
    case Phase::Recognised:
      if (!s.obstacle && !s.operator_line) {
        next = Phase::Square;  // a flicker, not an obstacle
      } else if (now - s.since >= p.recognise) {
        next = Phase::DropBack;
      }
      break;
    case Phase::DropBack:
      if (!want_line) {
        next = Phase::Square;
      } else if (now - s.since >= p.drop_back &&
                 (!gap_wired || (s.has_gap && s.gap >= p.gap_open))) {
        next = Phase::Line;
      }
      break;
    case Phase::Line:
      if (!want_line) next = Phase::Square;
      break;
  }
  if (next == s.phase) return false;
  s.phase = next;
  s.since = now;
  return true;
}

struct Transition {
  static constexpr In<bool> obstacle{0};
  static constexpr In<Value> request{1};
  static constexpr In<double> gap{2};
  static constexpr In<Value> tick{3};
  static constexpr Out<int64_t> formation{0};
  static constexpr Out<int64_t> phase{1};
  // A Value handle so that the names below, shared values, are sent without a copy each.
  static constexpr Out<Value> phase_name{2};
  static constexpr Out<Value> formation_name{3};
  static constexpr Out<Value> phase_changed{4};
  static constexpr Param<double> recognise_time{0};
  static constexpr Param<double> drop_back_time{1};
  static constexpr Param<double> gap_open{2};
  static constexpr Param<double> clear_time{3};
  static BlockInfo info() {
    return BlockInfo("formation.transition",
                     "The paper's switch from the square to the line in three steps, and back. "
                     "square -> recognised when the obstacle input turns true; recognised -> "
                     "drop_back after recognise_time if the obstacle is still seen (else back to "
                     "square); drop_back (formation \"opening\": the robot behind the leader drops "
                     "back) -> line after drop_back_time and, when `gap` is wired, once the "
                     "measured gap reaches gap_open; line -> square once no obstacle has been "
                     "seen for clear_time. A request \"line\" (or 1) acts like an obstacle that "
                     "needs no recognition, until a request \"square\" (or 0); an obstacle still "
                     "wins over a request for the square. Time advances with any input, `tick` "
                     "included")
        .category("formation")
        .optional_input(obstacle, "obstacle", Type::boolean(),
                        "an obstacle ahead (formation.obstacle_ahead)")
        .optional_input(request, "request", Type::any(),
                        "the operator's choice: \"square\"/0 or \"line\"/1")
        .optional_input(
            gap, "gap", Type::number(),
            "measured distance between the leader and the robot behind it (m), optional")
        .optional_input(tick, "tick", Type::any(), "advances the timers when nothing else arrives")
        .output(formation, "formation", Type::integer(),
                "formation for formation.formation_table: 0 square, 1 line, 2 opening")
        .output(phase, "phase", Type::integer(), "0 square, 1 recognised, 2 drop_back, 3 line")
        .output(phase_name, "phase_name", Type::string(), "square, recognised, drop_back or line")
        .output(formation_name, "formation_name", Type::string(),
                "the formation's name: square, line or opening")
        .output(phase_changed, "phase_changed", Type::string(),
                "phase_name, sent only when the phase changes, and at the first firing: the "
                "steps of the switch, for a log")
        .param(recognise_time, "recognise_time", Type::number(), 0.3, "s",
               "how long the obstacle must be seen before the switch begins")
        .non_negative()
        .param(drop_back_time, "drop_back_time", Type::number(), 1.0, "s",
               "shortest duration of the drop-back step")
        .non_negative()
        .param(gap_open, "gap_open", Type::number(), 1.8, "m",
               "measured gap at which the drop-back step ends (when `gap` is wired)")
        .non_negative()
        .param(clear_time, "clear_time", Type::number(), 3.0, "s",
               "how long no obstacle must be seen before returning to the square")
        .non_negative()
        .fires_on_any()
        .state<TransitionState>()
        .config<TransitionParams>()
        .on_setup([](SetupContext& s) {
          if (!check_shape_input(s, request, "request")) return false;
          s.set_config(TransitionParams{from_seconds(s[recognise_time]),
                                        from_seconds(s[drop_back_time]), s[gap_open],
                                        from_seconds(s[clear_time])});
          return true;
        })
        .on_start([](FireContext& c) {
          c.state<TransitionState>() = TransitionState{};
          c.state<TransitionState>().since = c.now().t;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          // State private to this block, committed in fire.
          auto& s = c.state<TransitionState>();
          Time now = c.now().t;
          if (c.has(request)) {
            auto shape = shape_of(c[request]);
            if (!shape || *shape == Shape::Opening) return fault_unknown(c, c[request]);
            s.operator_line = *shape == Shape::Line;
          }
          if (c.has(obstacle)) {
            s.obstacle = c[obstacle];
            if (s.obstacle) {
              s.seen_obstacle = true;
              s.last_obstacle = now;
            }
          }
          if (c.has(gap)) {
            s.has_gap = true;
            s.gap = c[gap];
          }
          const auto& p = c.config<TransitionParams>();
          // Zero durations may pass several phases in one wave; four steps reach any phase.
          for (int i = 0; i < 4 && step(s, p, now, c.connected(gap)); ++i) {
          }
          static const Value kPhases[] = {Value("square"), Value("recognised"), Value("drop_back"),
                                          Value("line")};
          static const Value kShapes[] = {Value(std::string(formation::kShapeNames[0])),
                                          Value(std::string(formation::kShapeNames[1])),
                                          Value(std::string(formation::kShapeNames[2]))};
          Shape shape = shape_in(s.phase);
          const Value& name = kPhases[static_cast<int>(s.phase)];
          c.emit(formation, static_cast<int64_t>(shape));
          c.emit(phase, static_cast<int64_t>(s.phase));
          c.emit(phase_name, name);
          c.emit(formation_name, kShapes[static_cast<int>(shape)]);
          if (!s.told_phase || s.told != s.phase) c.emit(phase_changed, name);
          s.told_phase = true;
          s.told = s.phase;
        });
  }
};

// Obstacles
// -----------------------------------------------------------------------------------------

// The record sensor.laser emits; records match by shape, so this is the same type.
const Type& scan_type() {
  static const Type t = Type::record("scan", {{"ranges", Type::list(Type::number())},
                                              {"first_angle", Type::number()},
                                              {"angle_step", Type::number()},
                                              {"max_range", Type::number()}});
  return t;
}

struct ObstacleState {
  bool ahead = false;
  bool has_width = false;
  double half_width = 0;
};

// Positions of the scan's fields the block reads, found by name once at setup. A record
// flows into the port only with the same field names in the same order, so the declared
// type's positions are those of every scan that arrives.
struct ScanFields {
  size_t ranges = 0;
  size_t first_angle = 0;
  size_t angle_step = 0;
};

struct ObstacleAhead {
  static constexpr In<Value> scan{0};
  static constexpr In<double> half_width_in{1};
  static constexpr Out<bool> ahead{0};
  static constexpr Out<double> closest{1};
  static constexpr Out<double> angle{2};
  static constexpr Param<double> half_angle{0};
  static constexpr Param<double> threshold{1};
  static constexpr Param<double> hysteresis{2};
  static constexpr Param<double> half_width_param{3};
  static BlockInfo info() {
    return BlockInfo("formation.obstacle_ahead",
                     "Detects an obstacle ahead in a laser scan: the nearest return among the rays "
                     "within half_angle of the heading (and, when half_width > 0, inside the "
                     "corridor of that half-width ahead, measured along the heading). `ahead` "
                     "turns on below threshold and off above threshold + hysteresis. `half_width` "
                     "may also arrive as an input (from formation.footprint: avoidance method 1); "
                     "its latest value then replaces the parameter")
        .category("formation")
        .input(scan, "scan", scan_type(),
               "a laser scan (sensor.laser): ranges (m) of rays first_angle + i angle_step from "
               "the heading (rad, positive left)")
        .optional_input(half_width_in, "half_width", Type::number(),
                        "corridor half-width (m), optional")
        .output(ahead, "ahead", Type::boolean(), "an obstacle is ahead")
        .output(closest, "closest", Type::number(), "the nearest return in the watched region (m)")
        .output(angle, "angle", Type::number(), "that ray's angle from the heading (rad)")
        .param(half_angle, "half_angle", Type::number(), 0.5, "rad",
               "half-angle of the watched sector")
        .range(0, geometry::kPi)
        .param(threshold, "threshold", Type::number(), 1.5, "m",
               "an obstacle nearer than this is ahead")
        .non_negative()
        .param(hysteresis, "hysteresis", Type::number(), 0.2, "m",
               "the obstacle counts as gone only beyond threshold + hysteresis")
        .non_negative()
        .param(half_width_param, "half_width", Type::number(), 0.0, "m",
               "corridor half-width; 0 = the sector only")
        .non_negative()
        .fires_on_any()
        .state<ObstacleState>()
        .config<ScanFields>()
        .on_setup([](SetupContext& s) {
          const Type& t = scan_type();
          s.set_config(ScanFields{static_cast<size_t>(t.field_index("ranges")),
                                  static_cast<size_t>(t.field_index("first_angle")),
                                  static_cast<size_t>(t.field_index("angle_step"))});
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          // State private to this block, committed in fire.
          auto& s = c.state<ObstacleState>();
          if (c.has(half_width_in)) {
            if (c[half_width_in] < 0) {
              c.fault("formation.domain", "negative half-width " + str(c[half_width_in]));
              return;
            }
            s = {s.ahead, true, c[half_width_in]};
          }
          if (!c.has(scan)) return;
          const auto& f = c.config<ScanFields>();
          const Value& record = c[scan];
          const ValueList& ranges = record.field(f.ranges).as_list();
          for (const Value& r : ranges) {
            if (r.as_number() < 0) {
              c.fault("formation.domain", "negative range " + r.str() + " in the scan");
              return;
            }
          }
          double half_width = s.has_width ? s.half_width : c[half_width_param];
          auto hit = formation::closest_ahead(
              ranges.size(), [&](size_t i) { return ranges[i].as_number(); },
              record.field(f.first_angle).as_number(), record.field(f.angle_step).as_number(),
              c[half_angle], half_width);
          if (!hit.any) {
            c.fault("formation.empty_sector", "no ray of the scan lies in the watched region");
            return;
          }
          double limit = c[threshold];
          if (hit.closest < limit) s.ahead = true;
          if (hit.closest > limit + c[hysteresis]) s.ahead = false;
          c.emit(ahead, s.ahead);
          c.emit(closest, hit.closest);
          c.emit(angle, hit.angle);
        });
  }
};

}  // namespace

void register_formation_blocks(BlockRegistry& r) {
  r.add(FollowerTarget::info());
  r.add(Distance::info());
  r.add(Bearing::info());
  r.add(CircleRadius::info());
  r.add(GoToPoint::info());
  r.add(FormationTable::info());
  r.add(Footprint::info());
  r.add(Transition::info());
  r.add(ObstacleAhead::info());
}

}  // namespace formica
