#include "sim/layouts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "sim/random.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

constexpr double kSpacing = 1.2;             // the square's L (diagrams/follower.diagram.json)
constexpr double kLeaderHalfWidth = 0.1905;  // m, half the Pioneer's 0.381 m
constexpr double kMinStartGap = 0.75;        // m between start centres: bodies never overlap
constexpr double kBlock = 1.0;               // m, each side of a passage is a 1 m cube

double between(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform();
}

// A number as people write it: "13.7", not "13.700000000000001".
std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// v to a multiple of step, as the double nearest its short decimal (so the file says 13.7).
double round_to(double v, double step) {
  return std::strtod(text(std::round(v / step) * step).c_str(), nullptr);
}

struct Start {
  double x = 0, z = 0, heading_deg = 0;
};

// The slots of the square behind a leader at the origin heading +Z: slot 1 on its left
// (+X), slot 2 behind it, slot 3 behind slot 1 (docs/paper.md, "Slots").
constexpr std::array<std::array<double, 2>, 4> kSlots = {
    {{0, 0}, {kSpacing, 0}, {0, -kSpacing}, {kSpacing, -kSpacing}}};

std::vector<Start> starts(Rng& rng, const LayoutOptions& o) {
  std::vector<Start> s(4);
  for (size_t i = 1; i < 4; ++i) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const double r = o.max_start_offset * std::sqrt(rng.uniform());
      const double a = between(rng, -geometry::kPi, geometry::kPi);
      Start c{round_to(kSlots[i][0] + r * std::sin(a), 0.01),
              round_to(kSlots[i][1] + r * std::cos(a), 0.01), round_to(between(rng, -180, 180), 1)};
      bool apart = true;
      for (size_t j = 0; j < i; ++j) {
        apart = apart && std::hypot(c.x - s[j].x, c.z - s[j].z) >= kMinStartGap;
      }
      if (apart) {
        s[i] = c;
        break;
      }
    }
  }
  return s;
}

json robot(const char* name, const char* colour, const Start& s, const std::string& diagram,
           int slot) {
  json r = {{"name", name},
            {"colour", colour},
            {"start", {{"x", s.x}, {"z", s.z}, {"heading_deg", s.heading_deg}}},
            {"diagram", diagram}};
  if (slot > 0) r["params"] = {{"slot", slot}};
  r["sensors"] = {{"gps", {{"period", 0.1}}}};
  return r;
}

json block(const std::string& name, double x, double z, const std::string& doc) {
  return {{"name", name},     {"shape", "box"}, {"width", kBlock},
          {"length", kBlock}, {"height", 0.5},  {"pose", {{"x", x}, {"z", z}}},
          {"doc", doc}};
}

struct Passage {
  double z = 0, width = 0, offset = 0;
};

// A passage whose sides keep leader_margin from the leader's body driven straight along
// x = 0: |offset| <= width / 2 - (half width + margin).
Passage passage(Rng& rng, const LayoutOptions& o, double z) {
  Passage p;
  p.z = round_to(z, 0.1);
  p.width = round_to(between(rng, o.min_passage, o.max_passage), 0.01);
  const double room = std::max(0.0, p.width / 2 - kLeaderHalfWidth - o.leader_margin);
  const double reach = std::floor(std::min(o.max_passage_offset, room) * 100) / 100;
  p.offset = round_to(between(rng, -reach, reach), 0.01);
  return p;
}

// The two 1 m blocks either side of each passage.
json obstacles_of(const std::vector<Passage>& ps) {
  json obstacles = json::array();
  for (size_t i = 0; i < ps.size(); ++i) {
    const Passage& p = ps[i];
    const std::string n = std::to_string(i + 1);
    obstacles.push_back(block("right" + n, round_to(p.offset - p.width / 2 - kBlock / 2, 0.001),
                              p.z, "right side of passage " + n));
    obstacles.push_back(block("left" + n, round_to(p.offset + p.width / 2 + kBlock / 2, 0.001), p.z,
                              "left side of passage " + n));
  }
  return obstacles;
}

std::string described(uint64_t seed, double speed, const std::vector<Passage>& ps, double turn) {
  std::string what;
  for (const Passage& p : ps) {
    what += (what.empty() ? "" : "; ") + std::string("a passage ") + text(p.width) +
            " m wide at z = " + text(p.z) + " m, " + text(p.offset) + " m off the leader's line";
  }
  return "A random layout (formica layouts, seed " + std::to_string(seed) +
         "): followers out of their slots, the leader at " + text(speed) + " of full speed; " +
         what + "; then a gentle turn (" + text(turn) + ").";
}

// Straight on at `speed` from 1 s, a turn from turn_at for turn_time, straight on again.
json timeline(double speed, double turn, double turn_at, double turn_time) {
  auto axes = [](double forward, double t) { return json{{"forward", forward}, {"turn", t}}; };
  return {{{"at", 0}, {"axes", axes(0, 0)}},
          {{"at", 1}, {"axes", axes(speed, 0)}},
          {{"at", turn_at}, {"axes", axes(speed, turn)}},
          {{"at", round_to(turn_at + turn_time, 0.1)}, {"axes", axes(speed, 0)}}};
}

json invariants() {
  return {{"max_collisions", 0},
          {"max_distance_at_end", {{"from", "leader"}, {"within", 6}}},
          {"max_stopped", {{"while_moving", "leader"}, {"seconds", 10}}},
          {"formation_recovers", {{"formation", "square"}, {"within", 0.35}, {"by", 10}}},
          {"doc", "issue 15's invariants"}};
}

}  // namespace

json random_layout(uint64_t seed, const LayoutOptions& o) {
  Rng rng(derive_seed(seed, 0, ServiceId::Drive));
  const std::vector<Start> s = starts(rng, o);
  const double speed = round_to(between(rng, o.min_speed, o.max_speed), 0.01);
  const int passages = rng.uniform() < 0.5 ? 1 : 2;
  std::vector<Passage> ps{passage(rng, o, std::max(9.0, speed * between(rng, 14, 22)))};
  if (passages == 2) {
    ps.push_back(passage(rng, o, ps[0].z + std::max(5.0, speed * between(rng, 8, 16))));
  }
  const double turn =
      round_to(between(rng, o.min_turn, o.max_turn), 0.01) * (rng.uniform() < 0.5 ? -1 : 1);
  const double turn_time = round_to(between(rng, 4, 8), 0.1);
  // The turn comes when the square is back behind the last passage, 10 s after the line is
  // through, and settled, even if the leader slowed down for its formation: 6 m and 25 s
  // more at the nominal speed.
  const double turn_at = std::ceil(1 + (ps.back().z + 6) / speed + 25);
  return {
      {"format", "formica-scenario/1"},
      {"name", "layout-" + std::to_string(seed)},
      {"doc", described(seed, speed, ps, turn)},
      {"duration", std::ceil(turn_at + turn_time + 20)},
      {"seed", seed},
      {"world", {{"step", 0.01}, {"obstacles", obstacles_of(ps)}}},
      {"robots",
       {robot("leader", "red", s[0], o.leader_diagram, 0),
        robot("f1", "blue", s[1], o.follower_diagram, 1),
        robot("f2", "purple", s[2], o.follower_diagram, 2),
        robot("f3", "green", s[3], o.follower_diagram, 3)}},
      {"operator", {{"robot", "leader"}, {"timeline", timeline(speed, turn, turn_at, turn_time)}}},
      {"expect", invariants()}};
}

}  // namespace formica::sim
