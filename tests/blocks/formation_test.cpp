// The formation family: the paper's equations 6-10, the arc controller, the formations, the
// square-to-line switch, the obstacle detector and the footprint. Expected values are
// worked out by hand or with an independent formula, as each comment says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "block_test_util.h"
#include "blocks/formation_math.h"

namespace formica {
namespace {

using namespace formica::testing;
constexpr double kPi = std::numbers::pi;
constexpr double kEps = 1e-12;
const double kRoot2 = std::sqrt(2.0);

Outputs target(double mx, double mz, double alpha, double L, double theta,
               const char* variant = "eq6") {
  return once("formation.follower_target", {{"master", pose(mx, mz, alpha)}},
              {{"L", L}, {"theta", theta}, {"variant", variant}});
}

// Eq. 6 and 7 -----------------------------------------------------------------------------------

TEST(FormationFollowerTarget, Equation6WithoutRotation) {
  // alpha = 0 is the paper's eq. 6 literally: X = Xm + L sin theta, Z = Zm + L cos theta.
  Outputs behind = target(2, 3, 0, 1.5, kPi);  // sin pi = 0, cos pi = -1
  EXPECT_NEAR(x_of(behind, "target"), 2.0, kEps);
  EXPECT_NEAR(z_of(behind, "target"), 1.5, kEps);
  Outputs left = target(0, 0, 0, 1, kPi / 2);  // +X is the left of a robot facing +Z
  EXPECT_NEAR(x_of(left, "target"), 1.0, kEps);
  EXPECT_NEAR(z_of(left, "target"), 0.0, kEps);
  Outputs ahead = target(0, 0, 0, 2, 0);
  EXPECT_NEAR(z_of(ahead, "target"), 2.0, kEps);
}

TEST(FormationFollowerTarget, HeadingCompensation) {
  // The master faces +X (alpha = pi/2): "behind it" is -X. Independently: the alpha = 0
  // offset (0, -1) rotated by alpha with the rotation matrix of the heading convention.
  double alpha = kPi / 2;
  double ox = 0, oz = -1;
  double rx = ox * std::cos(alpha) + oz * std::sin(alpha);
  double rz = oz * std::cos(alpha) - ox * std::sin(alpha);
  Outputs out = target(5, 5, alpha, 1, kPi);
  EXPECT_NEAR(x_of(out, "target"), 5 + rx, kEps);
  EXPECT_NEAR(z_of(out, "target"), 5 + rz, kEps);
  EXPECT_NEAR(x_of(out, "target"), 4.0, kEps);
}

TEST(FormationFollowerTarget, AnglesAcrossPlusMinusPi) {
  // theta + alpha = 5 pi/4, the same direction as -3 pi/4: (-sqrt2/2, -sqrt2/2) by hand.
  Outputs a = target(0, 0, 3 * kPi / 4, 1, kPi / 2);
  EXPECT_NEAR(x_of(a, "target"), -kRoot2 / 2, kEps);
  EXPECT_NEAR(z_of(a, "target"), -kRoot2 / 2, kEps);
  // Whole turns do not matter.
  Outputs b = target(0, 0, 0, 1, 3 * kPi / 4);
  Outputs c = target(0, 0, 0, 1, 3 * kPi / 4 - 2 * kPi);
  EXPECT_NEAR(x_of(b, "target"), x_of(c, "target"), kEps);
  EXPECT_NEAR(z_of(b, "target"), z_of(c, "target"), kEps);
  // Just either side of pi: mirror images about the Z axis, both behind.
  double e = 1e-3;
  Outputs d = target(0, 0, 0, 1, kPi - e);
  Outputs f = target(0, 0, 0, 1, -kPi + e);
  EXPECT_NEAR(x_of(d, "target"), std::sin(e), kEps);
  EXPECT_NEAR(x_of(f, "target"), -std::sin(e), kEps);
  EXPECT_NEAR(z_of(d, "target"), -std::cos(e), kEps);
  EXPECT_NEAR(z_of(f, "target"), -std::cos(e), kEps);
}

TEST(FormationFollowerTarget, ZeroDistanceIsTheMastersPosition) {
  Outputs out = target(1.25, -3, 0.4, 0, 1.0);
  EXPECT_EQ(x_of(out, "target"), 1.25);
  EXPECT_EQ(z_of(out, "target"), -3.0);
}

TEST(FormationFollowerTarget, Equation7) {
  // The paper's eq. 7 at alpha = 0: X = Xm - L cos theta, Z = Zm + L sin theta.
  Outputs a = target(0, 0, 0, 2, 0, "eq7");
  EXPECT_NEAR(x_of(a, "target"), -2.0, kEps);
  EXPECT_NEAR(z_of(a, "target"), 0.0, kEps);
  Outputs b = target(1, 1, 0, 2, kPi / 2, "eq7");
  EXPECT_NEAR(x_of(b, "target"), 1.0, kEps);
  EXPECT_NEAR(z_of(b, "target"), 3.0, kEps);
  // Eq. 7 is eq. 6 a quarter turn earlier, with any alpha.
  for (double alpha : {0.0, 0.8, -2.5, kPi}) {
    for (double theta : {0.0, 1.0, kPi, -3.0}) {
      Outputs p = target(0.5, -1, alpha, 1.7, theta, "eq7");
      Outputs q = target(0.5, -1, alpha, 1.7, theta - kPi / 2, "eq6");
      EXPECT_NEAR(x_of(p, "target"), x_of(q, "target"), 1e-12);
      EXPECT_NEAR(z_of(p, "target"), z_of(q, "target"), 1e-12);
    }
  }
}

TEST(FormationFollowerTarget, BadParametersAreLoadErrors) {
  EXPECT_TRUE(rejects_param("formation.follower_target", {{"L", -1.0}}, "E032", "L"));
  EXPECT_TRUE(rejects_param("formation.follower_target", {{"variant", "eq8"}}, "E032", "variant"));
}

// Eq. 8 and 9 ---------------------------------------------------------------------------------

TEST(FormationDistance, Equation8) {
  // 3-4-5 triangles by hand.
  EXPECT_EQ(num(once("formation.distance", {{"self", v2(0, 0)}, {"master", v2(3, 4)}}), "distance"),
            5.0);
  EXPECT_EQ(
      num(once("formation.distance", {{"self", v2(-1, 2)}, {"master", v2(2, -2)}}), "distance"),
      5.0);
  EXPECT_EQ(num(once("formation.distance", {{"self", v2(1, 1)}, {"master", v2(1, 1)}}), "distance"),
            0.0);
}

double bearing(Value self, Value master) {
  return num(once("formation.bearing", {{"self", self}, {"master", master}}), "bearing");
}

TEST(FormationBearing, Equation9UnderTheHeadingConvention) {
  // The four axes by hand.
  EXPECT_NEAR(bearing(v2(0, 0), v2(0, 5)), 0.0, kEps);
  EXPECT_NEAR(bearing(v2(0, 0), v2(5, 0)), kPi / 2, kEps);
  EXPECT_NEAR(bearing(v2(0, 0), v2(0, -5)), kPi, kEps);
  EXPECT_NEAR(bearing(v2(0, 0), v2(-5, 0)), -kPi / 2, kEps);
  EXPECT_NEAR(bearing(v2(1, 1), v2(0, 0)), -3 * kPi / 4, kEps);
  // Against the paper's form: atan((Zm - Zs)/(Xm - Xs)) = pi/3 from +X for the master at
  // (1, sqrt 3); from +Z that is pi/2 - pi/3.
  double paper = std::atan((std::sqrt(3.0) - 0) / (1 - 0));
  EXPECT_NEAR(bearing(v2(0, 0), v2(1, std::sqrt(3.0))), kPi / 2 - paper, kEps);
}

TEST(FormationBearing, AcrossPlusMinusPi) {
  // Just either side of straight behind (-Z): +pi - small and -pi + small.
  double b1 = bearing(v2(0, 0), v2(1e-3, -1));
  double b2 = bearing(v2(0, 0), v2(-1e-3, -1));
  EXPECT_NEAR(b1, kPi - std::atan(1e-3), kEps);
  EXPECT_NEAR(b2, -kPi + std::atan(1e-3), kEps);
}

TEST(FormationBearing, CoincidentRobotsHoldTheLastBearing) {
  BlockHarness h(standard_library(), "formation.bearing");
  // Nothing to hold yet: no bearing, defined = false.
  Outputs first = h.fire({{"self", v2(2, 2)}, {"master", v2(2, 2)}});
  EXPECT_EQ(first.count("bearing"), 0u);
  EXPECT_FALSE(flag(first, "defined"));
  Outputs ok = h.fire({{"self", v2(0, 0)}, {"master", v2(1, 0)}});
  EXPECT_NEAR(num(ok, "bearing"), kPi / 2, kEps);
  EXPECT_TRUE(flag(ok, "defined"));
  // Coincident again: the last bearing is held.
  Outputs held = h.fire({{"self", v2(3, 3)}, {"master", v2(3, 3)}});
  EXPECT_NEAR(num(held, "bearing"), kPi / 2, kEps);
  EXPECT_FALSE(flag(held, "defined"));
  EXPECT_TRUE(h.faults().empty());
}

// Eq. 10 ----------------------------------------------------------------------------------------

TEST(FormationCircleRadius, Equation10) {
  // A quarter of the unit circle: the chord is sqrt 2 and the central angle pi/2, R = 1.
  Outputs q = once("formation.circle_radius", {{"chord", kRoot2}, {"angle", kPi / 2}});
  EXPECT_NEAR(num(q, "radius"), 1.0, kEps);
  EXPECT_NEAR(num(q, "curvature"), 1.0, kEps);
  EXPECT_FALSE(flag(q, "straight"));
  // Turning right: negative.
  EXPECT_NEAR(
      num(once("formation.circle_radius", {{"chord", kRoot2}, {"angle", -kPi / 2}}), "radius"),
      -1.0, kEps);
  // A half circle of diameter 4: R = 2.
  EXPECT_NEAR(num(once("formation.circle_radius", {{"chord", 4.0}, {"angle", kPi}}), "radius"), 2.0,
              kEps);
  // Checked against the chord formula c = 2 R sin(theta/2) for an arbitrary arc.
  Outputs g = once("formation.circle_radius", {{"chord", 1.3}, {"angle", 0.9}});
  EXPECT_NEAR(2 * num(g, "radius") * std::sin(0.45), 1.3, kEps);
}

TEST(FormationCircleRadius, NoHeadingChangeIsStraight) {
  for (double angle : {0.0, 2 * kPi, 1e-9}) {
    Outputs s = once("formation.circle_radius", {{"chord", 2.0}, {"angle", angle}});
    EXPECT_TRUE(flag(s, "straight")) << angle;
    EXPECT_EQ(s.count("radius"), 0u) << angle;
    EXPECT_NEAR(num(s, "curvature"), 0.0, 1e-9) << angle;
  }
}

TEST(FormationCircleRadius, ZeroOrNegativeChordFaults) {
  BlockHarness h(standard_library(), "formation.circle_radius");
  EXPECT_EQ(data_outputs(h.fire({{"chord", 0.0}, {"angle", 1.0}})), 0u);
  EXPECT_EQ(last_fault(h), "formation.coincident");
  EXPECT_EQ(data_outputs(h.fire({{"chord", -1.0}, {"angle", 1.0}})), 0u);
  EXPECT_EQ(last_fault(h), "formation.domain");
}

// Go to a point -------------------------------------------------------------------------------

Outputs go(Value self, Value to, nlohmann::ordered_json params = nlohmann::ordered_json::object()) {
  return once("formation.go_to_point", {{"self", self}, {"target", to}}, std::move(params));
}

TEST(FormationGoToPoint, StraightAhead) {
  Outputs out = go(pose(0, 0, 0), v2(0, 2));
  EXPECT_EQ(num(out, "speed"), 1.0);  // gain 1 * 2 m, capped at 1 m/s
  EXPECT_EQ(num(out, "omega"), 0.0);
  EXPECT_EQ(num(out, "curvature"), 0.0);
  EXPECT_EQ(num(out, "distance"), 2.0);
  EXPECT_FALSE(flag(out, "arrived"));
  // The same with the robot facing +X (heading pi/2) and the target on +X.
  Outputs rotated = go(pose(1, 1, kPi / 2), v2(3, 1));
  EXPECT_NEAR(num(rotated, "bearing_error"), 0.0, kEps);
  EXPECT_NEAR(num(rotated, "curvature"), 0.0, kEps);
}

TEST(FormationGoToPoint, ArcThroughTheTarget) {
  // Target (1, 1) from the origin facing +Z: the circle tangent to the Z axis at the origin
  // through (1, 1) has its centre at (1, 0) and radius 1 (by hand: both points are 1 away).
  Outputs out = go(pose(0, 0, 0), v2(1, 1));
  EXPECT_NEAR(num(out, "bearing_error"), kPi / 4, kEps);
  EXPECT_NEAR(num(out, "curvature"), 1.0, kEps);
  EXPECT_NEAR(num(out, "speed"), 1.0, kEps);
  EXPECT_NEAR(num(out, "omega"), 1.0, kEps);
  // Due left (beta = pi/2, not beyond turn_angle): a half circle of radius 1 about (1, 0).
  Outputs side = go(pose(0, 0, 0), v2(2, 0));
  EXPECT_NEAR(num(side, "curvature"), 1.0, kEps);
}

TEST(FormationGoToPoint, RotationLimitSlowsDownOnTheSameArc) {
  // gain 10: speed would be 10 * 0.2 sqrt2 capped to 1; the arc's curvature is 2 sin(pi/4)
  // / (0.2 sqrt 2) = 5, so omega 5 > 2 and the speed drops to 2/5 keeping the arc.
  Outputs out = go(pose(0, 0, 0), v2(0.2, 0.2), {{"gain", 10.0}});
  EXPECT_NEAR(num(out, "curvature"), 5.0, 1e-9);
  EXPECT_NEAR(num(out, "speed"), 0.4, 1e-9);
  EXPECT_NEAR(num(out, "omega"), 2.0, 1e-9);
}

TEST(FormationGoToPoint, FollowingTheArcDoesNotSpiral) {
  // Integrate the unicycle under the controller's own commands; it must stay on the circle
  // computed here independently (centre on the left normal, through both points) and arrive.
  formation::GoToParams p;
  p.tolerance = 0.01;
  geometry::Vec2 pos{0, 0};
  double heading = 0.3;
  geometry::Vec2 goal{2.0, 1.5};
  // Centre c = pos + r n, n the left normal (cos h, -sin h); |goal - c| = |r|.
  geometry::Vec2 n{std::cos(heading), -std::sin(heading)};
  geometry::Vec2 d = goal - pos;
  double r = geometry::dot(d, d) / (2 * geometry::dot(d, n));
  geometry::Vec2 centre = pos + r * n;
  const double dt = 1e-4;
  double worst = 0;
  bool arrived = false;
  for (int i = 0; i < 200000 && !arrived; ++i) {
    auto cmd = formation::go_to_point(pos, heading, goal, p);
    arrived = cmd.arrived;
    // Exact arc step for constant speed and rate.
    double h2 = heading + cmd.omega * dt;
    if (std::abs(cmd.omega) > 1e-12) {
      pos.x += cmd.speed / cmd.omega * (std::cos(heading) - std::cos(h2));
      pos.z += cmd.speed / cmd.omega * (std::sin(h2) - std::sin(heading));
    } else {
      pos = pos + cmd.speed * dt * geometry::direction(heading);
    }
    heading = h2;
    worst = std::max(worst, std::abs(geometry::norm(pos - centre) - std::abs(r)));
  }
  EXPECT_TRUE(arrived);
  EXPECT_LT(geometry::norm(goal - pos), 0.011);
  EXPECT_LT(worst, 1e-6);
}

TEST(FormationGoToPoint, TargetBehind) {
  // By default the robot turns in place towards it (beta = pi counts as left).
  Outputs turn = go(pose(0, 0, 0), v2(0, -2));
  EXPECT_EQ(num(turn, "speed"), 0.0);
  EXPECT_EQ(num(turn, "omega"), 2.0);
  Outputs turn_right = go(pose(0, 0, 0), v2(-1, -2));
  EXPECT_EQ(num(turn_right, "omega"), -2.0);
  // With reverse it backs straight onto it.
  Outputs back = go(pose(0, 0, 0), v2(0, -2), {{"reverse", true}});
  EXPECT_EQ(num(back, "speed"), -1.0);
  EXPECT_NEAR(num(back, "omega"), 0.0, 1e-12);
}

TEST(FormationGoToPoint, HeadingErrorAcrossPlusMinusPi) {
  // Facing pi - 0.1, the target lies at heading -pi + 0.1: only 0.2 rad to the left.
  double h = kPi - 0.1;
  double b = -kPi + 0.1;
  Outputs out = go(pose(0, 0, h), v2(std::sin(b), std::cos(b)));
  EXPECT_NEAR(num(out, "bearing_error"), 0.2, 1e-9);
  EXPECT_GT(num(out, "speed"), 0.0);
}

TEST(FormationGoToPoint, ArrivedStops) {
  Outputs out = go(pose(1, 1, 0.5), v2(1.03, 1.0));
  EXPECT_TRUE(flag(out, "arrived"));
  EXPECT_EQ(num(out, "speed"), 0.0);
  EXPECT_EQ(num(out, "omega"), 0.0);
  // Exactly at the target (distance 0): arrived, no undefined bearing.
  Outputs at = go(pose(1, 1, 0.5), v2(1, 1));
  EXPECT_TRUE(flag(at, "arrived"));
  EXPECT_EQ(num(at, "bearing_error"), 0.0);
  EXPECT_TRUE(rejects_param("formation.go_to_point", {{"max_speed", 0}}, "E032", "max_speed"));
  EXPECT_TRUE(rejects_param("formation.go_to_point", {{"tolerance", -0.1}}, "E032", "tolerance"));
}

// Formations --------------------------------------------------------------------------------------

struct Relation {
  int64_t master;
  double L, theta;
};

Relation relation(const Value& formation, int slot) {
  Outputs out = once("formation.formation_table", {{"formation", formation}}, {{"slot", slot}});
  return {out.at("master").as_int(), num(out, "L"), num(out, "theta")};
}

TEST(FormationTable, SquareAsInThePaper) {
  // The leader (0) at the front right; 1 on its left follows the robot on its right (0);
  // 2 behind the leader follows the robot ahead (0); 3 follows the robot on its right (2).
  Relation r0 = relation("square", 0);
  EXPECT_EQ(r0.master, -1);
  Relation r1 = relation("square", 1);
  EXPECT_EQ(r1.master, 0);
  EXPECT_NEAR(r1.theta, kPi / 2, kEps);
  EXPECT_EQ(r1.L, 1.0);
  Relation r2 = relation("square", 2);
  EXPECT_EQ(r2.master, 0);
  EXPECT_NEAR(r2.theta, kPi, kEps);
  Relation r3 = relation("square", 3);
  EXPECT_EQ(r3.master, 2);
  EXPECT_NEAR(r3.theta, kPi / 2, kEps);
}

TEST(FormationTable, SquareIsASquareWhenChainedThroughEquation6) {
  // Positions from eq. 6 written here, leader at the origin facing +Z: a unit square with
  // the leader at the front (largest z) right (smallest x; +X is the left).
  double x[4] = {0, 0, 0, 0};
  double z[4] = {0, 0, 0, 0};
  for (int k = 1; k < 4; ++k) {
    Relation r = relation(Value(0), k);
    x[k] = x[r.master] + r.L * std::sin(r.theta);
    z[k] = z[r.master] + r.L * std::cos(r.theta);
  }
  const double want_x[4] = {0, 1, 0, 1};
  const double want_z[4] = {0, 0, -1, -1};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(x[k], want_x[k], kEps) << k;
    EXPECT_NEAR(z[k], want_z[k], kEps) << k;
  }
}

TEST(FormationTable, LineAndOpening) {
  for (int k = 1; k < 4; ++k) {
    Relation r = relation("line", k);
    EXPECT_EQ(r.master, k - 1);
    EXPECT_NEAR(r.theta, kPi, kEps);
  }
  // In the opening step the robot behind the leader is spacing + gap = 2 m back.
  EXPECT_EQ(relation("opening", 2).L, 2.0);
  EXPECT_EQ(relation(Value(2), 1).L, 1.0);
  EXPECT_EQ(relation(Value(1), 2).master, 1);  // index 1 is the line
}

TEST(FormationTable, SlotInputAndUnknownFormations) {
  BlockHarness h(standard_library(), "formation.formation_table", {{"slot", 3}});
  // The slot arrives on its own first: nothing to say without a formation.
  EXPECT_EQ(data_outputs(h.fire({{"slot", Value(1)}})), 0u);
  Outputs out = h.fire({{"formation", "line"}});
  EXPECT_EQ(out.at("master").as_int(), 0);  // the input's slot 1, not the parameter's 3
  EXPECT_FALSE(flag(out, "leader"));
  EXPECT_TRUE(flag(h.fire({{"slot", Value(0)}}), "leader"));
  EXPECT_EQ(data_outputs(h.fire({{"formation", "triangle"}})), 0u);
  EXPECT_EQ(last_fault(h), "formation.unknown");
  EXPECT_EQ(data_outputs(h.fire({{"formation", Value(7)}})), 0u);
  EXPECT_EQ(last_fault(h), "formation.unknown");
  EXPECT_TRUE(rejects_param("formation.formation_table", {{"spacing", 0}}, "E032", "spacing"));
}

TEST(FormationFootprint, SquareLineOpening) {
  // Robot discs of 0.3 m at the positions worked out above: square (0,0) (1,0) (0,-1) (1,-1).
  Outputs sq = once("formation.footprint", {{"formation", "square"}});
  EXPECT_NEAR(num(sq, "radius"), kRoot2 + 0.3, kEps);
  EXPECT_NEAR(num(sq, "left"), 1.3, kEps);
  EXPECT_NEAR(num(sq, "right"), 0.3, kEps);
  EXPECT_NEAR(num(sq, "ahead"), 0.3, kEps);
  EXPECT_NEAR(num(sq, "behind"), 1.3, kEps);
  // The line: (0, 0) to (0, -3).
  Outputs line = once("formation.footprint", {{"formation", "line"}});
  EXPECT_NEAR(num(line, "radius"), 3.3, kEps);
  EXPECT_NEAR(num(line, "left"), 0.3, kEps);
  EXPECT_NEAR(num(line, "behind"), 3.3, kEps);
  // Opening: slot 2 at (0, -2), slot 3 at (1, -2); with a margin of 0.2.
  Outputs open = once("formation.footprint", {{"formation", Value(2)}}, {{"margin", 0.2}});
  EXPECT_NEAR(num(open, "radius"), std::sqrt(5.0) + 0.5, kEps);
  EXPECT_NEAR(num(open, "behind"), 2.5, kEps);
  // One robot alone is its own size.
  EXPECT_NEAR(
      num(once("formation.footprint", {{"formation", "square"}}, {{"robots", 1}}), "radius"), 0.3,
      kEps);
  EXPECT_TRUE(rejects_param("formation.footprint", {{"robots", 0}}, "E032", "robots"));
}

// The switch --------------------------------------------------------------------------------------

struct Step {
  int64_t formation;
  int64_t phase;
  std::string name;
};

Step step_of(const Outputs& out) {
  return {out.at("formation").as_int(), out.at("phase").as_int(), out.at("phase_name").as_string()};
}

TEST(FormationTransition, ThreeStepsToTheLineAndBack) {
  // Defaults: recognise 0.3 s, drop back >= 1 s, gap 1.8 m, clear 3 s.
  BlockHarness h(standard_library(), "formation.transition");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(step_of(h.fire({{"obstacle", false}}, 0.0)).name, "square");
  // 1. the obstacle is recognised (the followers keep the square).
  Step s1 = step_of(h.fire({{"obstacle", true}}, 0.1));
  EXPECT_EQ(s1.name, "recognised");
  EXPECT_EQ(s1.formation, 0);
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}}, 0.3)).name, "recognised");  // 0.2 s < 0.3 s
  // 2. purple drops back: the opening formation.
  Step s2 = step_of(h.fire({{"obstacle", true}}, 0.45));
  EXPECT_EQ(s2.name, "drop_back");
  EXPECT_EQ(s2.formation, 2);
  EXPECT_EQ(s2.phase, 2);
  // The gap is open early, but the step lasts at least 1 s; then the gap must be open.
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}, {"gap", 2.0}}, 1.0)).name, "drop_back");
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}, {"gap", 1.5}}, 1.5)).name, "drop_back");
  // 3. the others slide into the line.
  Step s3 = step_of(h.fire({{"obstacle", true}, {"gap", 1.9}}, 1.6));
  EXPECT_EQ(s3.name, "line");
  EXPECT_EQ(s3.formation, 1);
  // The line holds until no obstacle has been seen for 3 s (last seen at 1.6).
  EXPECT_EQ(step_of(h.fire({{"obstacle", false}}, 2.0)).name, "line");
  EXPECT_EQ(step_of(h.fire({{"tick", Value(1)}}, 4.5)).name, "line");
  Step back = step_of(h.fire({{"tick", Value(1)}}, 4.6));
  EXPECT_EQ(back.name, "square");
  EXPECT_EQ(back.formation, 0);
}

TEST(FormationTransition, AFlickerIsNotAnObstacle) {
  BlockHarness h(standard_library(), "formation.transition");
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}}, 0.0)).name, "recognised");
  EXPECT_EQ(step_of(h.fire({{"obstacle", false}}, 0.1)).name, "square");
  // The memory of the flicker does not start a switch by itself.
  EXPECT_EQ(step_of(h.fire({{"tick", Value(1)}}, 1.0)).name, "square");
}

TEST(FormationTransition, OperatorButtons) {
  BlockHarness h(standard_library(), "formation.transition");
  // A request needs no recognition.
  EXPECT_EQ(step_of(h.fire({{"request", "line"}}, 0.0)).name, "drop_back");
  EXPECT_EQ(step_of(h.fire({{"gap", 2.0}}, 1.1)).name, "line");
  EXPECT_EQ(step_of(h.fire({{"request", Value(0)}}, 2.0)).name, "square");
  // An obstacle wins over a request for the square.
  h.fire({{"obstacle", true}}, 3.0);
  h.fire({{"obstacle", true}}, 3.5);
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}, {"gap", 2.0}}, 4.6)).name, "line");
  EXPECT_EQ(step_of(h.fire({{"request", "square"}}, 5.0)).name, "line");
  // Unknown requests fault.
  EXPECT_EQ(data_outputs(h.fire({{"request", "opening"}}, 5.1)), 0u);
  EXPECT_EQ(last_fault(h), "formation.unknown");
}

TEST(FormationTransition, DropBackAbortsWhenTheObstacleIsLongGone) {
  BlockHarness h(standard_library(), "formation.transition");
  h.fire({{"obstacle", true}}, 0.0);
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}}, 0.3)).name, "drop_back");
  // The gap never opens; without an obstacle for 3 s the switch is abandoned.
  EXPECT_EQ(step_of(h.fire({{"obstacle", false}}, 1.0)).name, "drop_back");
  EXPECT_EQ(step_of(h.fire({{"obstacle", false}}, 3.3)).name, "square");
}

TEST(FormationTransition, ZeroTimesPassSeveralStepsInOneWave) {
  BlockHarness h(standard_library(), "formation.transition",
                 {{"recognise_time", 0}, {"drop_back_time", 0}, {"gap_open", 0}});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(step_of(h.fire({{"obstacle", true}, {"gap", 0.0}}, 0.0)).name, "line");
  EXPECT_TRUE(rejects_param("formation.transition", {{"clear_time", -1}}, "E032", "clear_time"));
}

TEST(FormationTransition, NamesTheFormationAndTellsEachChangeOfPhaseOnce) {
  BlockHarness h(standard_library(), "formation.transition");
  ASSERT_TRUE(h.ok());
  // formation_name is the name of formation's index, at every firing.
  auto name_matches = [](const Outputs& out) {
    auto shape = formation::shape_from_index(out.at("formation").as_int());
    return shape &&
           out.at("formation_name").as_string() == formation::kShapeNames[static_cast<int>(*shape)];
  };
  // phase_changed: the first firing, then only a new phase.
  std::vector<std::string> told;
  auto fire = [&](std::map<std::string, Value> in, double t) {
    Outputs out = h.fire(std::move(in), t);
    EXPECT_TRUE(name_matches(out)) << t;
    if (out.count("phase_changed")) {
      EXPECT_EQ(out.at("phase_changed").as_string(), out.at("phase_name").as_string());
      told.push_back(out.at("phase_changed").as_string());
    }
    return out;
  };
  fire({{"obstacle", false}}, 0.0);
  fire({{"tick", Value(1)}}, 0.1);
  fire({{"obstacle", true}}, 0.2);
  fire({{"obstacle", true}}, 0.3);
  fire({{"obstacle", true}}, 0.6);
  EXPECT_EQ(fire({{"obstacle", true}, {"gap", 2.0}}, 1.7).at("formation_name").as_string(), "line");
  fire({{"tick", Value(1)}}, 1.8);
  EXPECT_EQ(told, (std::vector<std::string>{"square", "recognised", "drop_back", "line"}));
}

// Obstacles
// ----------------------------------------------------------------------------------------

// The record sensor.laser emits.
Type laser_scan_type() {
  const BlockInfo* laser = standard_library().find("sensor.laser");
  return laser->outputs[static_cast<size_t>(laser->output_index("scan"))].type;
}

Value scan_value(ValueList ranges, double first, double step) {
  return Value::record(laser_scan_type(), {Value::list(std::move(ranges)), first, step, 8.0});
}

// A 181-ray scan over [-90, 90] deg in 1-degree steps, every ray a miss (8 m) but those given.
std::map<std::string, Value> scan(const std::map<int, double>& hits) {
  ValueList ranges;
  for (int i = 0; i <= 180; ++i) {
    auto it = hits.find(i);
    ranges.push_back(Value(it == hits.end() ? 8.0 : it->second));
  }
  return {{"scan", scan_value(std::move(ranges), -kPi / 2, kPi / 180)}};
}

TEST(FormationObstacleAhead, TakesTheLasersScan) {
  // Wired straight from sensor.laser: the scan types must match.
  const BlockInfo* detector = standard_library().find("formation.obstacle_ahead");
  ASSERT_TRUE(detector);
  EXPECT_TRUE(assignable(laser_scan_type(), detector->inputs[0].type));
}

TEST(FormationObstacleAhead, SectorAndHysteresis) {
  // Defaults: half-angle 0.5 rad, 1.5 m, hysteresis 0.2 m.
  BlockHarness h(standard_library(), "formation.obstacle_ahead");
  ASSERT_TRUE(h.ok());
  // Ray 90 is straight ahead; ray 150 (60 deg left) is nearer but outside 0.5 rad.
  Outputs a = h.fire(scan({{90, 1.0}, {150, 0.5}}));
  EXPECT_TRUE(flag(a, "ahead"));
  EXPECT_EQ(num(a, "closest"), 1.0);
  EXPECT_NEAR(num(a, "angle"), 0.0, kEps);
  // 1.6 m is beyond the threshold but within the hysteresis: still ahead.
  EXPECT_TRUE(flag(h.fire(scan({{100, 1.6}})), "ahead"));
  // 1.8 m is beyond 1.5 + 0.2: gone; 1.6 m does not bring it back; 1.4 m does.
  EXPECT_FALSE(flag(h.fire(scan({{100, 1.8}})), "ahead"));
  Outputs b = h.fire(scan({{110, 1.6}}));
  EXPECT_FALSE(flag(b, "ahead"));
  EXPECT_NEAR(num(b, "angle"), 20 * kPi / 180, 1e-12);  // ray 110 is 20 deg to the left
  EXPECT_TRUE(flag(h.fire(scan({{80, 1.4}})), "ahead"));
}

TEST(FormationObstacleAhead, CorridorOfTheFormationsWidth) {
  // half_width 0.5 m over the whole front: the ray at 30 deg, 0.8 m, is 0.4 m to the side
  // (inside) and 0.8 cos 30 = 0.693 m ahead; the ray at 60 deg, 0.7 m, is 0.606 m to the side
  // (outside).
  nlohmann::ordered_json p = {{"half_angle", kPi / 2}, {"half_width", 0.5}};
  BlockHarness h(standard_library(), "formation.obstacle_ahead", p);
  ASSERT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  Outputs out = h.fire(scan({{120, 0.8}, {150, 0.7}}));
  EXPECT_NEAR(num(out, "closest"), 0.8 * std::cos(kPi / 6), 1e-12);
  EXPECT_TRUE(flag(out, "ahead"));
  // A wider corridor from the input (formation.footprint): now the 60-deg ray counts, at
  // 0.7 cos 60 = 0.35 m ahead.
  h.fire({{"half_width", 0.7}});
  EXPECT_NEAR(num(h.fire(scan({{120, 0.8}, {150, 0.7}})), "closest"), 0.35, 1e-12);
}

TEST(FormationObstacleAhead, BadScans) {
  BlockHarness h(standard_library(), "formation.obstacle_ahead");
  // Ten rays from 1 rad on, all outside the 0.5 rad sector.
  Value ten = scan_value(ValueList(10, Value(1.0)), 1.0, 0.01);
  EXPECT_EQ(data_outputs(h.fire({{"scan", ten}})), 0u);
  EXPECT_EQ(last_fault(h), "formation.empty_sector");
  EXPECT_EQ(data_outputs(h.fire(scan({{90, -1.0}}))), 0u);
  EXPECT_EQ(last_fault(h), "formation.domain");
  EXPECT_TRUE(rejects_param("formation.obstacle_ahead", {{"threshold", -1}}, "E032", "threshold"));
}

TEST(FormationNonFinite, EveryFormationBlockRejectsNaN) {
  expect_family_rejects_non_finite("formation");
}

TEST(FormationCatalog, EveryBlockPortAndParameterIsDocumented) {
  expect_family_documented("formation");
}

}  // namespace
}  // namespace formica
