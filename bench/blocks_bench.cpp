// The follower's whole control law (issue "Block library", docs/performance.md): eq. 6 target
// with heading compensation, the non-spiralling arc to it (eq. 10), wheel speeds (eq. 2-3
// solved for the wheels) and their normalisation, as a diagram of library blocks, against
// the same law written by hand in C++ below, measured in the same run.
#include <benchmark/benchmark.h>

#include <cmath>

#include "blocks/library.h"
#include "engine/compiler.h"
#include "engine/loader.h"
#include "engine/runtime.h"

namespace formica {
namespace {

const char* kFollowerLaw = R"({
  "format": "formica-diagram/1", "name": "follower_law",
  "doc": "One control step of a follower: from the master's and its own pose to wheel powers.",
  "inputs": { "state": { "type": "{master: pose, self: pose}" } },
  "outputs": { "left": { "type": "number" }, "right": { "type": "number" } },
  "blocks": [
    { "id": "master", "type": "flow.calculate", "params": { "expression": "master" } },
    { "id": "self", "type": "flow.calculate", "params": { "expression": "self" } },
    { "id": "target", "type": "formation.follower_target", "params": { "L": 1.2, "theta": 2.356 } },
    { "id": "arc", "type": "formation.go_to_point", "params": { "gain": 1.0, "max_speed": 1.0 } },
    { "id": "wheels", "type": "drive.wheels_from_rate" },
    { "id": "powers", "type": "drive.normalize", "params": { "max_speed": 1.2 } }
  ],
  "wires": [
    { "from": "inputs.state", "to": "master.in" },
    { "from": "inputs.state", "to": "self.in" },
    { "from": "master.out", "to": "target.master" },
    { "from": "self.out", "to": "arc.self" },
    { "from": "target.target", "to": "arc.target" },
    { "from": "arc.speed", "to": "wheels.speed" },
    { "from": "arc.omega", "to": "wheels.omega" },
    { "from": "wheels.left", "to": "powers.left" },
    { "from": "wheels.right", "to": "powers.right" },
    { "from": "powers.left", "to": "outputs.left" },
    { "from": "powers.right", "to": "outputs.right" }
  ]
})";

// The same law by hand, from the equations (not from the blocks' code).
struct Powers {
  double left;
  double right;
};

Powers law_by_hand(double xm, double zm, double am, double xs, double zs, double hs) {
  const double L = 1.2, theta = 2.356, gain = 1.0, vmax = 1.0, wmax = 2.0, tolerance = 0.05,
               turn = M_PI / 2, wheel_sep = 0.3336, full = 1.2;
  double tx = xm + L * std::sin(theta + am);  // eq. 6 with heading compensation
  double tz = zm + L * std::cos(theta + am);
  double dx = tx - xs;
  double dz = tz - zs;
  double d = std::hypot(dx, dz);
  double v = 0;
  double w = 0;
  if (d > tolerance) {
    double beta = std::remainder(std::atan2(dx, dz) - hs, 2 * M_PI);
    if (std::fabs(beta) > turn) {
      w = beta >= 0 ? wmax : -wmax;
    } else {
      double k = 2 * std::sin(beta) / d;  // eq. 10: the circle through both, tangent to the heading
      v = std::min(vmax, gain * d);
      if (std::fabs(k) * v > wmax) v = wmax / std::fabs(k);
      w = v * k;
    }
  }
  double vr = v + w * wheel_sep / 2;
  double vl = v - w * wheel_sep / 2;
  double scale = std::max({full, std::fabs(vr), std::fabs(vl)});
  return {vl / scale, vr / scale};
}

struct Inputs {
  double xm, zm, am, xs, zs, hs;
};

Inputs inputs_at(int i) {
  // A follower lagging its master on a gentle curve: varying, always finite.
  double t = 0.01 * (i % 500);
  return {3 + t, 4 + 0.5 * t, 0.2 + 0.1 * t, 2.2 + 0.9 * t, 2.8 + 0.4 * t, 0.15 + 0.08 * t};
}

const Type& state_type() {
  static const Type t = *Type::parse("{master: pose, self: pose}");
  return t;
}

Value state_value(const Inputs& in) {
  return Value::record(state_type(), {Value::pose(in.xm, in.zm, in.am), Value::pose(in.xs, in.zs, in.hs)});
}

void BM_FollowerLawDiagram(benchmark::State& state) {
  Diagnostics diags;
  auto spec = load_diagram_text(kFollowerLaw, "follower_law.diagram.json", diags);
  auto schedule = spec ? compile(*spec, standard_library(), diags) : nullptr;
  if (!schedule) {
    state.SkipWithError(format_diagnostics(diags).c_str());
    return;
  }
  Runtime runtime;
  InstanceId id = runtime.add(schedule, "follower");
  Powers got{NAN, NAN};
  runtime.on_output([&](InstanceId, const std::string& o, Instant, const Value& v) {
    (o == "left" ? got.left : got.right) = v.as_number();
  });
  runtime.start();
  // The diagram must compute what the hand-written law computes, or the ratio means nothing.
  for (int i = 0; i < 500; i += 37) {
    runtime.post_input(id, "state", runtime.now().t + kMillisecond, state_value(inputs_at(i)));
    runtime.run_until(runtime.now().t + kMillisecond);
    Inputs in = inputs_at(i);
    Powers want = law_by_hand(in.xm, in.zm, in.am, in.xs, in.zs, in.hs);
    if (std::fabs(got.left - want.left) > 1e-9 || std::fabs(got.right - want.right) > 1e-9) {
      state.SkipWithError("the diagram and the hand-written law disagree");
      return;
    }
  }
  // Inputs are built outside the timed loop for both variants: the record a GPS block
  // would emit already exists when the wave starts.
  std::vector<Value> values;
  for (int i = 0; i < 500; ++i) values.push_back(state_value(inputs_at(i)));
  int i = 0;
  Time t = runtime.now().t;
  for (auto _ : state) {
    t += kMillisecond;
    runtime.post_input(id, "state", t, values[static_cast<size_t>(i)]);
    runtime.step();
    i = (i + 1) % 500;
  }
  benchmark::DoNotOptimize(got);
}
BENCHMARK(BM_FollowerLawDiagram);

void BM_FollowerLawHandWritten(benchmark::State& state) {
  std::vector<Inputs> values;
  for (int i = 0; i < 500; ++i) values.push_back(inputs_at(i));
  int i = 0;
  double sum = 0;
  for (auto _ : state) {
    const Inputs& in = values[static_cast<size_t>(i)];
    Powers p = law_by_hand(in.xm, in.zm, in.am, in.xs, in.zs, in.hs);
    sum += p.left + p.right;
    benchmark::DoNotOptimize(sum);
    i = (i + 1) % 500;
  }
}
BENCHMARK(BM_FollowerLawHandWritten);

}  // namespace
}  // namespace formica
