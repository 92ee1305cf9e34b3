// The math family. Expected values are worked out by hand or with a different formula than
// the block's, as each comment says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "block_test_util.h"
#include "blocks/block_util.h"
#include "engine/core/geometry.h"

namespace formica {
namespace {

using namespace formica::testing;
constexpr double kPi = std::numbers::pi;
constexpr double kEps = 1e-12;

// The fault a fresh block raises for these inputs ("" if none), checking it emitted nothing.
std::string fault_of(const std::string& type, const std::map<std::string, Value>& in) {
  BlockHarness h(standard_library(), type);
  Outputs out = h.fire(in);
  EXPECT_EQ(data_outputs(out), 0u) << type;
  return last_fault(h);
}

TEST(MathArithmetic, BasicOperations) {
  // By hand.
  EXPECT_EQ(num(once("math.add", {{"a", 2.0}, {"b", 3.0}}), "out"), 5.0);
  EXPECT_EQ(num(once("math.sub", {{"a", 2.0}, {"b", 5.0}}), "out"), -3.0);
  EXPECT_EQ(num(once("math.mul", {{"a", -1.5}, {"b", 4.0}}), "out"), -6.0);
  EXPECT_EQ(num(once("math.div", {{"a", 7.0}, {"b", 2.0}}), "out"), 3.5);
  EXPECT_EQ(num(once("math.neg", {{"x", 2.5}}), "out"), -2.5);
  EXPECT_EQ(num(once("math.abs", {{"x", -4.0}}), "out"), 4.0);
  EXPECT_EQ(num(once("math.min", {{"a", -1.0}, {"b", 2.0}}), "out"), -1.0);
  EXPECT_EQ(num(once("math.max", {{"a", -1.0}, {"b", 2.0}}), "out"), 2.0);
}

TEST(MathArithmetic, IntInputsWidenToNumber) {
  Outputs out = once("math.add", {{"a", Value(2)}, {"b", Value(3)}});
  ASSERT_TRUE(out.at("out").is_number());
  EXPECT_EQ(out.at("out").as_number(), 5.0);
}

TEST(MathArithmetic, SignOfNegativeZeroPositive) {
  EXPECT_EQ(num(once("math.sign", {{"x", -3.0}}), "out"), -1.0);
  EXPECT_EQ(num(once("math.sign", {{"x", 0.0}}), "out"), 0.0);
  EXPECT_EQ(num(once("math.sign", {{"x", 1e-300}}), "out"), 1.0);
}

TEST(MathArithmetic, DivisionByZeroFaults) {
  EXPECT_EQ(fault_of("math.div", {{"a", 1.0}, {"b", 0.0}}), "math.div_zero");
  EXPECT_EQ(fault_of("math.div", {{"a", 0.0}, {"b", -0.0}}), "math.div_zero");
}

TEST(MathArithmetic, OverflowFaults) {
  // 1e308 * 10 exceeds the largest double (about 1.8e308).
  EXPECT_EQ(fault_of("math.mul", {{"a", 1e308}, {"b", 10.0}}), "math.overflow");
  EXPECT_EQ(fault_of("math.add", {{"a", 1.7e308}, {"b", 1.7e308}}), "math.overflow");
}

TEST(MathClamp, LimitsToRange) {
  // Default range [-1, 1].
  EXPECT_EQ(num(once("math.clamp", {{"x", 5.0}}), "out"), 1.0);
  EXPECT_EQ(num(once("math.clamp", {{"x", -5.0}}), "out"), -1.0);
  EXPECT_EQ(num(once("math.clamp", {{"x", 0.25}}), "out"), 0.25);
  EXPECT_EQ(num(once("math.clamp", {{"x", 7.0}}, {{"lo", 2}, {"hi", 3}}), "out"), 3.0);
}

TEST(MathClamp, InvertedRangeIsALoadError) {
  EXPECT_TRUE(rejects_param("math.clamp", {{"lo", 2}, {"hi", 1}}, "E032", "hi"));
}

TEST(MathFunctions, Trigonometry) {
  // Standard angles by hand: sin 30 deg = 1/2, cos 60 deg = 1/2, tan 45 deg = 1.
  EXPECT_NEAR(num(once("math.sin", {{"x", kPi / 6}}), "out"), 0.5, kEps);
  EXPECT_NEAR(num(once("math.cos", {{"x", kPi / 3}}), "out"), 0.5, kEps);
  EXPECT_NEAR(num(once("math.tan", {{"x", kPi / 4}}), "out"), 1.0, kEps);
  EXPECT_NEAR(num(once("math.asin", {{"x", 0.5}}), "out"), kPi / 6, kEps);
  EXPECT_NEAR(num(once("math.acos", {{"x", 0.5}}), "out"), kPi / 3, kEps);
  EXPECT_NEAR(num(once("math.atan", {{"x", 1.0}}), "out"), kPi / 4, kEps);
  EXPECT_NEAR(num(once("math.asin", {{"x", -1.0}}), "out"), -kPi / 2, kEps);
}

TEST(MathFunctions, Atan2Quadrants) {
  // The point (x, y) = (1, 1) is at 45 deg, (-1, 1) at 135 deg, (-1, -1) at -135 deg.
  EXPECT_NEAR(num(once("math.atan2", {{"y", 1.0}, {"x", 1.0}}), "out"), kPi / 4, kEps);
  EXPECT_NEAR(num(once("math.atan2", {{"y", 1.0}, {"x", -1.0}}), "out"), 3 * kPi / 4, kEps);
  EXPECT_NEAR(num(once("math.atan2", {{"y", -1.0}, {"x", -1.0}}), "out"), -3 * kPi / 4, kEps);
  EXPECT_EQ(fault_of("math.atan2", {{"y", 0.0}, {"x", 0.0}}), "math.domain");
}

TEST(MathFunctions, DomainErrorsFault) {
  EXPECT_EQ(fault_of("math.asin", {{"x", 1.5}}), "math.domain");
  EXPECT_EQ(fault_of("math.acos", {{"x", -2.0}}), "math.domain");
  EXPECT_EQ(fault_of("math.sqrt", {{"x", -1.0}}), "math.domain");
  EXPECT_EQ(fault_of("math.pow", {{"a", -8.0}, {"b", 1.0 / 3}}), "math.domain");
  EXPECT_EQ(fault_of("math.pow", {{"a", 0.0}, {"b", -1.0}}), "math.div_zero");
  EXPECT_EQ(fault_of("math.pow", {{"a", 10.0}, {"b", 400.0}}), "math.overflow");
}

TEST(MathFunctions, RootsPowersHypot) {
  EXPECT_EQ(num(once("math.sqrt", {{"x", 16.0}}), "out"), 4.0);
  EXPECT_EQ(num(once("math.pow", {{"a", 2.0}, {"b", 10.0}}), "out"), 1024.0);
  EXPECT_EQ(num(once("math.pow", {{"a", -2.0}, {"b", 3.0}}), "out"), -8.0);  // integer exponent
  EXPECT_EQ(num(once("math.hypot", {{"a", 3.0}, {"b", 4.0}}), "out"), 5.0);  // 3-4-5 triangle
  // a^2 overflows here, the hypotenuse does not: 1e200 * sqrt(2).
  EXPECT_NEAR(num(once("math.hypot", {{"a", 1e200}, {"b", 1e200}}), "out") / 1e200, std::sqrt(2.0),
              kEps);
}

TEST(MathAngles, WrapAngleIntoHalfOpenInterval) {
  auto wrap = [](double a) { return num(once("math.wrap_angle", {{"x", a}}), "out"); };
  // By hand: a whole turn added or removed.
  EXPECT_NEAR(wrap(3 * kPi / 2), -kPi / 2, kEps);
  EXPECT_NEAR(wrap(-3 * kPi / 2), kPi / 2, kEps);
  EXPECT_NEAR(wrap(0.5), 0.5, kEps);
  // The interval is (-pi, pi]: -pi maps to +pi, +pi stays.
  EXPECT_EQ(wrap(kPi), kPi);
  EXPECT_EQ(wrap(-kPi), kPi);
  EXPECT_NEAR(wrap(7 * kPi), kPi, 1e-9);
  // Far away, against fmod: 1000 rad minus whole turns.
  double r = std::fmod(1000.0, 2 * kPi);
  if (r > kPi) r -= 2 * kPi;
  EXPECT_NEAR(wrap(1000.0), r, 1e-9);
}

TEST(MathAngles, DegreesAndRadians) {
  EXPECT_NEAR(num(once("math.degrees", {{"x", kPi}}), "out"), 180.0, kEps);
  EXPECT_NEAR(num(once("math.radians", {{"x", 90.0}}), "out"), kPi / 2, kEps);
}

TEST(MathVectors, AddSubScaleNormDot) {
  Outputs a = once("math.vec_add", {{"a", v2(1, 2)}, {"b", v2(3, -5)}});
  EXPECT_EQ(x_of(a, "out"), 4.0);
  EXPECT_EQ(z_of(a, "out"), -3.0);
  Outputs s = once("math.vec_sub", {{"a", v2(1, 2)}, {"b", v2(3, -5)}});
  EXPECT_EQ(x_of(s, "out"), -2.0);
  EXPECT_EQ(z_of(s, "out"), 7.0);
  Outputs k = once("math.vec_scale", {{"v", v2(1, -2)}, {"k", 3.0}});
  EXPECT_EQ(x_of(k, "out"), 3.0);
  EXPECT_EQ(z_of(k, "out"), -6.0);
  EXPECT_EQ(num(once("math.vec_norm", {{"v", v2(3, 4)}}), "out"), 5.0);
  EXPECT_EQ(num(once("math.vec_dot", {{"a", v2(1, 2)}, {"b", v2(3, 4)}}), "out"), 11.0);
}

TEST(MathVectors, RotateFollowsTheHeadingConvention) {
  // Heading 0 is +Z; a quarter turn brings it to heading pi/2, which is +X.
  Outputs q = once("math.vec_rotate", {{"v", v2(0, 1)}, {"angle", kPi / 2}});
  EXPECT_NEAR(x_of(q, "out"), 1.0, kEps);
  EXPECT_NEAR(z_of(q, "out"), 0.0, kEps);
  // +X (heading pi/2) turned by another quarter points to -Z (heading pi).
  Outputs h = once("math.vec_rotate", {{"v", v2(1, 0)}, {"angle", kPi / 2}});
  EXPECT_NEAR(x_of(h, "out"), 0.0, kEps);
  EXPECT_NEAR(z_of(h, "out"), -1.0, kEps);
  // General case, checked by polar form: length kept, heading atan2(x, z) grows by angle.
  Outputs g = once("math.vec_rotate", {{"v", v2(2, 1)}, {"angle", 0.7}});
  double x = x_of(g, "out");
  double z = z_of(g, "out");
  EXPECT_NEAR(std::hypot(x, z), std::sqrt(5.0), kEps);
  EXPECT_NEAR(std::atan2(x, z), std::atan2(2.0, 1.0) + 0.7, kEps);
}

TEST(MathVectors, HeadingToPoints) {
  auto heading = [](Value from, Value to) {
    return num(once("math.heading_to", {{"from", from}, {"to", to}}), "heading");
  };
  // The four axis directions by hand: +Z is 0, +X is pi/2, -Z is pi, -X is -pi/2.
  EXPECT_NEAR(heading(v2(0, 0), v2(0, 5)), 0.0, kEps);
  EXPECT_NEAR(heading(v2(0, 0), v2(5, 0)), kPi / 2, kEps);
  EXPECT_NEAR(heading(v2(1, 1), v2(1, -4)), kPi, kEps);
  EXPECT_NEAR(heading(v2(0, 0), v2(-2, 0)), -kPi / 2, kEps);
  // A diagonal: from (1, 1) to (2, 2) is 45 deg towards +X.
  EXPECT_NEAR(heading(v2(1, 1), v2(2, 2)), kPi / 4, kEps);
  EXPECT_EQ(fault_of("math.heading_to", {{"from", v2(3, 4)}, {"to", v2(3, 4)}}), "math.domain");
}

TEST(MathVectors, BuildAndSplit) {
  Outputs m = once("math.make_vec2", {{"x", 1.5}, {"z", -2.0}});
  EXPECT_EQ(m.at("out"), v2(1.5, -2.0));
  Outputs s = once("math.split_vec2", {{"v", v2(1.5, -2.0)}});
  EXPECT_EQ(num(s, "x"), 1.5);
  EXPECT_EQ(num(s, "z"), -2.0);
  Outputs p = once("math.make_pose", {{"position", v2(1, 2)}, {"heading", 0.5}});
  EXPECT_EQ(p.at("out"), pose(1, 2, 0.5));
  Outputs sp = once("math.split_pose", {{"pose", pose(1, 2, 0.5)}});
  EXPECT_EQ(sp.at("position"), v2(1, 2));
  EXPECT_EQ(num(sp, "heading"), 0.5);
  EXPECT_EQ(once("math.pose_position", {{"pose", pose(1, 2, 0.5)}}).at("position"), v2(1, 2));
}

TEST(MathNonFinite, EveryMathBlockRejectsNaN) {
  expect_family_rejects_non_finite("math");
}

TEST(MathNonFinite, InfinityIsRejectedToo) {
  EXPECT_TRUE(is_non_finite_fault(fault_of("math.add", {{"a", kInf}, {"b", 1.0}}), "math"));
  EXPECT_TRUE(is_non_finite_fault(fault_of("math.vec_norm", {{"v", v2(0, -kInf)}}), "math"));
}

TEST(MathNonFinite, BlockSideCheckSeesInsideRecordsAndLists) {
  // The check every block runs on its inputs in checked builds (behind the engine's own at
  // the producer).
  EXPECT_TRUE(Value(1.0).finite());
  EXPECT_FALSE(Value(kNaN).finite());
  EXPECT_FALSE(pose(0, 0, -kInf).finite());
  EXPECT_FALSE(Value::list({Value(1.0), Value(kNaN)}).finite());
  EXPECT_TRUE(Value::list({Value("text"), Value(3), Value(true)}).finite());
}

TEST(MathGeometryHeader, WrapAngleMatchesBlock) {
  // The pure function shared with other families agrees with the definition (-pi, pi].
  for (double a = -20; a <= 20; a += 0.37) {
    double w = geometry::wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
  }
}

TEST(MathCatalog, EveryBlockPortAndParameterIsDocumented) {
  expect_family_documented("math");
}

}  // namespace
}  // namespace formica
