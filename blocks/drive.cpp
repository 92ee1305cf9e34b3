// The drive family: differential-drive kinematics (the paper's equations 1-5) and the
// limits put on wheel commands before they reach the drive.
//
// Wheel speeds are in m/s, positive forwards; a positive rotation rate, curvature or radius
// turns left (towards a growing heading, see blocks/kinematics.h). A non-finite input or
// result raises drive.non_finite and the block emits nothing.
#include <algorithm>
#include <cmath>

#include "blocks/block_util.h"
#include "blocks/kinematics.h"
#include "blocks/library.h"

namespace formica {
namespace {

using blocks::all_finite;
using blocks::inputs_finite;
using kinematics::Wheels;

constexpr std::string_view kNonFinite = "drive.non_finite";

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}

// Emits a wheel pair on outputs 0 (left) and 1 (right), or nothing if either overflowed.
void emit_wheels(FireContext& c, Wheels w) {
  if (!all_finite({w.left, w.right})) return blocks::fault_result(c, kNonFinite);
  c.emit(0, Value(w.left));
  c.emit(1, Value(w.right));
}

// Every block with a wheel separation declares it first, so that c.num_param(0) is L.
BlockInfo with_separation(BlockInfo b) {
  return b
      .param("L", Type::number(), kinematics::kPioneerWheelSeparation, "m",
             "wheel separation (Pioneer 3-DX: 0.3336 m)")
      .positive();
}

BlockInfo wheel_outputs(BlockInfo b) {
  return b.output("left", Type::number(), "left wheel speed (m/s)")
      .output("right", Type::number(), "right wheel speed (m/s)");
}

// drive.kinematics: eq. 1, 2 and 3.
BlockInfo kinematics_info() {
  return with_separation(
             BlockInfo("drive.kinematics",
                       "Motion of a differential-drive robot from its wheel speeds (paper eq. "
                       "1-3): centre speed vT = (vL + vR)/2, rotation rate w = (vR - vL)/L and "
                       "turning radius R = L/2 (vR + vL)/(vR - vL). Straight motion has no "
                       "finite radius: then `straight` is true and `radius` is not emitted")
                 .category("drive")
                 .input("left", Type::number(), "left wheel speed vL (m/s)")
                 .input("right", Type::number(), "right wheel speed vR (m/s)")
                 .output("speed", Type::number(), "centre speed vT (m/s), eq. 2")
                 .output("omega", Type::number(), "rotation rate (rad/s, positive left), eq. 3")
                 .output("radius", Type::number(),
                         "signed turning radius (m, positive left), eq. 1; only when not "
                         "straight; 0 when turning in place")
                 .output("straight", Type::boolean(),
                         "true when |vR - vL| <= straight_tolerance (always emitted)"))
      .param("straight_tolerance", Type::number(), 1e-9, "m/s",
             "wheel speed difference up to which the motion counts as straight")
      .non_negative()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        Wheels w{c.num(0), c.num(1)};
        double separation = c.num_param(0);
        double speed = kinematics::centre_speed(w);
        double omega = kinematics::rotation_rate(w, separation);
        if (!all_finite({speed, omega})) return blocks::fault_result(c, kNonFinite);
        auto radius = kinematics::turning_radius(w, separation, c.num_param(1));
        c.emit(0, Value(speed));
        c.emit(1, Value(omega));
        if (radius) c.emit(2, Value(*radius));
        c.emit(3, Value(!radius.has_value()));
      });
}

// drive.wheels_from_radius: eq. 4 as written.
BlockInfo wheels_from_radius_info() {
  return wheel_outputs(
             with_separation(
                 BlockInfo("drive.wheels_from_radius",
                           "Wheel speeds for a centre speed and a turning radius (paper eq. 4): "
                           "vR = vT + vT L/(2R), vL = vT - vT L/(2R). |R| >= straight_radius "
                           "drives straight. R = 0 with vT != 0 would need an infinite rotation "
                           "rate and raises drive.zero_radius (turn in place with "
                           "drive.wheels_from_rate)")
                     .category("drive")
                     .input("speed", Type::number(), "centre speed vT (m/s)")
                     .input("radius", Type::number(),
                            "signed turning radius R (m, positive left)")))
      .param("straight_radius", Type::number(), 1e6, "m",
             "radius from which the motion is taken as straight")
      .positive()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        auto w = kinematics::wheels_from_radius(c.num(0), c.num(1), c.num_param(0), c.num_param(1));
        if (!w) {
          c.fault("drive.zero_radius",
                  "radius 0 at speed " + Value(c.num(0)).str() +
                      " needs an infinite rotation rate; use drive.wheels_from_rate to turn in "
                      "place");
          return;
        }
        emit_wheels(c, *w);
      });
}

// drive.wheels_from_curvature: eq. 4 with k = 1/R, which never divides.
BlockInfo wheels_from_curvature_info() {
  return wheel_outputs(
             with_separation(BlockInfo("drive.wheels_from_curvature",
                                       "Wheel speeds for a centre speed and a curvature k = 1/R "
                                       "(paper eq. 4 without the division): vR = vT (1 + k L/2), "
                                       "vL = vT (1 - k L/2); k = 0 drives straight")
                                 .category("drive")
                                 .input("speed", Type::number(), "centre speed vT (m/s)")
                                 .input("curvature", Type::number(),
                                        "signed curvature 1/R (1/m, positive left; 0 = straight)")))
      .on_fire([](FireContext& c) {
        if (ready(c)) {
          emit_wheels(c, kinematics::wheels_from_curvature(c.num(0), c.num(1), c.num_param(0)));
        }
      });
}

// drive.wheels_from_rate: eq. 2 and 3 solved for the wheels.
BlockInfo wheels_from_rate_info() {
  return wheel_outputs(
             with_separation(
                 BlockInfo("drive.wheels_from_rate",
                           "Wheel speeds for a centre speed and a rotation rate "
                           "(eq. 2 and 3 solved for the wheels): vR = vT + w L/2, "
                           "vL = vT - w L/2. vT = 0 turns in place")
                     .category("drive")
                     .input("speed", Type::number(), "centre speed vT (m/s)")
                     .input("omega", Type::number(), "rotation rate w (rad/s, positive left)")))
      .on_fire([](FireContext& c) {
        if (ready(c)) {
          emit_wheels(c, kinematics::wheels_from_rate(c.num(0), c.num(1), c.num_param(0)));
        }
      });
}

// drive.normalize_paper: eq. 5 as written.
BlockInfo normalize_paper_info() {
  return wheel_outputs(BlockInfo("drive.normalize_paper",
                                 "The paper's eq. 5: v / (|vR| + |vL|) for both wheels. The "
                                 "result always has |vR| + |vL| = 1, so every command becomes "
                                 "half power when straight, however slow it was (use "
                                 "drive.normalize to keep slow commands slow); two zero wheels "
                                 "stay zero")
                           .category("drive")
                           .input("left", Type::number(), "left wheel speed")
                           .input("right", Type::number(), "right wheel speed"))
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_wheels(c, kinematics::normalize_paper({c.num(0), c.num(1)}));
      });
}

// drive.normalize: eq. 5's purpose (powers in [-1, 1]) without its side effect.
BlockInfo normalize_info() {
  return wheel_outputs(
             BlockInfo("drive.normalize",
                       "Wheel speeds (m/s) to drive powers in [-1, 1]: v / max(max_speed, |vR|, "
                       "|vL|). Unlike eq. 5 (drive.normalize_paper), a command the drive can "
                       "follow keeps its speed (power = v / max_speed); a faster one is scaled "
                       "down with both wheels together, keeping the turning radius")
                 .category("drive")
                 .input("left", Type::number(), "left wheel speed (m/s)")
                 .input("right", Type::number(), "right wheel speed (m/s)"))
      .param("max_speed", Type::number(), 1.2, "m/s",
             "wheel speed at full power (Pioneer 3-DX: about 1.2 m/s)")
      .positive()
      .on_fire([](FireContext& c) {
        if (ready(c)) {
          emit_wheels(c, kinematics::normalize_to_power({c.num(0), c.num(1)}, c.num_param(0)));
        }
      });
}

BlockInfo speed_limit_info() {
  return BlockInfo("drive.speed_limit",
                   "Limits a centre speed to [-vmax, vmax] (the paper caps vT at 1 m/s)")
      .category("drive")
      .input("speed", Type::number(), "centre speed (m/s)")
      .output("out", Type::number(), "the speed, limited to [-vmax, vmax]")
      .output("limited", Type::boolean(), "true when the limit cut the speed")
      .param("vmax", Type::number(), 1.0, "m/s", "largest speed, forwards and backwards")
      .positive()
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        double v = c.num(0);
        double vmax = c.num_param(0);
        double limited = std::clamp(v, -vmax, vmax);
        c.emit(0, Value(limited));
        c.emit(1, Value(limited != v));
      });
}

struct AccelState {
  Wheels wheels;
  Time last = 0;
};

BlockInfo accel_limit_info() {
  return wheel_outputs(
             BlockInfo("drive.accel_limit",
                       "Limits the acceleration of a wheel pair: between firings dt seconds "
                       "apart no wheel changes by more than max_accel * dt; both changes are "
                       "scaled together, so the pair heads straight for the command. Starts "
                       "from rest at the start of the run")
                 .category("drive")
                 .input("left", Type::number(), "commanded left wheel speed (m/s)")
                 .input("right", Type::number(), "commanded right wheel speed (m/s)"))
      .param("max_accel", Type::number(), 1.0, "m/s^2",
             "largest change of a wheel's speed per second")
      .positive()
      .state<AccelState>()
      .on_start([](FireContext& c) {
        c.state<AccelState>() = {Wheels{0, 0}, c.now().t};
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        auto& s = c.state<AccelState>();
        double dt = blocks::seconds_since(c, s.last);
        Wheels w = kinematics::limit_change(s.wheels, {c.num(0), c.num(1)}, c.num_param(0) * dt);
        // The state is this block's own (nobody else reads it), so it is committed here
        // rather than in an update function.
        s = {w, c.now().t};
        emit_wheels(c, w);
      });
}

}  // namespace

void register_drive_blocks(BlockRegistry& r) {
  r.add(kinematics_info());
  r.add(wheels_from_radius_info());
  r.add(wheels_from_curvature_info());
  r.add(wheels_from_rate_info());
  r.add(normalize_paper_info());
  r.add(normalize_info());
  r.add(speed_limit_info());
  r.add(accel_limit_info());
}

}  // namespace formica
