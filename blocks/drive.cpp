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
#include "blocks/pioneer.h"

namespace formica {
namespace {

using blocks::all_finite;
using blocks::inputs_finite;
using kinematics::Wheels;

constexpr std::string_view kNonFinite = "drive.non_finite";

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}

// The wheel pair that the wheel-speed blocks emit, on their first two outputs.
struct WheelOutputs {
  Out<double> left;
  Out<double> right;
};
constexpr WheelOutputs wheel_outputs_at(uint16_t first) {
  return {Out<double>{first}, Out<double>{static_cast<uint16_t>(first + 1)}};
}

// Emits a wheel pair, or nothing if either overflowed.
void emit_wheels(FireContext& c, WheelOutputs out, Wheels w) {
  if (!all_finite({w.left, w.right})) return blocks::fault_result(c, kNonFinite);
  c.emit(out.left, w.left);
  c.emit(out.right, w.right);
}

// Every block with a wheel separation declares it first, as its parameter L.
BlockInfo with_separation(BlockInfo b, Param<double> separation) {
  return b
      .param(separation, "L", Type::number(), pioneer3dx::kWheelSeparation, "m",
             "wheel separation (Pioneer 3-DX: 0.3336 m)")
      .positive();
}

BlockInfo wheel_outputs(BlockInfo b, WheelOutputs out) {
  return b.output(out.left, "left", Type::number(), "left wheel speed (m/s)")
      .output(out.right, "right", Type::number(), "right wheel speed (m/s)");
}

// drive.kinematics: eq. 1, 2 and 3.
struct Kinematics {
  static constexpr In<double> left{0};
  static constexpr In<double> right{1};
  static constexpr Out<double> speed{0};
  static constexpr Out<double> omega{1};
  static constexpr Out<double> radius{2};
  static constexpr Out<bool> straight{3};
  static constexpr Param<double> L{0};
  static constexpr Param<double> straight_tolerance{1};

  static BlockInfo info() {
    return with_separation(
               BlockInfo("drive.kinematics",
                         "Motion of a differential-drive robot from its wheel speeds (paper eq. "
                         "1-3): centre speed vT = (vL + vR)/2, rotation rate w = (vR - vL)/L and "
                         "turning radius R = L/2 (vR + vL)/(vR - vL). Straight motion has no "
                         "finite radius: then `straight` is true and `radius` is not emitted")
                   .category("drive")
                   .input(left, "left", Type::number(), "left wheel speed vL (m/s)")
                   .input(right, "right", Type::number(), "right wheel speed vR (m/s)")
                   .output(speed, "speed", Type::number(), "centre speed vT (m/s), eq. 2")
                   .output(omega, "omega", Type::number(),
                           "rotation rate (rad/s, positive left), eq. 3")
                   .output(radius, "radius", Type::number(),
                           "signed turning radius (m, positive left), eq. 1; only when not "
                           "straight; 0 when turning in place")
                   .output(straight, "straight", Type::boolean(),
                           "true when |vR - vL| <= straight_tolerance (always emitted)"),
               L)
        .param(straight_tolerance, "straight_tolerance", Type::number(), 1e-9, "m/s",
               "wheel speed difference up to which the motion counts as straight")
        .non_negative()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          Wheels w{c[left], c[right]};
          double separation = c[L];
          double vt = kinematics::centre_speed(w);
          double rate = kinematics::rotation_rate(w, separation);
          if (!all_finite({vt, rate})) return blocks::fault_result(c, kNonFinite);
          auto r = kinematics::turning_radius(w, separation, c[straight_tolerance]);
          c.emit(speed, vt);
          c.emit(omega, rate);
          if (r) c.emit(radius, *r);
          c.emit(straight, !r.has_value());
        });
  }
};

// drive.wheels_from_radius: eq. 4 as written.
struct WheelsFromRadius {
  static constexpr In<double> speed{0};
  static constexpr In<double> radius{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);
  static constexpr Param<double> L{0};
  static constexpr Param<double> straight_radius{1};

  static BlockInfo info() {
    return wheel_outputs(
               with_separation(
                   BlockInfo("drive.wheels_from_radius",
                             "Wheel speeds for a centre speed and a turning radius (paper eq. 4): "
                             "vR = vT + vT L/(2R), vL = vT - vT L/(2R). |R| >= straight_radius "
                             "drives straight. R = 0 with vT != 0 would need an infinite rotation "
                             "rate and raises drive.zero_radius (turn in place with "
                             "drive.wheels_from_rate)")
                       .category("drive")
                       .input(speed, "speed", Type::number(), "centre speed vT (m/s)")
                       .input(radius, "radius", Type::number(),
                              "signed turning radius R (m, positive left)"),
                   L),
               out)
        .param(straight_radius, "straight_radius", Type::number(), 1e6, "m",
               "radius from which the motion is taken as straight")
        .positive()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto w = kinematics::wheels_from_radius(c[speed], c[radius], c[L], c[straight_radius]);
          if (!w) {
            c.fault("drive.zero_radius",
                    "radius 0 at speed " + Value(c[speed]).str() +
                        " needs an infinite rotation rate; use drive.wheels_from_rate to turn in "
                        "place");
            return;
          }
          emit_wheels(c, out, *w);
        });
  }
};

// drive.wheels_from_curvature: eq. 4 with k = 1/R, which never divides.
struct WheelsFromCurvature {
  static constexpr In<double> speed{0};
  static constexpr In<double> curvature{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);
  static constexpr Param<double> L{0};

  static BlockInfo info() {
    return wheel_outputs(with_separation(
                             BlockInfo("drive.wheels_from_curvature",
                                       "Wheel speeds for a centre speed and a curvature k = 1/R "
                                       "(paper eq. 4 without the division): vR = vT (1 + k L/2), "
                                       "vL = vT (1 - k L/2); k = 0 drives straight")
                                 .category("drive")
                                 .input(speed, "speed", Type::number(), "centre speed vT (m/s)")
                                 .input(curvature, "curvature", Type::number(),
                                        "signed curvature 1/R (1/m, positive left; 0 = straight)"),
                             L),
                         out)
        .on_fire([](FireContext& c) {
          if (ready(c)) {
            emit_wheels(c, out, kinematics::wheels_from_curvature(c[speed], c[curvature], c[L]));
          }
        });
  }
};

// drive.wheels_from_rate: eq. 2 and 3 solved for the wheels.
struct WheelsFromRate {
  static constexpr In<double> speed{0};
  static constexpr In<double> omega{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);
  static constexpr Param<double> L{0};

  static BlockInfo info() {
    return wheel_outputs(
               with_separation(BlockInfo("drive.wheels_from_rate",
                                         "Wheel speeds for a centre speed and a rotation rate "
                                         "(eq. 2 and 3 solved for the wheels): vR = vT + w L/2, "
                                         "vL = vT - w L/2. vT = 0 turns in place")
                                   .category("drive")
                                   .input(speed, "speed", Type::number(), "centre speed vT (m/s)")
                                   .input(omega, "omega", Type::number(),
                                          "rotation rate w (rad/s, positive left)"),
                               L),
               out)
        .on_fire([](FireContext& c) {
          if (ready(c)) {
            emit_wheels(c, out, kinematics::wheels_from_rate(c[speed], c[omega], c[L]));
          }
        });
  }
};

// drive.normalize_paper: eq. 5 as written.
struct NormalizePaper {
  static constexpr In<double> left{0};
  static constexpr In<double> right{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);

  static BlockInfo info() {
    return wheel_outputs(BlockInfo("drive.normalize_paper",
                                   "The paper's eq. 5: v / (|vR| + |vL|) for both wheels. The "
                                   "result always has |vR| + |vL| = 1, so every command becomes "
                                   "half power when straight, however slow it was (use "
                                   "drive.normalize to keep slow commands slow); two zero wheels "
                                   "stay zero")
                             .category("drive")
                             .input(left, "left", Type::number(), "left wheel speed")
                             .input(right, "right", Type::number(), "right wheel speed"),
                         out)
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_wheels(c, out, kinematics::normalize_paper({c[left], c[right]}));
        });
  }
};

// drive.normalize: eq. 5's purpose (powers in [-1, 1]) without its side effect.
struct Normalize {
  static constexpr In<double> left{0};
  static constexpr In<double> right{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);
  static constexpr Param<double> max_speed{0};

  static BlockInfo info() {
    return wheel_outputs(
               BlockInfo("drive.normalize",
                         "Wheel speeds (m/s) to drive powers in [-1, 1]: v / max(max_speed, |vR|, "
                         "|vL|). Unlike eq. 5 (drive.normalize_paper), a command the drive can "
                         "follow keeps its speed (power = v / max_speed); a faster one is scaled "
                         "down with both wheels together, keeping the turning radius")
                   .category("drive")
                   .input(left, "left", Type::number(), "left wheel speed (m/s)")
                   .input(right, "right", Type::number(), "right wheel speed (m/s)"),
               out)
        .param(max_speed, "max_speed", Type::number(), 1.2, "m/s",
               "wheel speed at full power (Pioneer 3-DX: about 1.2 m/s)")
        .positive()
        .on_fire([](FireContext& c) {
          if (ready(c)) {
            emit_wheels(c, out, kinematics::normalize_to_power({c[left], c[right]}, c[max_speed]));
          }
        });
  }
};

struct SpeedLimit {
  static constexpr In<double> speed{0};
  static constexpr Out<double> out{0};
  static constexpr Out<bool> limited{1};
  static constexpr Param<double> vmax{0};

  static BlockInfo info() {
    return BlockInfo("drive.speed_limit",
                     "Limits a centre speed to [-vmax, vmax] (the paper caps vT at 1 m/s)")
        .category("drive")
        .input(speed, "speed", Type::number(), "centre speed (m/s)")
        .output(out, "out", Type::number(), "the speed, limited to [-vmax, vmax]")
        .output(limited, "limited", Type::boolean(), "true when the limit cut the speed")
        .param(vmax, "vmax", Type::number(), 1.0, "m/s", "largest speed, forwards and backwards")
        .positive()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          double v = c[speed];
          double top = c[vmax];
          double capped = std::clamp(v, -top, top);
          c.emit(out, capped);
          c.emit(limited, capped != v);
        });
  }
};

struct AccelState {
  Wheels wheels;
  Time last = 0;
};

struct AccelLimit {
  static constexpr In<double> left{0};
  static constexpr In<double> right{1};
  static constexpr WheelOutputs out = wheel_outputs_at(0);
  static constexpr Param<double> max_accel{0};

  static BlockInfo info() {
    return wheel_outputs(
               BlockInfo("drive.accel_limit",
                         "Limits the acceleration of a wheel pair: between firings dt seconds "
                         "apart no wheel changes by more than max_accel * dt; both changes are "
                         "scaled together, so the pair heads straight for the command. Starts "
                         "from rest at the start of the run")
                   .category("drive")
                   .input(left, "left", Type::number(), "commanded left wheel speed (m/s)")
                   .input(right, "right", Type::number(), "commanded right wheel speed (m/s)"),
               out)
        .param(max_accel, "max_accel", Type::number(), 1.0, "m/s^2",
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
          Wheels w = kinematics::limit_change(s.wheels, {c[left], c[right]}, c[max_accel] * dt);
          // The state is this block's own (nobody else reads it), so it is committed here
          // rather than in an update function.
          s = {w, c.now().t};
          emit_wheels(c, out, w);
        });
  }
};

}  // namespace

void register_drive_blocks(BlockRegistry& r) {
  r.add(Kinematics::info());
  r.add(WheelsFromRadius::info());
  r.add(WheelsFromCurvature::info());
  r.add(WheelsFromRate::info());
  r.add(NormalizePaper::info());
  r.add(Normalize::info());
  r.add(SpeedLimit::info());
  r.add(AccelLimit::info());
}

}  // namespace formica
