// The control family. Expected values are worked out by hand, from the continuous-time
// solution, or with an independent implementation, as each comment says.
#include <gtest/gtest.h>

#include <cmath>

#include "block_test_util.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica {
namespace {

using namespace formica::testing;
constexpr double kEps = 1e-12;

// PID ------------------------------------------------------------------------------------------

TEST(ControlPid, Proportional) {
  BlockHarness h(standard_library(), "control.pid", {{"kp", 2.0}});
  EXPECT_EQ(num(h.fire({{"in", 0.5}}), "out"), 1.0);
  EXPECT_EQ(num(h.fire({{"in", -3.0}}), "out"), -6.0);
}

TEST(ControlPid, IntegralUsesElapsedTime) {
  BlockHarness h(standard_library(), "control.pid", {{"kp", 0.0}, {"ki", 1.0}});
  // By hand, rectangle rule on the current error: the first firing integrates over the
  // `dt` parameter (0.1 s), later ones over the real time since the previous firing.
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.0), "out"), 0.1, kEps);
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.5), "out"), 0.6, kEps);
  EXPECT_NEAR(num(h.fire({{"in", -2.0}}, 0.6), "out"), 0.4, kEps);
}

TEST(ControlPid, Derivative) {
  BlockHarness h(standard_library(), "control.pid", {{"kp", 0.0}, {"kd", 0.5}});
  EXPECT_EQ(num(h.fire({{"in", 0.0}}, 0.0), "out"), 0.0);  // no previous error: 0
  // 0.5 * (1 - 0) / 0.2 s.
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.2), "out"), 2.5, kEps);
  // A second wave at the same instant has no time step: the derivative term is kept.
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.2), "out"), 2.5, kEps);
}

TEST(ControlPid, AntiWindupByClamping) {
  BlockHarness h(standard_library(), "control.pid",
                 {{"kp", 0.0}, {"ki", 1.0}, {"out_min", -1.0}, {"out_max", 1.0}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.0), "out"), 0.1, kEps);
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 1.0), "out"), 1.0, kEps);
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 5.0), "out"), 1.0, kEps);  // saturated 4 s
  // Without anti-windup the integral would be 5 and one second of error -1 would leave the
  // output saturated at 1; clamped at 1, it comes down to 0 at once.
  EXPECT_NEAR(num(h.fire({{"in", -1.0}}, 6.0), "out"), 0.0, kEps);
}

TEST(ControlPid, ResetClearsTheMemory) {
  BlockHarness h(standard_library(), "control.pid", {{"kp", 0.0}, {"ki", 1.0}});
  h.fire({{"in", 1.0}}, 0.0);
  h.fire({{"in", 1.0}}, 2.0);
  EXPECT_EQ(data_outputs(h.fire({{"reset", true}}, 2.1)), 0u);
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 3.0), "out"), 0.1, kEps);  // first firing again
}

TEST(ControlPid, BadParametersAreLoadErrors) {
  EXPECT_TRUE(
      rejects_param("control.pid", {{"out_min", 1.0}, {"out_max", 1.0}}, "E032", "out_max"));
  EXPECT_TRUE(rejects_param("control.pid", {{"dt", 0}}, "E032", "dt"));
}

// Filters ---------------------------------------------------------------------------------------

TEST(ControlLowPass, ExactStepResponseWithIrregularSteps) {
  BlockHarness h(standard_library(), "control.low_pass", {{"tau", 1.0}});
  EXPECT_EQ(num(h.fire({{"in", 0.0}}, 0.0), "out"), 0.0);  // the first sample passes
  // A unit step just after t = 0: the continuous solution is 1 - exp(-t/tau), whatever the
  // sampling, because the discretisation is exact.
  for (double t : {1.0, 2.0, 2.5, 3.7, 3.71}) {
    EXPECT_NEAR(num(h.fire({{"in", 1.0}}, t), "out"), 1 - std::exp(-t), 1e-12) << t;
  }
}

TEST(ControlLowPass, TimeConstantMustBePositive) {
  EXPECT_TRUE(rejects_param("control.low_pass", {{"tau", 0}}, "E032", "tau"));
  EXPECT_TRUE(rejects_param("control.low_pass", {{"tau", -1.0}}, "E032", "tau"));
}

TEST(ControlRateLimiter, LimitsTheSlope) {
  BlockHarness h(standard_library(), "control.rate_limiter", {{"rate", 2.0}});
  EXPECT_EQ(num(h.fire({{"in", 0.0}}, 0.0), "out"), 0.0);
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.1), "out"), 0.2, kEps);  // 2/s * 0.1 s
  EXPECT_NEAR(num(h.fire({{"in", 1.0}}, 0.6), "out"), 1.0, kEps);  // 1.0 allowed, 0.8 needed
  EXPECT_NEAR(num(h.fire({{"in", -1.0}}, 0.7), "out"), 0.8, kEps);
  EXPECT_TRUE(rejects_param("control.rate_limiter", {{"rate", 0}}, "E032", "rate"));
}

TEST(ControlIntegrator, ZeroOrderHold) {
  BlockHarness h(standard_library(), "control.integrator");
  // By hand: 2 held for 0.5 s, then 3 held for 0.5 s, then 0.
  EXPECT_EQ(num(h.fire({{"in", 2.0}}, 0.0), "out"), 0.0);
  EXPECT_NEAR(num(h.fire({{"in", 3.0}}, 0.5), "out"), 1.0, kEps);
  EXPECT_NEAR(num(h.fire({{"in", 0.0}}, 1.0), "out"), 2.5, kEps);
  EXPECT_NEAR(num(h.fire({{"in", 0.0}}, 2.0), "out"), 2.5, kEps);
  EXPECT_EQ(data_outputs(h.fire({{"reset", true}}, 2.1)), 0u);
  EXPECT_EQ(num(h.fire({{"in", 1.0}}, 3.0), "out"), 0.0);
}

TEST(ControlIntegrator, Limits) {
  BlockHarness h(standard_library(), "control.integrator",
                 {{"initial", 0.5}, {"lo", 0.0}, {"hi", 2.0}});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(num(h.fire({{"in", 1.0}}, 0.0), "out"), 0.5);
  EXPECT_EQ(num(h.fire({{"in", -10.0}}, 3.0), "out"), 2.0);  // 3.5, limited
  EXPECT_EQ(num(h.fire({{"in", 0.0}}, 4.0), "out"), 0.0);    // 2 - 10, limited
  EXPECT_TRUE(
      rejects_param("control.integrator", {{"initial", 5.0}, {"hi", 2.0}}, "E032", "initial"));
  EXPECT_TRUE(rejects_param("control.integrator", {{"lo", 1.0}, {"hi", 0.0}}, "E032", "hi"));
}

TEST(ControlUnitDelay, EmitsThePreviousValue) {
  BlockHarness h(standard_library(), "control.unit_delay", {{"initial", -1.0}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  EXPECT_EQ(num(h.fire({{"tick", true}}), "out"), -1.0);
  // In one wave: the old value out, the new one stored.
  EXPECT_EQ(num(h.fire({{"tick", true}, {"in", 5.0}}), "out"), -1.0);
  EXPECT_EQ(num(h.fire({{"tick", true}}), "out"), 5.0);
  EXPECT_EQ(data_outputs(h.fire({{"in", 7.0}})), 0u);  // storing emits nothing
  EXPECT_EQ(num(h.fire({{"tick", true}}), "out"), 7.0);
  // A NaN is refused and the stored value kept.
  h.fire({{"in", kNaN}});
  EXPECT_TRUE(is_non_finite_fault(last_fault(h), "control"));
  EXPECT_EQ(num(h.fire({{"tick", true}}), "out"), 7.0);
}

// A loop clock -> d.<tick_port>, d.out -> n.x, n.out -> back into d, with `d` of the given type.
bool loop_compiles(const std::string& type, const std::string& tick_port,
                   const std::string& back_port, Diagnostics& diags) {
  std::string text = R"({
    "format": "formica-diagram/1", "name": "loop",
    "blocks": [
      {"id": "clock", "type": "flow.clock", "params": {"period": 0.1}},
      {"id": "d", "type": ")" +
                     type + R"("},
      {"id": "n", "type": "math.neg"}
    ],
    "wires": [
      {"from": "clock.tick", "to": "d.)" +
                     tick_port + R"("},
      {"from": "d.out", "to": "n.x"},
      {"from": "n.out", "to": "d.)" +
                     back_port + R"("}
    ]})";
  auto spec = load_diagram_text(text, "loop.diagram.json", diags);
  return spec && compile(*spec, standard_library(), diags) != nullptr;
}

TEST(ControlUnitDelay, BreaksACycle) {
  Diagnostics with_delay;
  EXPECT_TRUE(loop_compiles("control.unit_delay", "tick", "in", with_delay))
      << format_diagnostics(with_delay);
  // The same loop through an immediate input is a cycle within one wave.
  Diagnostics without;
  EXPECT_FALSE(loop_compiles("control.pid", "reset", "in", without));
  EXPECT_TRUE(without.contains("E042")) << format_diagnostics(without);
}

TEST(ControlMovingAverage, Window) {
  BlockHarness h(standard_library(), "control.moving_average", {{"window", 3}});
  ASSERT_TRUE(h.ok());
  // By hand: fewer samples than the window average what there is.
  EXPECT_EQ(num(h.fire({{"in", 1.0}}), "out"), 1.0);
  EXPECT_EQ(num(h.fire({{"in", 2.0}}), "out"), 1.5);
  EXPECT_EQ(num(h.fire({{"in", 3.0}}), "out"), 2.0);
  EXPECT_EQ(num(h.fire({{"in", 10.0}}), "out"), 5.0);  // (2 + 3 + 10) / 3
  EXPECT_TRUE(rejects_param("control.moving_average", {{"window", 0}}, "E032", "window"));
}

// Kalman filter ----------------------------------------------------------------------------------

// One axis of the constant-velocity filter, written out by hand: state (p, v), covariance
// [[a, b], [b, d]]. The 2-D filter is two of these, as its axes are independent.
struct AxisFilter {
  double p, v, a, b, d;
  void predict(double dt, double q) {
    p += v * dt;
    double a2 = a + 2 * dt * b + dt * dt * d + q * dt * dt * dt / 3;
    double b2 = b + dt * d + q * dt * dt / 2;
    double d2 = d + q * dt;
    a = a2;
    b = b2;
    d = d2;
  }
  void update(double m, double r) {
    double s = a + r * r;
    double k1 = a / s;
    double k2 = b / s;
    double innovation = m - p;
    p += k1 * innovation;
    v += k2 * innovation;
    // Covariance (I - K H) P, which the Joseph form equals for the optimal gain.
    double a2 = (1 - k1) * a;
    double b2 = (1 - k1) * b;
    double d2 = d - k2 * b;
    a = a2;
    b = b2;
    d = d2;
  }
};

TEST(ControlKalman, MatchesAnIndependentPerAxisFilter) {
  const double q = 0.5, r = 2.0, v0 = 1.5;
  BlockHarness h(standard_library(), "control.kalman_cv2d", {{"q", q}, {"r", r}, {"v0", v0}});
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  AxisFilter fx{3.0, 0, r * r, 0, v0 * v0};
  AxisFilter fz{-1.0, 0, r * r, 0, v0 * v0};
  Outputs first = h.fire({{"fix", v2(3.0, -1.0)}}, 0.0);
  EXPECT_EQ(first.at("position"), v2(3.0, -1.0));
  EXPECT_EQ(first.at("velocity"), v2(0, 0));
  EXPECT_NEAR(num(first, "sigma"), r, kEps);
  // Irregular fixes.
  const double times[] = {0.1, 0.3, 0.35, 1.0, 1.1};
  const double xs[] = {3.2, 3.1, 3.6, 4.0, 4.4};
  const double zs[] = {-1.1, -0.8, -1.4, -1.2, -1.6};
  double last = 0;
  for (int i = 0; i < 5; ++i) {
    Outputs out = h.fire({{"fix", v2(xs[i], zs[i])}}, times[i]);
    fx.predict(times[i] - last, q);
    fz.predict(times[i] - last, q);
    fx.update(xs[i], r);
    fz.update(zs[i], r);
    last = times[i];
    EXPECT_NEAR(x_of(out, "position"), fx.p, 1e-9) << i;
    EXPECT_NEAR(z_of(out, "position"), fz.p, 1e-9) << i;
    EXPECT_NEAR(x_of(out, "velocity"), fx.v, 1e-9) << i;
    EXPECT_NEAR(z_of(out, "velocity"), fz.v, 1e-9) << i;
    EXPECT_NEAR(num(out, "sigma"), std::sqrt((fx.a + fz.a) / 2), 1e-9) << i;
  }
}

TEST(ControlKalman, LearnsAConstantVelocity) {
  // Noise-free fixes of a robot at (1, -0.5) m/s: the estimate converges to that velocity.
  BlockHarness h(standard_library(), "control.kalman_cv2d", {{"r", 0.1}});
  Outputs out;
  for (int i = 0; i <= 200; ++i) {
    double t = 0.1 * i;
    out = h.fire({{"fix", v2(t, 2 - 0.5 * t)}}, t);
  }
  EXPECT_NEAR(x_of(out, "velocity"), 1.0, 1e-3);
  EXPECT_NEAR(z_of(out, "velocity"), -0.5, 1e-3);
  EXPECT_NEAR(x_of(out, "position"), 20.0, 1e-3);
}

TEST(ControlKalman, PredictTicks) {
  BlockHarness with_tick(standard_library(), "control.kalman_cv2d");
  BlockHarness without(standard_library(), "control.kalman_cv2d");
  EXPECT_EQ(data_outputs(with_tick.fire({{"predict", true}}, 0.0)), 0u);  // nothing before a fix
  with_tick.fire({{"fix", v2(0, 0)}}, 0.1);
  without.fire({{"fix", v2(0, 0)}}, 0.1);
  with_tick.fire({{"fix", v2(1, 0)}}, 1.1);
  without.fire({{"fix", v2(1, 0)}}, 1.1);
  // A prediction moves the position by velocity * dt.
  Outputs p = with_tick.fire({{"predict", true}}, 1.6);
  double vx = x_of(p, "velocity");
  EXPECT_GT(vx, 0.0);
  Outputs before = without.fire({{"predict", true}}, 1.1);  // dt = 0: the estimate itself
  EXPECT_NEAR(x_of(p, "position"), x_of(before, "position") + vx * 0.5, 1e-12);
  // Exact discretisation: a tick between fixes changes nothing that follows.
  Outputs a = with_tick.fire({{"fix", v2(2, 0.5)}}, 2.1);
  Outputs b = without.fire({{"fix", v2(2, 0.5)}}, 2.1);
  EXPECT_NEAR(x_of(a, "position"), x_of(b, "position"), 1e-12);
  EXPECT_NEAR(z_of(a, "velocity"), z_of(b, "velocity"), 1e-12);
  EXPECT_NEAR(num(a, "sigma"), num(b, "sigma"), 1e-12);
}

TEST(ControlKalman, NoiseParametersMustBePositive) {
  EXPECT_TRUE(rejects_param("control.kalman_cv2d", {{"r", 0}}, "E032", "r"));
  EXPECT_TRUE(rejects_param("control.kalman_cv2d", {{"q", -1.0}}, "E032", "q"));
}

TEST(ControlNonFinite, EveryControlBlockRejectsNaN) {
  expect_family_rejects_non_finite("control");
}

TEST(ControlCatalog, EveryBlockPortAndParameterIsDocumented) {
  expect_family_documented("control");
}

}  // namespace
}  // namespace formica
