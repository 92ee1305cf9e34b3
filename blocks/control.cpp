// The control family: PID, first-order low-pass, rate limiter, integrator, unit delay,
// moving average and a constant-velocity Kalman filter for GPS fixes.
//
// Time: every block measures the real elapsed time between its firings (c.now(), integer
// nanoseconds), so a diagram may fire them at any rate, or irregularly. Where the first
// firing needs a step (the PID's integral), a `dt` parameter gives it.
//
// These blocks' state is their own (no other block can observe it), so each fire function
// commits it directly; only the unit delay, which must break cycles, uses the two-phase
// update with a deferred input.
//
// A non-finite input or result raises control.non_finite and the block emits nothing.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "blocks/block_util.h"
#include "blocks/kalman.h"
#include "blocks/library.h"

namespace formica {
namespace {

using blocks::emit_finite;
using blocks::inputs_finite;

constexpr std::string_view kNonFinite = "control.non_finite";
constexpr double kInf = std::numeric_limits<double>::infinity();

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}
std::string str(double v) {
  return Value(v).str();
}

// A reset input: any message except a bool false.
bool triggered(const FireContext& c, In<Value> reset) {
  if (!c.has(reset)) return false;
  const Value& v = c[reset];
  return !(v.is_bool() && !v.as_bool());
}

// PID -------------------------------------------------------------------------------------------

struct PidState {
  bool has_prev = false;
  Time last = 0;
  double prev_error = 0;
  double integral = 0;  // the integral term itself (ki already applied)
  double derivative = 0;
};

struct PidLimits {
  double lo;
  double hi;
};

struct Pid {
  static constexpr In<double> in{0};
  static constexpr In<Value> reset{1};
  static constexpr Out<double> out{0};
  static constexpr Param<double> kp{0};
  static constexpr Param<double> ki{1};
  static constexpr Param<double> kd{2};
  static constexpr Param<double> out_min{3};
  static constexpr Param<double> out_max{4};
  static constexpr Param<double> dt{5};
  static BlockInfo info() {
    return BlockInfo(
               "control.pid",
               "PID controller on the error e (input `in`): out = kp e + ki * integral(e dt) + "
               "kd de/dt, limited to "
               "[out_min, out_max]. dt is the time since the previous firing (the `dt` "
               "parameter at the first one, where the derivative is 0). Anti-windup by "
               "clamping (conditional integration): the integral grows only until the "
               "output saturates, never further in the saturating direction, and never "
               "beyond the output limits itself")
        .category("control")
        .input(in, "in", Type::number(), "the control error: setpoint minus measurement")
        .optional_input(reset, "reset", Type::any(),
                        "clears the integral and the derivative memory")
        .output(out, "out", Type::number(), "the control output")
        .param(kp, "kp", Type::number(), 1.0, "", "proportional gain")
        .param(ki, "ki", Type::number(), 0.0, "1/s", "integral gain")
        .param(kd, "kd", Type::number(), 0.0, "s", "derivative gain")
        .param(out_min, "out_min", Type::number(), -kInf, "", "lower output limit (default: none)")
        .param(out_max, "out_max", Type::number(), kInf, "", "upper output limit (default: none)")
        .param(dt, "dt", Type::number(), 0.1, "s",
               "step assumed at the first firing (paper: 100 ms)")
        .positive()
        .fires_on_any()
        .state<PidState>()
        .config<PidLimits>()
        .on_setup([](SetupContext& s) {
          double lo = s[out_min];
          double hi = s[out_max];
          if (!(lo < hi)) {
            return blocks::param_error(
                s, out_max, "E032",
                "parameter 'out_max' (" + str(hi) + ") is not above 'out_min' (" + str(lo) + ")",
                "make out_max > out_min");
          }
          s.set_config(PidLimits{lo, hi});
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<PidState>();
          if (triggered(c, reset)) s = PidState{};
          if (!c.has(in)) return;
          const auto& lim = c.config<PidLimits>();
          double e = c[in];
          double h = s.has_prev ? blocks::seconds_since(c, s.last) : c[dt];  // this step's dt
          double derivative = s.derivative;
          if (!s.has_prev) {
            derivative = 0;
          } else if (h > 0) {
            derivative = c[kd] * (e - s.prev_error) / h;
          }  // dt == 0 (two firings at one instant): keep the last derivative term
          double step = c[ki] * e * h;
          double integral = s.integral + step;
          double rest = c[kp] * e + derivative;
          // Conditional integration: the integral grows only until the output saturates, and
          // never further in the saturating direction; it may always move back.
          if (step > 0 && rest + integral > lim.hi) {
            integral = std::max(s.integral, lim.hi - rest);
          } else if (step < 0 && rest + integral < lim.lo) {
            integral = std::min(s.integral, lim.lo - rest);
          }
          integral = std::clamp(integral, lim.lo, lim.hi);
          double u = std::clamp(rest + integral, lim.lo, lim.hi);
          if (!blocks::all_finite({u, integral, derivative})) {
            return blocks::fault_result(c, kNonFinite);
          }
          s = {true, c.now().t, e, integral, derivative};
          c.emit(out, u);
        });
  }
};

// Filters -----------------------------------------------------------------------------------------

struct FilterState {
  bool has = false;
  Time last = 0;
  double y = 0;
};

struct LowPass {
  static constexpr In<double> in{0};
  static constexpr Out<double> out{0};
  static constexpr Param<double> tau{0};
  static BlockInfo info() {
    return BlockInfo("control.low_pass",
                     "First-order low-pass filter with time constant tau, discretised exactly for "
                     "the elapsed time dt: y += (1 - exp(-dt/tau)) (x - y). The first sample "
                     "passes unchanged")
        .category("control")
        .input(in, "in", Type::number(), "signal")
        .output(out, "out", Type::number(), "filtered signal")
        .param(tau, "tau", Type::number(), 1.0, "s", "time constant")
        .positive()
        .state<FilterState>()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<FilterState>();
          double x = c[in];
          double y = x;
          if (s.has) {
            double a = 1 - std::exp(-blocks::seconds_since(c, s.last) / c[tau]);
            y = s.y + a * (x - s.y);
          }
          s = {true, c.now().t, y};
          c.emit(out, y);
        });
  }
};

struct RateLimiter {
  static constexpr In<double> in{0};
  static constexpr Out<double> out{0};
  static constexpr Param<double> rate{0};
  static BlockInfo info() {
    return BlockInfo("control.rate_limiter",
                     "Limits how fast a signal changes: between firings dt seconds apart the "
                     "output moves towards the input by at most rate * dt. The first sample "
                     "passes unchanged")
        .category("control")
        .input(in, "in", Type::number(), "signal")
        .output(out, "out", Type::number(), "rate-limited signal")
        .param(rate, "rate", Type::number(), 1.0, "1/s", "largest change per second (units of in)")
        .positive()
        .state<FilterState>()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<FilterState>();
          double x = c[in];
          double y = x;
          if (s.has) {
            double max_step = c[rate] * blocks::seconds_since(c, s.last);
            y = s.y + std::clamp(x - s.y, -max_step, max_step);
          }
          s = {true, c.now().t, y};
          c.emit(out, y);
        });
  }
};

struct IntegratorState {
  bool started = false;
  bool has_prev = false;
  Time last = 0;
  double prev = 0;
  double y = 0;
};

struct IntegratorLimits {
  double lo;
  double hi;
};

struct Integrator {
  static constexpr In<double> in{0};
  static constexpr In<Value> reset{1};
  static constexpr Out<double> out{0};
  static constexpr Param<double> initial{0};
  static constexpr Param<double> lo{1};
  static constexpr Param<double> hi{2};
  static BlockInfo info() {
    return BlockInfo("control.integrator",
                     "Integral over time, each sample held until the next (zero-order hold, as a "
                     "command holds until changed): y += x_previous * dt, limited to [lo, hi]. "
                     "Emits at every sample, starting with `initial`")
        .category("control")
        .input(in, "in", Type::number(), "signal")
        .optional_input(reset, "reset", Type::any(),
                        "returns to `initial` and forgets the last sample")
        .output(out, "out", Type::number(), "the integral")
        .param(initial, "initial", Type::number(), 0.0, "", "value at the start and after reset")
        .param(lo, "lo", Type::number(), -kInf, "", "lower limit (default: none)")
        .param(hi, "hi", Type::number(), kInf, "", "upper limit (default: none)")
        .fires_on_any()
        .state<IntegratorState>()
        .config<IntegratorLimits>()
        .on_setup([](SetupContext& s) {
          double y0 = s[initial];
          double low = s[lo];
          double high = s[hi];
          if (high < low) {
            return blocks::param_error(
                s, hi, "E032",
                "parameter 'hi' (" + str(high) + ") is below 'lo' (" + str(low) + ")",
                "make hi >= lo");
          }
          if (y0 < low || y0 > high) {
            return blocks::param_error(s, initial, "E032",
                                       "parameter 'initial' (" + str(y0) + ") is outside [lo, hi]",
                                       "choose an initial value within the limits");
          }
          s.set_config(IntegratorLimits{low, high});
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<IntegratorState>();
          if (!s.started || triggered(c, reset)) s = {true, false, 0, 0, c[initial]};
          if (!c.has(in)) return;
          const auto& lim = c.config<IntegratorLimits>();
          double y = s.y;
          if (s.has_prev) {
            y = std::clamp(s.y + s.prev * blocks::seconds_since(c, s.last), lim.lo, lim.hi);
          }
          if (!std::isfinite(y)) return blocks::fault_result(c, kNonFinite);
          s = {true, true, c.now().t, c[in], y};
          c.emit(out, y);
        });
  }
};

// Delay and average ---------------------------------------------------------------------------

struct UnitDelay {
  static constexpr In<double> in{0};
  static constexpr In<Value> tick{1};
  static constexpr Out<double> out{0};
  static constexpr Param<double> initial{0};
  static BlockInfo info() {
    return BlockInfo("control.unit_delay",
                     "One-sample delay: `tick` emits the value stored by the last `in` before this "
                     "wave (`initial` before any). `in` is deferred (read at the end of the wave), "
                     "so the block breaks cycles: a tick and an in in one wave emit the old value "
                     "and then store the new one")
        .category("control")
        .deferred_input(in, "in", Type::number(), "value to store, read at the end of the wave")
        .input(tick, "tick", Type::any(), "emits the stored value")
        .output(out, "out", Type::number(), "the stored value")
        .param(initial, "initial", Type::number(), 0.0, "", "value emitted before any `in`")
        .state<FilterState>()
        .on_fire([](FireContext& c) {
          auto& s = c.state<FilterState>();
          c.emit(out, s.has ? s.y : c[initial]);
        })
        .on_update([](FireContext& c) {
          if (!c.has(in)) return;
          if (!std::isfinite(c[in])) {
            // A number input holds a number value (an int is finite), so str() is the value's.
            c.fault(kNonFinite, "input 'in' is not finite: " + str(c[in]));
            return;
          }
          c.state<FilterState>() = {true, c.now().t, c[in]};
        });
  }
};

struct AverageState {
  std::vector<double> samples;  // a ring of `window` samples, sized at start
  size_t next = 0;
  size_t count = 0;
};

struct MovingAverage {
  static constexpr In<double> in{0};
  static constexpr Out<double> out{0};
  static constexpr Param<int64_t> window{0};
  static BlockInfo info() {
    return BlockInfo("control.moving_average",
                     "Mean of the last `window` samples (of all samples so far while there are "
                     "fewer)")
        .category("control")
        .input(in, "in", Type::number(), "signal")
        .output(out, "out", Type::number(), "the mean")
        .param(window, "window", Type::integer(), 5, "", "samples averaged")
        .range(1, 100000)
        .state<AverageState>()
        .on_start([](FireContext& c) {
          auto& s = c.state<AverageState>();
          s.samples.assign(static_cast<size_t>(c[window]), 0.0);
          s.next = s.count = 0;
        })
        .on_retune([](FireContext& c) {
          // Another window: the latest samples that fit, oldest first.
          auto& s = c.state<AverageState>();
          const size_t size = static_cast<size_t>(c[window]);
          if (size == s.samples.size()) return;
          std::vector<double> ring(size, 0.0);
          const size_t keep = std::min(s.count, size);
          for (size_t i = 0; i < keep; ++i) {
            ring[i] = s.samples[(s.next + s.samples.size() - keep + i) % s.samples.size()];
          }
          s.samples = std::move(ring);
          s.count = keep;
          s.next = keep % size;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<AverageState>();
          s.samples[s.next] = c[in];
          s.next = (s.next + 1) % s.samples.size();
          s.count = std::min(s.count + 1, s.samples.size());
          // Summed afresh each time: a running sum would drift with rounding over a long run.
          double sum = 0;
          for (size_t i = 0; i < s.count; ++i) sum += s.samples[i];
          emit_finite(c, out, sum / static_cast<double>(s.count), kNonFinite);
        });
  }
};

// Kalman filter --------------------------------------------------------------------------------

struct KalmanState {
  bool initialised = false;
  Time last = 0;
  kalman::ConstantVelocity2D filter;
};

struct KalmanCv2d {
  static constexpr In<geometry::Vec2> fix{0};
  static constexpr In<Value> predict{1};
  static constexpr Out<geometry::Vec2> position{0};
  static constexpr Out<geometry::Vec2> velocity{1};
  static constexpr Out<double> sigma{2};
  static constexpr Param<double> q{0};
  static constexpr Param<double> r{1};
  static constexpr Param<double> v0{2};

  static void emit_estimate(FireContext& c, const kalman::ConstantVelocity2D& f) {
    const auto& x = f.x;
    double sd = std::sqrt(0.5 * (f.p(0, 0) + f.p(1, 1)));
    if (!blocks::all_finite({x(0), x(1), x(2), x(3), sd})) {
      return blocks::fault_result(c, kNonFinite);
    }
    c.emit(position, geometry::Vec2{x(0), x(1)});
    c.emit(velocity, geometry::Vec2{x(2), x(3)});
    c.emit(sigma, sd);
  }

  static BlockInfo info() {
    return BlockInfo("control.kalman_cv2d",
                     "Kalman filter for GPS fixes with a constant-velocity model, state [x, z, vx, "
                     "vz]. Each fix predicts over the time since the last firing, then corrects "
                     "with the fix (sigma r per axis); the first fix starts the filter with zero "
                     "velocity. A `predict` message alone predicts to now and emits the "
                     "prediction. Process noise: white acceleration of density q on each axis")
        .category("control")
        .input(fix, "fix", Type::vec2(), "measured position (m)")
        .optional_input(predict, "predict", Type::any(), "predicts to now without a fix")
        .output(position, "position", Type::vec2(), "estimated position (m)")
        .output(velocity, "velocity", Type::vec2(), "estimated velocity (m/s)")
        .output(sigma, "sigma", Type::number(),
                "estimated position standard deviation per axis (m)")
        .param(q, "q", Type::number(), 0.5, "m^2/s^3", "process noise: white acceleration density")
        .positive()
        .param(r, "r", Type::number(), 2.5, "m", "measurement standard deviation per axis")
        .positive()
        .param(v0, "v0", Type::number(), 1.0, "m/s", "standard deviation of the initial velocity")
        .positive()
        .fires_on_any()
        .state<KalmanState>()
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          auto& s = c.state<KalmanState>();
          if (c.has(fix)) {
            geometry::Vec2 m = c[fix];
            if (!s.initialised) {
              s.filter.init(m.x, m.z, c[r], c[v0]);
              s.initialised = true;
            } else {
              s.filter.predict(blocks::seconds_since(c, s.last), c[q]);
              s.filter.update(m.x, m.z, c[r]);
            }
          } else if (s.initialised) {
            s.filter.predict(blocks::seconds_since(c, s.last), c[q]);
          } else {
            return;  // nothing to predict from before the first fix
          }
          s.last = c.now().t;
          emit_estimate(c, s.filter);
        });
  }
};

}  // namespace

void register_control_blocks(BlockRegistry& r) {
  r.add(Pid::info());
  r.add(LowPass::info());
  r.add(RateLimiter::info());
  r.add(Integrator::info());
  r.add(UnitDelay::info());
  r.add(MovingAverage::info());
  r.add(KalmanCv2d::info());
}

}  // namespace formica
