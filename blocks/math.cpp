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
#include "blocks/library.h"
#include "engine/core/geometry.h"

namespace formica {
namespace {

using blocks::emit_finite;
using blocks::inputs_finite;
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
void emit_number(FireContext& c, Out<double> out, double v) {
  emit_finite(c, out, v, kOverflow);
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
// fuses with its neighbours in a wave; their explain functions read the shape's handles.
struct Unary {
  static constexpr In<double> x{0};
  static constexpr Out<double> out{0};
  static BlockInfo info(std::string type, std::string doc, std::string x_doc, std::string out_doc,
                        NumberKernel kernel, ExplainFn explain = overflow) {
    return BlockInfo(std::move(type), std::move(doc))
        .category("math")
        .input(x, "x", Type::number(), std::move(x_doc))
        .output(out, "out", Type::number(), std::move(out_doc))
        .on_number(kernel, explain);
  }
};

struct Binary {
  static constexpr In<double> a{0};
  static constexpr In<double> b{1};
  static constexpr Out<double> out{0};
  static BlockInfo info(std::string type, std::string doc, std::string a_doc, std::string b_doc,
                        std::string out_doc, NumberKernel kernel, ExplainFn explain = overflow) {
    return BlockInfo(std::move(type), std::move(doc))
        .category("math")
        .input(a, "a", Type::number(), std::move(a_doc))
        .input(b, "b", Type::number(), std::move(b_doc))
        .output(out, "out", Type::number(), std::move(out_doc))
        .on_number(kernel, explain);
  }
};

// Arithmetic ----------------------------------------------------------------------------

BlockInfo add_info() {
  return Binary::info("math.add", "Sum of two numbers: out = a + b", "first addend",
                      "second addend", "a + b", [](double a, double b) { return a + b; });
}

BlockInfo sub_info() {
  return Binary::info("math.sub", "Difference: out = a - b", "minuend", "subtrahend", "a - b",
                      [](double a, double b) { return a - b; });
}

BlockInfo mul_info() {
  return Binary::info("math.mul", "Product: out = a * b", "first factor", "second factor", "a * b",
                      [](double a, double b) { return a * b; });
}

BlockInfo div_info() {
  return Binary::info(
      "math.div", "Quotient: out = a / b; b = 0 raises math.div_zero", "dividend",
      "divisor, not zero", "a / b", [](double a, double b) { return b != 0.0 ? a / b : kNoResult; },
      [](FireContext& c, double result) {
        if (c[Binary::b] != 0.0) return overflow(c, result);
        c.fault(kDivZero, "division of " + str(c[Binary::a]) + " by zero");
      });
}

BlockInfo neg_info() {
  return Unary::info("math.neg", "Negation: out = -x", "number", "-x",
                     [](double x, double) { return -x; });
}

BlockInfo abs_info() {
  return Unary::info("math.abs", "Absolute value: out = |x|", "number", "|x|",
                     [](double x, double) { return std::abs(x); });
}

BlockInfo sign_info() {
  return Unary::info("math.sign", "Sign: out = -1, 0 or 1 as x is negative, zero or positive",
                     "number", "-1, 0 or 1",
                     [](double x, double) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); });
}

BlockInfo min_info() {
  return Binary::info("math.min", "Smaller of two numbers: out = min(a, b)", "number", "number",
                      "min(a, b)", [](double a, double b) { return std::min(a, b); });
}

BlockInfo max_info() {
  return Binary::info("math.max", "Larger of two numbers: out = max(a, b)", "number", "number",
                      "max(a, b)", [](double a, double b) { return std::max(a, b); });
}

struct Clamp {
  static constexpr In<double> x{0};
  static constexpr Out<double> out{0};
  static constexpr Param<double> lo{0};
  static constexpr Param<double> hi{1};
  struct Range {
    double lo;
    double hi;
  };
  static BlockInfo info() {
    return BlockInfo("math.clamp", "Limits a number to [lo, hi]: out = min(max(x, lo), hi)")
        .category("math")
        .input(x, "x", Type::number(), "number to limit")
        .output(out, "out", Type::number(), "x limited to [lo, hi]")
        .param(lo, "lo", Type::number(), -1.0, "", "lower limit")
        .param(hi, "hi", Type::number(), 1.0, "", "upper limit, at least lo")
        .config<Range>()
        .on_setup([](SetupContext& s) {
          if (s[hi] < s[lo]) {
            return blocks::param_error(
                s, hi, "E032",
                "parameter 'hi' (" + str(s[hi]) + ") is below 'lo' (" + str(s[lo]) + ")",
                "make hi >= lo");
          }
          s.set_config(Range{s[lo], s[hi]});
          return true;
        })
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          const auto& r = c.config<Range>();
          emit_number(c, out, std::clamp(c[x], r.lo, r.hi));
        });
  }
};

// Functions -------------------------------------------------------------------------------

BlockInfo sqrt_info() {
  return Unary::info(
      "math.sqrt", "Square root: out = sqrt(x); x < 0 raises math.domain", "number, not negative",
      "sqrt(x)", [](double x, double) { return x >= 0 ? std::sqrt(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c[Unary::x];
        if (x >= 0) return overflow(c, result);
        domain(c, "square root of a negative number (" + str(x) + ")");
      });
}

// A negative base needs an integer exponent; zero has no negative powers.
bool pow_defined(double a, double b) {
  return !(a < 0 && b != std::trunc(b)) && !(a == 0 && b < 0);
}

BlockInfo pow_info() {
  return Binary::info(
      "math.pow",
      "Power: out = a^b. A negative base needs an integer exponent (math.domain); zero to a "
      "negative power raises math.div_zero",
      "base", "exponent", "a^b",
      [](double a, double b) { return pow_defined(a, b) ? std::pow(a, b) : kNoResult; },
      [](FireContext& c, double result) {
        double a = c[Binary::a];
        double b = c[Binary::b];
        if (pow_defined(a, b)) return overflow(c, result);
        if (a < 0)
          return domain(c, "negative base " + str(a) + " to the non-integer power " + str(b));
        c.fault(kDivZero, "zero to the negative power " + str(b));
      });
}

BlockInfo hypot_info() {
  return Binary::info("math.hypot",
                      "Length of the hypotenuse: out = sqrt(a^2 + b^2), without overflow",
                      "first leg", "second leg", "sqrt(a^2 + b^2)",
                      [](double a, double b) { return std::hypot(a, b); });
}

BlockInfo sin_info() {
  return Unary::info("math.sin", "Sine: out = sin(x)", "angle (rad)", "sin(x)",
                     [](double x, double) { return std::sin(x); });
}

BlockInfo cos_info() {
  return Unary::info("math.cos", "Cosine: out = cos(x)", "angle (rad)", "cos(x)",
                     [](double x, double) { return std::cos(x); });
}

BlockInfo tan_info() {
  return Unary::info("math.tan", "Tangent: out = tan(x)", "angle (rad)", "tan(x)",
                     [](double x, double) { return std::tan(x); });
}

BlockInfo asin_info() {
  return Unary::info(
      "math.asin", "Arc sine: out = asin(x) in [-pi/2, pi/2]; |x| > 1 raises math.domain",
      "number in [-1, 1]", "angle (rad)",
      [](double x, double) { return std::abs(x) <= 1 ? std::asin(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c[Unary::x];
        if (std::abs(x) <= 1) return overflow(c, result);
        domain(c, "asin of " + str(x) + ", outside [-1, 1]");
      });
}

BlockInfo acos_info() {
  return Unary::info(
      "math.acos", "Arc cosine: out = acos(x) in [0, pi]; |x| > 1 raises math.domain",
      "number in [-1, 1]", "angle (rad)",
      [](double x, double) { return std::abs(x) <= 1 ? std::acos(x) : kNoResult; },
      [](FireContext& c, double result) {
        double x = c[Unary::x];
        if (std::abs(x) <= 1) return overflow(c, result);
        domain(c, "acos of " + str(x) + ", outside [-1, 1]");
      });
}

BlockInfo atan_info() {
  return Unary::info("math.atan", "Arc tangent: out = atan(x) in (-pi/2, pi/2)", "number",
                     "angle (rad)", [](double x, double) { return std::atan(x); });
}

struct Atan2 {
  static constexpr In<double> y{0};
  static constexpr In<double> x{1};
  static constexpr Out<double> out{0};
  static BlockInfo info() {
    return BlockInfo("math.atan2",
                     "Angle of the point (x, y) from the +x axis: out = atan2(y, x) in (-pi, pi]. "
                     "The origin has no angle and raises math.domain. For headings (from +Z "
                     "towards +X) use math.heading_to")
        .category("math")
        .input(y, "y", Type::number(), "ordinate")
        .input(x, "x", Type::number(), "abscissa")
        .output(out, "out", Type::number(), "angle (rad)")
        .on_number(
            [](double y, double x) { return x != 0 || y != 0 ? std::atan2(y, x) : kNoResult; },
            [](FireContext& c, double result) {
              if (c[y] != 0 || c[x] != 0) return overflow(c, result);
              domain(c, "atan2(0, 0) is undefined");
            });
  }
};

BlockInfo wrap_angle_info() {
  return Unary::info("math.wrap_angle", "An angle brought into (-pi, pi] by adding whole turns",
                     "angle (rad)", "the same direction, in (-pi, pi]",
                     [](double x, double) { return geo::wrap_angle(x); });
}

BlockInfo degrees_info() {
  return Unary::info("math.degrees", "Radians to degrees: out = x * 180 / pi", "angle (rad)",
                     "angle (deg)",
                     [](double x, double) { return x * (180.0 / std::numbers::pi); });
}

BlockInfo radians_info() {
  return Unary::info("math.radians", "Degrees to radians: out = x * pi / 180", "angle (deg)",
                     "angle (rad)",
                     [](double x, double) { return x * (std::numbers::pi / 180.0); });
}

// Vectors and poses -------------------------------------------------------------------------

// A vec2 result is emitted only if both components are finite.
void emit_vec(FireContext& c, Out<geo::Vec2> out, geo::Vec2 v) {
  if (!blocks::all_finite({v.x, v.z})) return blocks::fault_result(c, kOverflow);
  c.emit(out, v);
}

// The shape of the vector blocks with two vector inputs.
struct VecPair {
  static constexpr In<geo::Vec2> a{0};
  static constexpr In<geo::Vec2> b{1};
};

struct VecAdd : VecPair {
  static constexpr Out<geo::Vec2> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_add", "Sum of two vectors: out = a + b")
        .category("math")
        .input(a, "a", Type::vec2(), "first vector")
        .input(b, "b", Type::vec2(), "second vector")
        .output(out, "out", Type::vec2(), "a + b")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_vec(c, out, c[a] + c[b]);
        });
  }
};

struct VecSub : VecPair {
  static constexpr Out<geo::Vec2> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_sub", "Difference of two vectors: out = a - b (from b to a)")
        .category("math")
        .input(a, "a", Type::vec2(), "vector")
        .input(b, "b", Type::vec2(), "vector subtracted")
        .output(out, "out", Type::vec2(), "a - b")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_vec(c, out, c[a] - c[b]);
        });
  }
};

struct VecScale {
  static constexpr In<geo::Vec2> v{0};
  static constexpr In<double> k{1};
  static constexpr Out<geo::Vec2> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_scale", "A vector times a number: out = k * v")
        .category("math")
        .input(v, "v", Type::vec2(), "vector")
        .input(k, "k", Type::number(), "factor")
        .output(out, "out", Type::vec2(), "k * v")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_vec(c, out, c[k] * c[v]);
        });
  }
};

struct VecRotate {
  static constexpr In<geo::Vec2> v{0};
  static constexpr In<double> angle{1};
  static constexpr Out<geo::Vec2> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_rotate",
                     "Rotates a vector in the heading sense: a vector at heading h ends at heading "
                     "h + angle (positive turns from +Z towards +X)")
        .category("math")
        .input(v, "v", Type::vec2(), "vector")
        .input(angle, "angle", Type::number(), "rotation (rad)")
        .output(out, "out", Type::vec2(), "the rotated vector, same length")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_vec(c, out, geo::rotate(c[v], c[angle]));
        });
  }
};

struct VecNorm {
  static constexpr In<geo::Vec2> v{0};
  static constexpr Out<double> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_norm", "Length of a vector: out = sqrt(x^2 + z^2)")
        .category("math")
        .input(v, "v", Type::vec2(), "vector")
        .output(out, "out", Type::number(), "its length")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_number(c, out, geo::norm(c[v]));
        });
  }
};

struct VecDot : VecPair {
  static constexpr Out<double> out{0};
  static BlockInfo info() {
    return BlockInfo("math.vec_dot", "Dot product: out = a.x * b.x + a.z * b.z")
        .category("math")
        .input(a, "a", Type::vec2(), "vector")
        .input(b, "b", Type::vec2(), "vector")
        .output(out, "out", Type::number(), "a . b")
        .on_fire([](FireContext& c) {
          if (ready(c)) emit_number(c, out, geo::dot(c[a], c[b]));
        });
  }
};

struct HeadingTo {
  static constexpr In<geo::Vec2> from{0};
  static constexpr In<geo::Vec2> to{1};
  static constexpr Out<double> heading{0};
  static BlockInfo info() {
    return BlockInfo("math.heading_to",
                     "Heading from point a towards point b, from +Z towards +X: "
                     "atan2(b.x - a.x, b.z - a.z) in (-pi, pi]. Equal points have no heading "
                     "and raise math.domain")
        .category("math")
        .input(from, "from", Type::vec2(), "start point")
        .input(to, "to", Type::vec2(), "end point")
        .output(heading, "heading", Type::number(), "heading (rad)")
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geo::Vec2 d = c[to] - c[from];
          if (d.x == 0 && d.z == 0) return domain(c, "the points coincide: no heading");
          emit_number(c, heading, geo::heading_of(d));
        });
  }
};

struct MakeVec2 {
  static constexpr In<double> x{0};
  static constexpr In<double> z{1};
  static constexpr Out<geo::Vec2> out{0};
  static BlockInfo info() {
    return BlockInfo("math.make_vec2", "Builds a vector from its components")
        .category("math")
        .input(x, "x", Type::number(), "x component")
        .input(z, "z", Type::number(), "z component")
        .output(out, "out", Type::vec2(), "{x, z}")
        .on_fire([](FireContext& c) {
          if (ready(c)) c.emit(out, geo::Vec2{c[x], c[z]});
        });
  }
};

struct SplitVec2 {
  static constexpr In<geo::Vec2> v{0};
  static constexpr Out<double> x{0};
  static constexpr Out<double> z{1};
  static BlockInfo info() {
    return BlockInfo("math.split_vec2", "The components of a vector")
        .category("math")
        .input(v, "v", Type::vec2(), "vector")
        .output(x, "x", Type::number(), "x component")
        .output(z, "z", Type::number(), "z component")
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geo::Vec2 p = c[v];
          c.emit(x, p.x);
          c.emit(z, p.z);
        });
  }
};

struct MakePose {
  static constexpr In<geo::Vec2> position{0};
  static constexpr In<double> heading{1};
  static constexpr Out<geo::Pose> out{0};
  static BlockInfo info() {
    return BlockInfo("math.make_pose", "Builds a pose from a position and a heading")
        .category("math")
        .input(position, "position", Type::vec2(), "position {x, z} (m)")
        .input(heading, "heading", Type::number(), "heading (rad, from +Z towards +X)")
        .output(out, "out", Type::pose(), "{x, z, heading}")
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geo::Vec2 p = c[position];
          c.emit(out, geo::Pose{p.x, p.z, c[heading]});
        });
  }
};

struct SplitPose {
  static constexpr In<geo::Pose> pose{0};
  static constexpr Out<geo::Vec2> position{0};
  static constexpr Out<double> heading{1};
  static BlockInfo info() {
    return BlockInfo("math.split_pose", "The position and the heading of a pose")
        .category("math")
        .input(pose, "pose", Type::pose(), "pose")
        .output(position, "position", Type::vec2(), "position {x, z} (m)")
        .output(heading, "heading", Type::number(), "heading (rad)")
        .on_fire([](FireContext& c) {
          if (!ready(c)) return;
          geo::Pose p = c[pose];
          c.emit(position, p.position());
          c.emit(heading, p.heading);
        });
  }
};

struct PosePosition {
  static constexpr In<geo::Pose> pose{0};
  static constexpr Out<geo::Vec2> position{0};
  static BlockInfo info() {
    return BlockInfo("math.pose_position", "The position of a pose, dropping its heading")
        .category("math")
        .input(pose, "pose", Type::pose(), "pose")
        .output(position, "position", Type::vec2(), "position {x, z} (m)")
        .on_fire([](FireContext& c) {
          if (ready(c)) c.emit(position, c[pose].position());
        });
  }
};

// Random (MRDS Math Functions): uniform numbers from a generator of the block's own, seeded
// from the instance's seed and the block's path, so that a run repeats with its seed and two
// robots (or two blocks) draw different sequences.
struct RandomState {
  uint64_t state = 0;
};

// SplitMix64 (Steele, Lea and Flood 2014): one addition and a mix per draw, every seed good.
uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

uint64_t fnv1a(std::string_view text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

struct Random {
  static constexpr In<Value> trigger{0};
  static constexpr Out<double> out{0};
  static constexpr Param<double> min{0};
  static constexpr Param<double> max{1};

  static BlockInfo info() {
    return BlockInfo("math.random",
                     "Random: a number drawn uniformly from [min, max) each time `trigger` "
                     "arrives; the same seed gives the same numbers")
        .category("math")
        .input(trigger, "trigger", Type::any(), "draws a number")
        .output(out, "out", Type::number(), "uniform in [min, max)")
        .param(min, "min", Type::number(), Value(0.0), "", "smallest value")
        .param(max, "max", Type::number(), Value(1.0), "", "bound above; never drawn")
        .state<RandomState>()
        .on_setup([](SetupContext& s) {
          if (s[max] > s[min]) return true;
          return blocks::param_error(s, max, "E032", "parameter 'max' is not above 'min'",
                                     "numbers are drawn from [min, max)");
        })
        .on_start([](FireContext& c) {
          uint64_t seed = c.seed() ^ fnv1a(c.path());
          c.state<RandomState>().state = splitmix64(seed);
        })
        .on_fire([](FireContext& c) {
          const double u =
              static_cast<double>(splitmix64(c.state<RandomState>().state) >> 11) * 0x1.0p-53;
          const double lo = c[min];
          // lo + (hi - lo) * u can round up to hi itself when u is just below 1.
          c.emit(out, std::min(lo + (c[max] - lo) * u, std::nextafter(c[max], lo)));
        });
  }
};

}  // namespace

void register_math_blocks(BlockRegistry& r) {
  r.add(Random::info());
  r.add(add_info());
  r.add(sub_info());
  r.add(mul_info());
  r.add(div_info());
  r.add(neg_info());
  r.add(abs_info());
  r.add(sign_info());
  r.add(min_info());
  r.add(max_info());
  r.add(Clamp::info());
  r.add(sqrt_info());
  r.add(pow_info());
  r.add(hypot_info());
  r.add(sin_info());
  r.add(cos_info());
  r.add(tan_info());
  r.add(asin_info());
  r.add(acos_info());
  r.add(atan_info());
  r.add(Atan2::info());
  r.add(wrap_angle_info());
  r.add(degrees_info());
  r.add(radians_info());
  r.add(VecAdd::info());
  r.add(VecSub::info());
  r.add(VecScale::info());
  r.add(VecRotate::info());
  r.add(VecNorm::info());
  r.add(VecDot::info());
  r.add(HeadingTo::info());
  r.add(MakeVec2::info());
  r.add(SplitVec2::info());
  r.add(MakePose::info());
  r.add(SplitPose::info());
  r.add(PosePosition::info());
}

}  // namespace formica
