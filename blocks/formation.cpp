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
#include "engine/core/geometry.h"
#include "blocks/library.h"

namespace formica {
namespace {

using blocks::all_finite;
using blocks::inputs_finite;
using blocks::value_of;
using blocks::vec2_of;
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

bool check_shape_input(SetupContext& s, int i) {
  const Type& t = s.input_type(i);
  if (t.is_any() || t.kind() == Kind::String || t.kind() == Kind::Int) return true;
  s.error("E040",
          "input '" + s.input(i).name + "' takes a formation name (string) or index (int), not " +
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

// Shared layout parameters of formation_table and footprint, declared in this order.
BlockInfo with_layout(BlockInfo b) {
  return b.param("spacing", Type::number(), 1.0, "m", "distance between neighbours in the square")
      .positive()
      .param("line_spacing", Type::number(), 1.0, "m", "distance between robots in the line")
      .positive()
      .param("gap", Type::number(), 1.0, "m",
             "how far the robot behind the leader (slot 2) drops back in the opening step")
      .non_negative();
}

formation::Layout layout_of(const FireContext& c, int first) {
  return {c.num_param(first), c.num_param(first + 1), c.num_param(first + 2)};
}

// Equations 6 and 7 -------------------------------------------------------------------------

BlockInfo follower_target_info() {
  return BlockInfo("formation.follower_target",
                   "Where a follower should be (paper eq. 6, or eq. 7 with variant \"eq7\"), "
                   "with theta compensated by the master's heading alpha: eq. 6 gives X = Xm + "
                   "L sin(theta + alpha), Z = Zm + L cos(theta + alpha), so theta is measured in "
                   "the master's frame like a heading: 0 ahead of it, pi behind, +pi/2 on its "
                   "left, -pi/2 on its right. Eq. 7 (X = Xm - L cos(theta + alpha), Z = Zm + L "
                   "sin(theta + alpha)) is eq. 6 at theta - pi/2")
      .category("formation")
      .input("master", Type::pose(), "the master's pose: position and heading alpha")
      .output("target", Type::vec2(), "the follower's desired position (m)")
      .param("L", Type::number(), 1.0, "m", "distance to the master")
      .non_negative()
      .param("theta", Type::number(), geometry::kPi, "rad",
             "angle of the follower in the master's frame (default: right behind it)")
      .param("variant", Type::string(), "eq6", "", "\"eq6\" or \"eq7\" (the paper's left robot)")
      .on_setup([](SetupContext& s) {
        const std::string& v = s.param(2).as_string();
        if (v != "eq6" && v != "eq7") {
          return blocks::param_error(s, 2, "E032", "parameter 'variant' is '" + v + "'",
                                     "variant is \"eq6\" or \"eq7\"");
        }
        s.set_config(v == "eq7");
        return true;
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const Value& m = c.in(0);
        Vec2 master{m.field(0).as_number(), m.field(1).as_number()};
        double alpha = m.field(2).as_number();
        Vec2 t = c.config<bool>()
                     ? formation::target_eq7(master, alpha, c.num_param(0), c.num_param(1))
                     : formation::target_eq6(master, alpha, c.num_param(0), c.num_param(1));
        if (!all_finite({t.x, t.z})) return blocks::fault_result(c, kNonFinite);
        c.emit(0, value_of(t));
      });
}

// Equations 8 and 9 -------------------------------------------------------------------------

BlockInfo distance_info() {
  return BlockInfo("formation.distance",
                   "Distance between two robots (paper eq. 8): D = sqrt((Xm - Xs)^2 + (Zm - "
                   "Zs)^2)")
      .category("formation")
      .input("self", Type::vec2(), "this robot's position (m)")
      .input("master", Type::vec2(), "the master's position (m)")
      .output("distance", Type::number(), "D (m)")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        blocks::emit_finite(c, 0, formation::distance(vec2_of(c.in(0)), vec2_of(c.in(1))),
                            kNonFinite);
      });
}

struct BearingState {
  bool has = false;
  double last = 0;
};

BlockInfo bearing_info() {
  return BlockInfo("formation.bearing",
                   "Heading from this robot towards its master (paper eq. 9 done with atan2 "
                   "under the +Z towards +X convention): atan2(Xm - Xs, Zm - Zs) in (-pi, pi]. "
                   "When the robots are closer than min_distance the direction is undefined: "
                   "the block then holds the last defined bearing (nothing before the first) "
                   "and emits defined = false")
      .category("formation")
      .input("self", Type::vec2(), "this robot's position (m)")
      .input("master", Type::vec2(), "the master's position (m)")
      .output("bearing", Type::number(), "heading towards the master (rad)")
      .output("defined", Type::boolean(), "false while the robots coincide")
      .param("min_distance", Type::number(), 1e-6, "m",
             "closer than this, the bearing is held instead of computed")
      .non_negative()
      .state<BearingState>()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        Vec2 self = vec2_of(c.in(0));
        Vec2 master = vec2_of(c.in(1));
        // State private to this block, committed in fire.
        auto& s = c.state<BearingState>();
        double d = formation::distance(self, master);
        bool defined = d > c.num_param(0) && d > 0;
        if (defined) s = {true, formation::bearing(self, master)};
        if (s.has) c.emit(0, Value(s.last));
        c.emit(1, Value(defined));
      });
}

// Equation 10 -------------------------------------------------------------------------------

BlockInfo circle_radius_info() {
  return BlockInfo("formation.circle_radius",
                   "Radius of the circle through both robots (paper eq. 10): R = c / (2 "
                   "sin(theta/2)), c the chord between them and theta the central angle, i.e. "
                   "the heading change along the arc (twice the angle between the heading and "
                   "the chord). Computed as the curvature 2 sin(theta/2)/c, so sin(theta/2) = 0 "
                   "is straight motion, not a division by zero. A zero chord has no circle and "
                   "raises formation.coincident; a negative one formation.domain")
      .category("formation")
      .input("chord", Type::number(), "distance c between the robots (m), positive")
      .input("angle", Type::number(), "central angle theta (rad), positive left")
      .output("radius", Type::number(), "signed radius (m, positive left); only when not straight")
      .output("curvature", Type::number(), "signed 1/R (1/m), 0 when straight")
      .output("straight", Type::boolean(), "true when |R| would reach straight_radius")
      .param("straight_radius", Type::number(), 1e6, "m", "radius from which the arc is straight")
      .positive()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        double chord = c.num(0);
        if (chord < 0) {
          c.fault("formation.domain", "negative chord " + str(chord));
          return;
        }
        if (chord == 0) {
          c.fault("formation.coincident", "the robots coincide: no circle through both");
          return;
        }
        formation::Arc a = formation::circumscribed_arc(chord, c.num(1), c.num_param(0));
        if (!all_finite({a.curvature, a.radius})) return blocks::fault_result(c, kNonFinite);
        if (!a.straight) c.emit(0, Value(a.radius));
        c.emit(1, Value(a.curvature));
        c.emit(2, Value(a.straight));
      });
}

BlockInfo go_to_point_info() {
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
      .input("self", Type::pose(), "this robot's pose")
      .input("target", Type::vec2(), "the point to reach (m)")
      .output("speed", Type::number(), "centre speed vT (m/s); 0 when arrived or turning in place")
      .output("omega", Type::number(), "rotation rate (rad/s, positive left)")
      .output("curvature", Type::number(), "the arc's curvature (1/m, positive left)")
      .output("arrived", Type::boolean(), "within tolerance of the target")
      .output("distance", Type::number(), "distance d to the target (m)")
      .output("bearing_error", Type::number(),
              "the target's bearing from the heading, in (-pi, pi] (0 once arrived)")
      .param("gain", Type::number(), 1.0, "1/s", "speed per metre of distance")
      .positive()
      .param("max_speed", Type::number(), 1.0, "m/s", "largest centre speed (the paper: 1 m/s)")
      .positive()
      .param("max_omega", Type::number(), 2.0, "rad/s", "largest rotation rate")
      .positive()
      .param("tolerance", Type::number(), 0.05, "m", "arrival distance")
      .non_negative()
      .param("turn_angle", Type::number(), geometry::kPi / 2, "rad",
             "a target further off the heading than this is faced by turning in place")
      .range(0, geometry::kPi, true, false)
      .param("reverse", Type::boolean(), false, "",
             "reach targets behind (|beta| > pi/2) backwards instead of turning round")
      .on_setup([](SetupContext& s) {
        formation::GoToParams p;
        p.gain = s.param(0).as_number();
        p.max_speed = s.param(1).as_number();
        p.max_omega = s.param(2).as_number();
        p.tolerance = s.param(3).as_number();
        p.turn_angle = s.param(4).as_number();
        p.reverse = s.param(5).as_bool();
        s.set_config(p);
        return true;
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const Value& self = c.in(0);
        Vec2 position{self.field(0).as_number(), self.field(1).as_number()};
        auto cmd = formation::go_to_point(position, self.field(2).as_number(), vec2_of(c.in(1)),
                                          c.config<formation::GoToParams>());
        if (!all_finite({cmd.speed, cmd.omega, cmd.curvature, cmd.distance})) {
          return blocks::fault_result(c, kNonFinite);
        }
        c.emit(0, Value(cmd.speed));
        c.emit(1, Value(cmd.omega));
        c.emit(2, Value(cmd.curvature));
        c.emit(3, Value(cmd.arrived));
        c.emit(4, Value(cmd.distance));
        c.emit(5, Value(cmd.bearing_error));
      });
}

// Formations ----------------------------------------------------------------------------------

struct TableState {
  bool has_shape = false;
  Shape shape = Shape::Square;
  bool has_slot = false;
  int64_t slot = 0;
};

BlockInfo formation_table_info() {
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
                 .input("formation", Type::any(),
                        "formation name (square, line, opening) or index (0, 1, 2)")
                 .optional_input("slot", Type::integer(),
                                 "this robot's slot (overrides the parameter)")
                 .output("master", Type::integer(),
                         "slot of the robot to follow; -1 for the leader")
                 .output("L", Type::number(), "distance to the master (m); 0 for the leader")
                 .output("theta", Type::number(), "angle in the master's frame (rad)")
                 .output("leader", Type::boolean(), "true for slot 0, which follows nobody")
                 .param("slot", Type::integer(), 0, "", "this robot's slot, 0 = leader")
                 .non_negative())
      .fires_on_any()
      .state<TableState>()
      .on_setup([](SetupContext& s) { return check_shape_input(s, 0); })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        auto& s = c.state<TableState>();
        if (c.has(0)) {
          auto shape = shape_of(c.in(0));
          if (!shape) return fault_unknown(c, c.in(0));
          s.shape = *shape;
          s.has_shape = true;
        }
        if (c.has(1)) {
          if (c.in(1).as_int() < 0) {
            c.fault("formation.domain", "negative slot " + c.in(1).str());
            return;
          }
          s.slot = c.in(1).as_int();
          s.has_slot = true;
        }
        if (!s.has_shape) return;
        int64_t slot = s.has_slot ? s.slot : c.param(0).as_int();
        auto r = formation::slot_relation(
            s.shape, static_cast<int>(std::min<int64_t>(slot, 1 << 30)), layout_of(c, 1));
        c.emit(0, Value(static_cast<int64_t>(r.master)));
        c.emit(1, Value(r.distance));
        c.emit(2, Value(r.theta));
        c.emit(3, Value(slot == 0));
      });
}

BlockInfo footprint_info() {
  return with_layout(
             BlockInfo("formation.footprint",
                       "The formation's size seen from the leader (avoidance method 1: the "
                       "leader keeps this clearance as if it were its own size). Every robot is "
                       "a disc of robot_radius + margin at its slot's position, with the leader "
                       "facing +Z at the origin")
                 .category("formation")
                 .input("formation", Type::any(),
                        "formation name (square, line, opening) or index (0, 1, 2)")
                 .output("radius", Type::number(),
                         "radius of the smallest circle about the leader holding every robot (m)")
                 .output("left", Type::number(), "extent to the leader's left (m)")
                 .output("right", Type::number(), "extent to the leader's right (m)")
                 .output("ahead", Type::number(), "extent ahead of the leader's centre (m)")
                 .output("behind", Type::number(), "extent behind the leader's centre (m)")
                 .param("robots", Type::integer(), 4, "",
                        "robots in the formation, leader included")
                 .range(1, 1000))
      .param("robot_radius", Type::number(), 0.3, "m",
             "radius of one robot (Pioneer 3-DX body 0.455 x 0.381 m: half-diagonal 0.3 m)")
      .non_negative()
      .param("margin", Type::number(), 0.0, "m", "extra clearance added to every robot")
      .non_negative()
      .on_setup([](SetupContext& s) { return check_shape_input(s, 0); })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        auto shape = shape_of(c.in(0));
        if (!shape) return fault_unknown(c, c.in(0));
        auto fp = formation::footprint(*shape, static_cast<int>(c.param(0).as_int()),
                                       layout_of(c, 1), c.num_param(4) + c.num_param(5));
        c.emit(0, Value(fp.radius));
        c.emit(1, Value(fp.left));
        c.emit(2, Value(fp.right));
        c.emit(3, Value(fp.ahead));
        c.emit(4, Value(fp.behind));
      });
}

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

BlockInfo transition_info() {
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
      .optional_input("obstacle", Type::boolean(), "an obstacle ahead (formation.obstacle_ahead)")
      .optional_input("request", Type::any(), "the operator's choice: \"square\"/0 or \"line\"/1")
      .optional_input("gap", Type::number(),
                      "measured distance between the leader and the robot behind it (m), optional")
      .optional_input("tick", Type::any(), "advances the timers when nothing else arrives")
      .output("formation", Type::integer(),
              "formation for formation.formation_table: 0 square, 1 line, 2 opening")
      .output("phase", Type::integer(), "0 square, 1 recognised, 2 drop_back, 3 line")
      .output("phase_name", Type::string(), "square, recognised, drop_back or line")
      .param("recognise_time", Type::number(), 0.3, "s",
             "how long the obstacle must be seen before the switch begins")
      .non_negative()
      .param("drop_back_time", Type::number(), 1.0, "s", "shortest duration of the drop-back step")
      .non_negative()
      .param("gap_open", Type::number(), 1.8, "m",
             "measured gap at which the drop-back step ends (when `gap` is wired)")
      .non_negative()
      .param("clear_time", Type::number(), 3.0, "s",
             "how long no obstacle must be seen before returning to the square")
      .non_negative()
      .fires_on_any()
      .state<TransitionState>()
      .on_setup([](SetupContext& s) {
        if (!check_shape_input(s, 1)) return false;
        s.set_config(TransitionParams{from_seconds(s.param(0).as_number()),
                                      from_seconds(s.param(1).as_number()), s.param(2).as_number(),
                                      from_seconds(s.param(3).as_number())});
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
        if (c.has(1)) {
          auto shape = shape_of(c.in(1));
          if (!shape || *shape == Shape::Opening) return fault_unknown(c, c.in(1));
          s.operator_line = *shape == Shape::Line;
        }
        if (c.has(0)) {
          s.obstacle = c.in(0).as_bool();
          if (s.obstacle) {
            s.seen_obstacle = true;
            s.last_obstacle = now;
          }
        }
        if (c.has(2)) {
          s.has_gap = true;
          s.gap = c.num(2);
        }
        const auto& p = c.config<TransitionParams>();
        // Zero durations may pass several phases in one wave; four steps reach any phase.
        for (int i = 0; i < 4 && step(s, p, now, c.connected(2)); ++i) {
        }
        static const Value kNames[] = {Value("square"), Value("recognised"), Value("drop_back"),
                                       Value("line")};
        c.emit(0, Value(static_cast<int64_t>(shape_in(s.phase))));
        c.emit(1, Value(static_cast<int64_t>(s.phase)));
        c.emit(2, kNames[static_cast<int>(s.phase)]);
      });
}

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

BlockInfo obstacle_ahead_info() {
  return BlockInfo("formation.obstacle_ahead",
                   "Detects an obstacle ahead in a laser scan: the nearest return among the rays "
                   "within half_angle of the heading (and, when half_width > 0, inside the "
                   "corridor of that half-width ahead, measured along the heading). `ahead` "
                   "turns on below threshold and off above threshold + hysteresis. `half_width` "
                   "may also arrive as an input (from formation.footprint: avoidance method 1); "
                   "its latest value then replaces the parameter")
      .category("formation")
      .input("scan", scan_type(),
             "a laser scan (sensor.laser): ranges (m) of rays first_angle + i angle_step from "
             "the heading (rad, positive left)")
      .optional_input("half_width", Type::number(), "corridor half-width (m), optional")
      .output("ahead", Type::boolean(), "an obstacle is ahead")
      .output("closest", Type::number(), "the nearest return in the watched region (m)")
      .output("angle", Type::number(), "that ray's angle from the heading (rad)")
      .param("half_angle", Type::number(), 0.5, "rad", "half-angle of the watched sector")
      .range(0, geometry::kPi)
      .param("threshold", Type::number(), 1.5, "m", "an obstacle nearer than this is ahead")
      .non_negative()
      .param("hysteresis", Type::number(), 0.2, "m",
             "the obstacle counts as gone only beyond threshold + hysteresis")
      .non_negative()
      .param("half_width", Type::number(), 0.0, "m", "corridor half-width; 0 = the sector only")
      .non_negative()
      .fires_on_any()
      .state<ObstacleState>()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        // State private to this block, committed in fire.
        auto& s = c.state<ObstacleState>();
        if (c.has(1)) {
          if (c.num(1) < 0) {
            c.fault("formation.domain", "negative half-width " + str(c.num(1)));
            return;
          }
          s = {s.ahead, true, c.num(1)};
        }
        if (!c.has(0)) return;
        const Value& scan = c.in(0);
        const ValueList& ranges = scan.field(0).as_list();
        for (const Value& r : ranges) {
          if (r.as_number() < 0) {
            c.fault("formation.domain", "negative range " + r.str() + " in the scan");
            return;
          }
        }
        double half_width = s.has_width ? s.half_width : c.num_param(3);
        auto hit = formation::closest_ahead(
            ranges.size(), [&](size_t i) { return ranges[i].as_number(); },
            scan.field(1).as_number(), scan.field(2).as_number(), c.num_param(0), half_width);
        if (!hit.any) {
          c.fault("formation.empty_sector", "no ray of the scan lies in the watched region");
          return;
        }
        double threshold = c.num_param(1);
        if (hit.closest < threshold) s.ahead = true;
        if (hit.closest > threshold + c.num_param(2)) s.ahead = false;
        c.emit(0, Value(s.ahead));
        c.emit(1, Value(hit.closest));
        c.emit(2, Value(hit.angle));
      });
}

}  // namespace

void register_formation_blocks(BlockRegistry& r) {
  r.add(follower_target_info());
  r.add(distance_info());
  r.add(bearing_info());
  r.add(circle_radius_info());
  r.add(go_to_point_info());
  r.add(formation_table_info());
  r.add(footprint_info());
  r.add(transition_info());
  r.add(obstacle_ahead_info());
}

}  // namespace formica
