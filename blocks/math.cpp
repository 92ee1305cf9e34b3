// The math family: arithmetic, functions and plane vectors on numbers, vec2 and pose.
//
// Every block checks its inputs and its result: a non-finite input raises math.non_finite,
// an argument outside a function's domain math.domain, a division by zero math.div_zero
// and a result too large for a double math.overflow. In each case the block emits nothing,
// so NaN and infinity never travel on a wire.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "blocks/block_util.h"
#include "engine/core/geometry.h"
#include "blocks/library.h"

namespace formica {
namespace {

using blocks::emit_finite;
using blocks::inputs_finite;
using blocks::value_of;
using blocks::vec2_of;
namespace geo = geometry;

constexpr std::string_view kNonFinite = "math.non_finite";
constexpr std::string_view kDomain = "math.domain";
constexpr std::string_view kDivZero = "math.div_zero";
constexpr std::string_view kOverflow = "math.overflow";
// What a kernel returns where its block has no result (BlockInfo::on_number).
constexpr double kNoResult = std::numeric_limits<double>::quiet_NaN();

bool ready(FireContext& c) {
  return inputs_finite(c, kNonFinite);
}
void emit_number(FireContext& c, double v) {
  emit_finite(c, 0, v, kOverflow);
}
void domain(FireContext& c, std::string message) {
  c.fault(kDomain, std::move(message));
}
std::string str(double v) {
  return Value(v).str();
}

// The fault of a block whose inputs were finite but whose result is not: it overflowed.
void overflow(FireContext& c, double result) {
  c.fault(kOverflow, "result is not finite (" + str(result) + ")");
}

// Shapes shared by many blocks; each block still has exactly one descriptor below. Blocks
// that are their arithmetic give it as a kernel (BlockInfo::on_number), which the engine
// fuses with its neighbours in a wave.
BlockInfo unary(std::string type, std::string doc, std::string x_doc, std::string out_doc,
                NumberKernel kernel, ExplainFn explain = overflow) {
  return BlockInfo(std::move(type), std::move(doc))
      .category("math")
      .input("x", Type::number(), std::move(x_doc))
      .output("out", Type::number(), std::move(out_doc))
      .on_number(kernel, explain);
}

BlockInfo binary(std::string type, std::string doc, std::string a_doc, std::string b_doc,
                 std::string out_doc, NumberKernel kernel, ExplainFn explain = overflow) {
  return BlockInfo(std::move(type), std::move(doc))
      .category("math")
      .input("a", Type::number(), std::move(a_doc))
      .input("b", Type::number(), std::move(b_doc))
      .output("out", Type::number(), std::move(out_doc))
      .on_number(kernel, explain);
}

// Arithmetic ----------------------------------------------------------------------------

BlockInfo add_info() {
  return binary("math.add", "Sum of two numbers: out = a + b", "first addend", "second addend",
                "a + b", [](double a, double b) { return a + b; });
}

BlockInfo sub_info() {
  return binary("math.sub", "Difference: out = a - b", "minuend", "subtrahend", "a - b",
                [](double a, double b) { return a - b; });
}

BlockInfo mul_info() {
  return binary("math.mul", "Product: out = a * b", "first factor", "second factor", "a * b",
                [](double a, double b) { return a * b; });
}

BlockInfo div_info() {
  return binary(
      "math.div", "Quotient: out = a / b; b = 0 raises math.div_zero", "dividend",
      "divisor, not zero", "a / b", [](double a, double b) { return b != 0.0 ? a / b : kNoResult; },
      [](FireContext& c, double result) {
        if (c.num(1) != 0.0) return overflow(c, result);
        c.fault(kDivZero, "division of " + str(c.num(0)) + " by zero");
      });
}

BlockInfo neg_info() {
  return unary("math.neg", "Negation: out = -x", "number", "-x",
               [](double x, double) { return -x; });
}

BlockInfo abs_info() {
  return unary("math.abs", "Absolute value: out = |x|", "number", "|x|",
               [](double x, double) { return std::abs(x); });
}

BlockInfo sign_info() {
  return unary("math.sign", "Sign: out = -1, 0 or 1 as x is negative, zero or positive", "number",
               "-1, 0 or 1", [](double x, double) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); });
}

BlockInfo min_info() {
  return binary("math.min", "Smaller of two numbers: out = min(a, b)", "number", "number",
                "min(a, b)", [](double a, double b) { return std::min(a, b); });
}

BlockInfo max_info() {
  return binary("math.max", "Larger of two numbers: out = max(a, b)", "number", "number",
                "max(a, b)", [](double a, double b) { return std::max(a, b); });
}

struct ClampRange {
  double lo;
  double hi;
};

BlockInfo clamp_info() {
  return BlockInfo("math.clamp", "Limits a number to [lo, hi]: out = min(max(x, lo), hi)")
      .category("math")
      .input("x", Type::number(), "number to limit")
      .output("out", Type::number(), "x limited to [lo, hi]")
      .param("lo", Type::number(), -1.0, "", "lower limit")
      .param("hi", Type::number(), 1.0, "", "upper limit, at least lo")
      .on_setup([](SetupContext& s) {
        double lo = s.param(0).as_number();
        double hi = s.param(1).as_number();
        if (hi < lo) {
          return blocks::param_error(
              s, 1, "E032", "parameter 'hi' (" + str(hi) + ") is below 'lo' (" + str(lo) + ")",
              "make hi >= lo");
        }
        s.set_config(ClampRange{lo, hi});
        return true;
      })
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const auto& r = c.config<ClampRange>();
        emit_number(c, std::clamp(c.num(0), r.lo, r.hi));
      });
}

// Functions -------------------------------------------------------------------------------

BlockInfo sqrt_info() {
  return unary(
      "math.sqrt", "Square root: out = sqrt(x); x < 0 raises math.domain", "number, not negative",
      "sqrt(x)", [](double x, double) { return x >= 0 ? std::sqrt(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c.num(0);
        if (x >= 0) return overflow(c, result);
        domain(c, "square root of a negative number (" + str(x) + ")");
      });
}

// A negative base needs an integer exponent; zero has no negative powers.
bool pow_defined(double a, double b) {
  return !(a < 0 && b != std::trunc(b)) && !(a == 0 && b < 0);
}

BlockInfo pow_info() {
  return binary(
      "math.pow",
      "Power: out = a^b. A negative base needs an integer exponent (math.domain); zero to a "
      "negative power raises math.div_zero",
      "base", "exponent", "a^b",
      [](double a, double b) { return pow_defined(a, b) ? std::pow(a, b) : kNoResult; },
      [](FireContext& c, double result) {
        double a = c.num(0);
        double b = c.num(1);
        if (pow_defined(a, b)) return overflow(c, result);
        if (a < 0)
          return domain(c, "negative base " + str(a) + " to the non-integer power " + str(b));
        c.fault(kDivZero, "zero to the negative power " + str(b));
      });
}

BlockInfo hypot_info() {
  return binary("math.hypot", "Length of the hypotenuse: out = sqrt(a^2 + b^2), without overflow",
                "first leg", "second leg", "sqrt(a^2 + b^2)",
                [](double a, double b) { return std::hypot(a, b); });
}

BlockInfo sin_info() {
  return unary("math.sin", "Sine: out = sin(x)", "angle (rad)", "sin(x)",
               [](double x, double) { return std::sin(x); });
}

BlockInfo cos_info() {
  return unary("math.cos", "Cosine: out = cos(x)", "angle (rad)", "cos(x)",
               [](double x, double) { return std::cos(x); });
}

BlockInfo tan_info() {
  return unary("math.tan", "Tangent: out = tan(x)", "angle (rad)", "tan(x)",
               [](double x, double) { return std::tan(x); });
}

BlockInfo asin_info() {
  return unary(
      "math.asin", "Arc sine: out = asin(x) in [-pi/2, pi/2]; |x| > 1 raises math.domain",
      "number in [-1, 1]", "angle (rad)",
      [](double x, double) { return std::abs(x) <= 1 ? std::asin(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c.num(0);
        if (std::abs(x) <= 1) return overflow(c, result);
        domain(c, "asin of " + str(x) + ", outside [-1, 1]");
      });
}

BlockInfo acos_info() {
  return unary(
      "math.acos", "Arc cosine: out = acos(x) in [0, pi]; |x| > 1 raises math.domain",
      "number in [-1, 1]", "angle (rad)",
      [](double x, double) { return std::abs(x) <= 1 ? std::acos(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c.num(0);
        if (std::abs(x) <= 1) return overflow(c, result);
        domain(c, "acos of " + str(x) + ", outside [-1, 1]");
      });
}

BlockInfo atan_info() {
  return unary("math.atan", "Arc tangent: out = atan(x) in (-pi/2, pi/2)", "number", "angle (rad)",
               [](double x, double) { return std::atan(x); });
}

BlockInfo atan2_info() {
  return BlockInfo("math.atan2",
                   "Angle of the point (x, y) from the +x axis: out = atan2(y, x) in (-pi, pi]. "
                   "The origin has no angle and raises math.domain. For headings (from +Z "
                   "towards +X) use math.heading_to")
      .category("math")
      .input("y", Type::number(), "ordinate")
      .input("x", Type::number(), "abscissa")
      .output("out", Type::number(), "angle (rad)")
      .on_number([](double y, double x) { return x != 0 || y != 0 ? std::atan2(y, x) : kNoResult; },
                 [](FireContext& c, double result) {
                   if (c.num(0) != 0 || c.num(1) != 0) return overflow(c, result);
                   domain(c, "atan2(0, 0) is undefined");
                 });
}

BlockInfo wrap_angle_info() {
  return unary("math.wrap_angle", "An angle brought into (-pi, pi] by adding whole turns",
               "angle (rad)", "the same direction, in (-pi, pi]",
               [](double x, double) { return geo::wrap_angle(x); });
}

BlockInfo degrees_info() {
  return unary("math.degrees", "Radians to degrees: out = x * 180 / pi", "angle (rad)",
               "angle (deg)", [](double x, double) { return x * (180.0 / std::numbers::pi); });
}

BlockInfo radians_info() {
  return unary("math.radians", "Degrees to radians: out = x * pi / 180", "angle (deg)",
               "angle (rad)", [](double x, double) { return x * (std::numbers::pi / 180.0); });
}

// Vectors and poses -------------------------------------------------------------------------

// A vec2 result is emitted only if both components are finite.
void emit_vec(FireContext& c, int output, geo::Vec2 v) {
  if (!blocks::all_finite({v.x, v.z})) return blocks::fault_result(c, kOverflow);
  c.emit(output, value_of(v));
}

BlockInfo vec_add_info() {
  return BlockInfo("math.vec_add", "Sum of two vectors: out = a + b")
      .category("math")
      .input("a", Type::vec2(), "first vector")
      .input("b", Type::vec2(), "second vector")
      .output("out", Type::vec2(), "a + b")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_vec(c, 0, vec2_of(c.in(0)) + vec2_of(c.in(1)));
      });
}

BlockInfo vec_sub_info() {
  return BlockInfo("math.vec_sub", "Difference of two vectors: out = a - b (from b to a)")
      .category("math")
      .input("a", Type::vec2(), "vector")
      .input("b", Type::vec2(), "vector subtracted")
      .output("out", Type::vec2(), "a - b")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_vec(c, 0, vec2_of(c.in(0)) - vec2_of(c.in(1)));
      });
}

BlockInfo vec_scale_info() {
  return BlockInfo("math.vec_scale", "A vector times a number: out = k * v")
      .category("math")
      .input("v", Type::vec2(), "vector")
      .input("k", Type::number(), "factor")
      .output("out", Type::vec2(), "k * v")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_vec(c, 0, c.num(1) * vec2_of(c.in(0)));
      });
}

BlockInfo vec_rotate_info() {
  return BlockInfo("math.vec_rotate",
                   "Rotates a vector in the heading sense: a vector at heading h ends at heading "
                   "h + angle (positive turns from +Z towards +X)")
      .category("math")
      .input("v", Type::vec2(), "vector")
      .input("angle", Type::number(), "rotation (rad)")
      .output("out", Type::vec2(), "the rotated vector, same length")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_vec(c, 0, geo::rotate(vec2_of(c.in(0)), c.num(1)));
      });
}

BlockInfo vec_norm_info() {
  return BlockInfo("math.vec_norm", "Length of a vector: out = sqrt(x^2 + z^2)")
      .category("math")
      .input("v", Type::vec2(), "vector")
      .output("out", Type::number(), "its length")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_number(c, geo::norm(vec2_of(c.in(0))));
      });
}

BlockInfo vec_dot_info() {
  return BlockInfo("math.vec_dot", "Dot product: out = a.x * b.x + a.z * b.z")
      .category("math")
      .input("a", Type::vec2(), "vector")
      .input("b", Type::vec2(), "vector")
      .output("out", Type::number(), "a . b")
      .on_fire([](FireContext& c) {
        if (ready(c)) emit_number(c, geo::dot(vec2_of(c.in(0)), vec2_of(c.in(1))));
      });
}

BlockInfo heading_to_info() {
  return BlockInfo("math.heading_to",
                   "Heading from point a towards point b, from +Z towards +X: "
                   "atan2(b.x - a.x, b.z - a.z) in (-pi, pi]. Equal points have no heading "
                   "and raise math.domain")
      .category("math")
      .input("from", Type::vec2(), "start point")
      .input("to", Type::vec2(), "end point")
      .output("heading", Type::number(), "heading (rad)")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        geo::Vec2 d = vec2_of(c.in(1)) - vec2_of(c.in(0));
        if (d.x == 0 && d.z == 0) return domain(c, "the points coincide: no heading");
        emit_number(c, geo::heading_of(d));
      });
}

BlockInfo make_vec2_info() {
  return BlockInfo("math.make_vec2", "Builds a vector from its components")
      .category("math")
      .input("x", Type::number(), "x component")
      .input("z", Type::number(), "z component")
      .output("out", Type::vec2(), "{x, z}")
      .on_fire([](FireContext& c) {
        if (ready(c)) c.emit(0, Value::vec2(c.num(0), c.num(1)));
      });
}

BlockInfo split_vec2_info() {
  return BlockInfo("math.split_vec2", "The components of a vector")
      .category("math")
      .input("v", Type::vec2(), "vector")
      .output("x", Type::number(), "x component")
      .output("z", Type::number(), "z component")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        c.emit(0, Value(c.in(0).field(0).as_number()));
        c.emit(1, Value(c.in(0).field(1).as_number()));
      });
}

BlockInfo make_pose_info() {
  return BlockInfo("math.make_pose", "Builds a pose from a position and a heading")
      .category("math")
      .input("position", Type::vec2(), "position {x, z} (m)")
      .input("heading", Type::number(), "heading (rad, from +Z towards +X)")
      .output("out", Type::pose(), "{x, z, heading}")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        geo::Vec2 p = vec2_of(c.in(0));
        c.emit(0, Value::pose(p.x, p.z, c.num(1)));
      });
}

BlockInfo split_pose_info() {
  return BlockInfo("math.split_pose", "The position and the heading of a pose")
      .category("math")
      .input("pose", Type::pose(), "pose")
      .output("position", Type::vec2(), "position {x, z} (m)")
      .output("heading", Type::number(), "heading (rad)")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const Value& p = c.in(0);
        c.emit(0, Value::vec2(p.field(0).as_number(), p.field(1).as_number()));
        c.emit(1, Value(p.field(2).as_number()));
      });
}

BlockInfo pose_position_info() {
  return BlockInfo("math.pose_position", "The position of a pose, dropping its heading")
      .category("math")
      .input("pose", Type::pose(), "pose")
      .output("position", Type::vec2(), "position {x, z} (m)")
      .on_fire([](FireContext& c) {
        if (!ready(c)) return;
        const Value& p = c.in(0);
        c.emit(0, Value::vec2(p.field(0).as_number(), p.field(1).as_number()));
      });
}

}  // namespace

void register_math_blocks(BlockRegistry& r) {
  r.add(add_info());
  r.add(sub_info());
  r.add(mul_info());
  r.add(div_info());
  r.add(neg_info());
  r.add(abs_info());
  r.add(sign_info());
  r.add(min_info());
  r.add(max_info());
  r.add(clamp_info());
  r.add(sqrt_info());
  r.add(pow_info());
  r.add(hypot_info());
  r.add(sin_info());
  r.add(cos_info());
  r.add(tan_info());
  r.add(asin_info());
  r.add(acos_info());
  r.add(atan_info());
  r.add(atan2_info());
  r.add(wrap_angle_info());
  r.add(degrees_info());
  r.add(radians_info());
  r.add(vec_add_info());
  r.add(vec_sub_info());
  r.add(vec_scale_info());
  r.add(vec_rotate_info());
  r.add(vec_norm_info());
  r.add(vec_dot_info());
  r.add(heading_to_info());
  r.add(make_vec2_info());
  r.add(split_vec2_info());
  r.add(make_pose_info());
  r.add(split_pose_info());
  r.add(pose_position_info());
}

}  // namespace formica
