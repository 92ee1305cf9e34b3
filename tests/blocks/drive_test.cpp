// The drive family: the paper's equations 1-5 and the command limits. Expected values are
// worked out by hand or with an independent formula, as each comment says.
#include <gtest/gtest.h>

#include <cmath>

#include "block_test_util.h"
#include "blocks/kinematics.h"

namespace formica {
namespace {

using namespace formica::testing;
constexpr double kL = 0.3336;  // Pioneer 3-DX wheel separation, the default
constexpr double kEps = 1e-12;

Outputs wheels(double left, double right) {
  return once("drive.kinematics", {{"left", left}, {"right", right}});
}

// Eq. 1-3 -------------------------------------------------------------------------------------

TEST(DriveKinematics, LeftTurn) {
  Outputs out = wheels(0.4, 0.6);
  // Eq. 2 by hand: (0.4 + 0.6)/2. Eq. 3: 0.2 / 0.3336.
  EXPECT_NEAR(num(out, "speed"), 0.5, kEps);
  EXPECT_NEAR(num(out, "omega"), 0.2 / kL, kEps);
  EXPECT_FALSE(flag(out, "straight"));
  // Eq. 1 checked with the other formula R = vT / omega = 0.5 / (0.2 / L) = 2.5 L = 0.834.
  EXPECT_NEAR(num(out, "radius"), 0.5 / (0.2 / kL), 1e-12);
  EXPECT_NEAR(num(out, "radius"), 0.834, 1e-12);
}

TEST(DriveKinematics, RightTurnHasNegativeRadiusAndRate) {
  Outputs out = wheels(0.6, 0.4);
  EXPECT_NEAR(num(out, "radius"), -0.834, 1e-12);
  EXPECT_NEAR(num(out, "omega"), -0.2 / kL, kEps);
}

TEST(DriveKinematics, StraightMotionHasNoRadius) {
  Outputs out = wheels(0.7, 0.7);
  EXPECT_TRUE(flag(out, "straight"));
  EXPECT_EQ(out.count("radius"), 0u);  // R would be infinite: not emitted
  EXPECT_EQ(num(out, "omega"), 0.0);
  EXPECT_NEAR(num(out, "speed"), 0.7, kEps);
  // Standing still is straight too.
  Outputs still = wheels(0, 0);
  EXPECT_TRUE(flag(still, "straight"));
  EXPECT_EQ(num(still, "speed"), 0.0);
}

TEST(DriveKinematics, TurningInPlace) {
  Outputs out = wheels(-0.5, 0.5);
  // Eq. 1 by hand: (vR + vL) = 0, so R = 0; eq. 2: vT = 0; eq. 3: 1 / L.
  EXPECT_EQ(num(out, "radius"), 0.0);
  EXPECT_EQ(num(out, "speed"), 0.0);
  EXPECT_NEAR(num(out, "omega"), 1.0 / kL, kEps);
  EXPECT_FALSE(flag(out, "straight"));
}

TEST(DriveKinematics, WheelSeparationMustBePositive) {
  EXPECT_TRUE(rejects_param("drive.kinematics", {{"L", 0}}, "E032", "L"));
  EXPECT_TRUE(rejects_param("drive.kinematics", {{"L", -0.3}}, "E032", "L"));
  EXPECT_TRUE(rejects_param("drive.wheels_from_radius", {{"L", 0}}, "E032", "L"));
  EXPECT_TRUE(rejects_param("drive.wheels_from_curvature", {{"L", 0.0}}, "E032", "L"));
  EXPECT_TRUE(rejects_param("drive.wheels_from_rate", {{"L", -1}}, "E032", "L"));
}

// Eq. 4 ---------------------------------------------------------------------------------------

TEST(DriveWheelsFromRadius, PaperEquation4) {
  // By hand: vT L/(2R) = 0.5 * 0.3336 / (2 * 0.834) = 0.1, so vR = 0.6, vL = 0.4.
  Outputs out = once("drive.wheels_from_radius", {{"speed", 0.5}, {"radius", 0.834}});
  EXPECT_NEAR(num(out, "right"), 0.6, kEps);
  EXPECT_NEAR(num(out, "left"), 0.4, kEps);
  Outputs right = once("drive.wheels_from_radius", {{"speed", 0.5}, {"radius", -0.834}});
  EXPECT_NEAR(num(right, "right"), 0.4, kEps);
  EXPECT_NEAR(num(right, "left"), 0.6, kEps);
}

TEST(DriveWheelsFromRadius, InvertsEquation1) {
  // Eq. 1 computed here from the wheels must give back the radius, and eq. 2 the speed.
  for (double v : {0.3, 1.0, -0.4}) {
    for (double r : {0.2, 0.834, 5.0, -2.0, 100.0}) {
      Outputs out = once("drive.wheels_from_radius", {{"speed", v}, {"radius", r}});
      double vl = num(out, "left");
      double vr = num(out, "right");
      EXPECT_NEAR(kL / 2 * (vr + vl) / (vr - vl), r, 1e-9 * std::abs(r)) << v << " " << r;
      EXPECT_NEAR((vl + vr) / 2, v, kEps);
    }
  }
}

TEST(DriveWheelsFromRadius, HugeRadiusIsStraight) {
  for (double r : {1e6, -1e6, 1e300}) {
    Outputs out = once("drive.wheels_from_radius", {{"speed", 0.8}, {"radius", r}});
    EXPECT_EQ(num(out, "left"), 0.8) << r;
    EXPECT_EQ(num(out, "right"), 0.8) << r;
  }
}

TEST(DriveWheelsFromRadius, ZeroRadius) {
  // Standing still: both wheels 0, whatever the radius.
  Outputs still = once("drive.wheels_from_radius", {{"speed", 0.0}, {"radius", 0.0}});
  EXPECT_EQ(num(still, "left"), 0.0);
  EXPECT_EQ(num(still, "right"), 0.0);
  // Moving on a zero radius needs an infinite rotation rate.
  BlockHarness h(standard_library(), "drive.wheels_from_radius");
  Outputs out = h.fire({{"speed", 0.5}, {"radius", 0.0}});
  EXPECT_EQ(data_outputs(out), 0u);
  EXPECT_EQ(last_fault(h), "drive.zero_radius");
}

TEST(DriveWheelsFromCurvature, StraightAndCurved) {
  Outputs straight = once("drive.wheels_from_curvature", {{"speed", 0.8}, {"curvature", 0.0}});
  EXPECT_EQ(num(straight, "left"), 0.8);
  EXPECT_EQ(num(straight, "right"), 0.8);
  // k = 1/0.834 is the left turn above: 0.4 and 0.6.
  Outputs curved = once("drive.wheels_from_curvature", {{"speed", 0.5}, {"curvature", 1 / 0.834}});
  EXPECT_NEAR(num(curved, "left"), 0.4, kEps);
  EXPECT_NEAR(num(curved, "right"), 0.6, kEps);
}

TEST(DriveWheelsFromRate, TurnInPlaceAndArc) {
  // By hand: omega L/2 = 2 * 0.3336 / 2 = 0.3336 either side of vT = 0.
  Outputs spin = once("drive.wheels_from_rate", {{"speed", 0.0}, {"omega", 2.0}});
  EXPECT_NEAR(num(spin, "left"), -kL, kEps);
  EXPECT_NEAR(num(spin, "right"), kL, kEps);
  // Eq. 3 computed here from the result gives omega back.
  Outputs arc = once("drive.wheels_from_rate", {{"speed", 0.5}, {"omega", -0.7}});
  EXPECT_NEAR((num(arc, "right") - num(arc, "left")) / kL, -0.7, kEps);
  EXPECT_NEAR((num(arc, "right") + num(arc, "left")) / 2, 0.5, kEps);
}

// Eq. 5 ---------------------------------------------------------------------------------------

TEST(DriveNormalizePaper, SumOfMagnitudesIsOne) {
  struct Row {
    double l, r, want_l, want_r;
  };
  // By hand: divide by |l| + |r|.
  const Row rows[] = {{0.4, 0.6, 0.4, 0.6}, {2, 6, 0.25, 0.75},   {-1, 1, -0.5, 0.5},
                      {3, -1, 0.75, -0.25}, {0.1, 0.1, 0.5, 0.5},  // slow becomes half power
                      {0, 0, 0, 0}};
  for (const Row& row : rows) {
    Outputs out = once("drive.normalize_paper", {{"left", row.l}, {"right", row.r}});
    EXPECT_NEAR(num(out, "left"), row.want_l, kEps) << row.l << " " << row.r;
    EXPECT_NEAR(num(out, "right"), row.want_r, kEps) << row.l << " " << row.r;
  }
}

TEST(DriveNormalize, SlowStaysSlowFastIsScaledTogether) {
  struct Row {
    double l, r, want_l, want_r;
  };
  // By hand with max_speed 1.2: within range v / 1.2; beyond, v / max(|l|, |r|).
  const Row rows[] = {{0.6, 0.6, 0.5, 0.5}, {0.12, 0.12, 0.1, 0.1}, {2.4, 1.2, 1.0, 0.5},
                      {-3, 1.5, -1.0, 0.5}, {0, 0, 0, 0},           {1.2, -1.2, 1.0, -1.0}};
  for (const Row& row : rows) {
    Outputs out = once("drive.normalize", {{"left", row.l}, {"right", row.r}});
    EXPECT_NEAR(num(out, "left"), row.want_l, kEps) << row.l << " " << row.r;
    EXPECT_NEAR(num(out, "right"), row.want_r, kEps) << row.l << " " << row.r;
  }
  EXPECT_TRUE(rejects_param("drive.normalize", {{"max_speed", 0}}, "E032", "max_speed"));
}

TEST(DriveNormalize, KeepsTheTurningRadius) {
  // Eq. 1 on the powers equals eq. 1 on the speeds: the ratio survives the scaling.
  Outputs out = once("drive.normalize", {{"left", 1.5}, {"right", 2.5}});
  double l = num(out, "left");
  double r = num(out, "right");
  EXPECT_NEAR((r + l) / (r - l), (2.5 + 1.5) / (2.5 - 1.5), 1e-12);
  EXPECT_NEAR(r, 1.0, kEps);
}

// Limits --------------------------------------------------------------------------------------

TEST(DriveSpeedLimit, ClampsToVmax) {
  Outputs fast = once("drive.speed_limit", {{"speed", 1.5}});
  EXPECT_EQ(num(fast, "out"), 1.0);  // the paper's 1 m/s
  EXPECT_TRUE(flag(fast, "limited"));
  EXPECT_EQ(num(once("drive.speed_limit", {{"speed", -2.0}}), "out"), -1.0);
  Outputs slow = once("drive.speed_limit", {{"speed", 0.3}});
  EXPECT_EQ(num(slow, "out"), 0.3);
  EXPECT_FALSE(flag(slow, "limited"));
  EXPECT_EQ(num(once("drive.speed_limit", {{"speed", 0.9}}, {{"vmax", 0.5}}), "out"), 0.5);
  EXPECT_TRUE(rejects_param("drive.speed_limit", {{"vmax", 0}}, "E032", "vmax"));
}

TEST(DriveAccelLimit, RampsFromRestUsingElapsedTime) {
  BlockHarness h(standard_library(), "drive.accel_limit", {{"max_accel", 1.0}});
  ASSERT_TRUE(h.ok());
  // By hand, 1 m/s^2: 0.1 s after the start the wheels may reach 0.1 m/s.
  Outputs a = h.fire({{"left", 1.0}, {"right", 1.0}}, 0.1);
  EXPECT_NEAR(num(a, "left"), 0.1, kEps);
  EXPECT_NEAR(num(a, "right"), 0.1, kEps);
  // 0.25 s later: 0.35.
  Outputs b = h.fire({{"left", 1.0}, {"right", 1.0}}, 0.35);
  EXPECT_NEAR(num(b, "left"), 0.35, kEps);
  // A change of (+0.65, -0.35) limited to 0.1 on the larger: both scaled by 0.1/0.65.
  Outputs c = h.fire({{"left", 1.0}, {"right", 0.0}}, 0.45);
  EXPECT_NEAR(num(c, "left"), 0.35 + 0.1, 1e-9);
  EXPECT_NEAR(num(c, "right"), 0.35 - 0.35 * 0.1 / 0.65, 1e-9);
  // A command within reach is met exactly.
  Outputs d = h.fire({{"left", 0.5}, {"right", 0.3}}, 0.55);
  EXPECT_EQ(num(d, "left"), 0.5);
  EXPECT_EQ(num(d, "right"), 0.3);
  // Two waves at one instant: no time, no change.
  Outputs e = h.fire({{"left", -1.0}, {"right", -1.0}}, 0.55);
  EXPECT_EQ(num(e, "left"), 0.5);
  EXPECT_TRUE(rejects_param("drive.accel_limit", {{"max_accel", -1}}, "E032", "max_accel"));
}

TEST(DriveNonFinite, EveryDriveBlockRejectsNaN) {
  expect_family_rejects_non_finite("drive");
}

TEST(DriveKinematicsHeader, RadiusTooLargeForADoubleIsStraight) {
  // The wheels differ by one ulp of 1e300: (vR + vL)/(vR - vL) is about 1e16, times L/2 =
  // 5e299 overflows. That is straight motion, never an infinite radius.
  auto r = kinematics::turning_radius({1e300, std::nextafter(1e300, 2e300)}, 1e300, 0.0);
  EXPECT_FALSE(r.has_value());
}

TEST(DriveCatalog, EveryBlockPortAndParameterIsDocumented) {
  expect_family_documented("drive");
}

}  // namespace
}  // namespace formica
