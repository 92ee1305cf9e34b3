// The follower's whole control law (issue "Block library", docs/performance.md): eq. 6 target
// with heading compensation, the non-spiralling arc to it (eq. 10), wheel speeds (eq. 2-3
// solved for the wheels) and their normalisation, as a diagram of library blocks, against
// the same law written by hand in C++ below, measured in the same run.
#include <benchmark/benchmark.h>

#include <cmath>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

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
  return Value::record(state_type(),
                       {Value::pose(in.xm, in.zm, in.am), Value::pose(in.xs, in.zs, in.hs)});
}

// The compiled diagram, or null after marking the benchmark skipped with its diagnostics.
std::shared_ptr<const Schedule> compile_or_skip(benchmark::State& state, const char* text,
                                                const char* file) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, file, diags);
  auto schedule = spec ? compile(*spec, standard_library(), diags) : nullptr;
  if (!schedule) state.SkipWithError(format_diagnostics(diags).c_str());
  return schedule;
}

void BM_FollowerLawDiagram(benchmark::State& state) {
  auto schedule = compile_or_skip(state, kFollowerLaw, "follower_law.diagram.json");
  if (!schedule) return;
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

// Fire functions, not fused kernels: records taken apart and built again, a Join, an If with
// two cases, a Switch, a Merge, a Variable, a counter, a threshold, a select and a low-pass
// filter. Every block here goes through FireContext (issue 9: the handles must not make the
// hot path slower), so this is the figure to compare old and new binaries on.
const char* kFireHeavy = R"({
  "format": "formica-diagram/1", "name": "fire_heavy",
  "doc": "A follower's bookkeeping step: distance and heading to the master, a mode, a count.",
  "inputs": { "state": { "type": "{master: pose, self: pose}" } },
  "outputs": { "speed": { "type": "number" }, "mode": { "type": "string" }, "count": { "type": "int" } },
  "variables": { "last": { "type": "number", "initial": 0 } },
  "blocks": [
    { "id": "master", "type": "flow.calculate", "params": { "expression": "master" } },
    { "id": "self", "type": "flow.calculate", "params": { "expression": "self" } },
    { "id": "mpos", "type": "math.split_pose" },
    { "id": "spos", "type": "math.split_pose" },
    { "id": "delta", "type": "math.vec_sub" },
    { "id": "dist", "type": "math.vec_norm" },
    { "id": "heading", "type": "math.heading_to" },
    { "id": "near", "type": "logic.compare", "params": { "op": "<" } },
    { "id": "limit", "type": "flow.data", "params": { "value": 1.0 } },
    { "id": "both", "type": "flow.join", "params": { "inputs": ["d", "h", "near"] } },
    { "id": "decide", "type": "flow.if", "params": { "condition": ["near", "d > 3"] } },
    { "id": "slow", "type": "flow.calculate", "params": { "expression": "d * 0.5" } },
    { "id": "fast", "type": "flow.calculate", "params": { "expression": "d" } },
    { "id": "cruise", "type": "flow.calculate", "params": { "expression": "d * 0.8" } },
    { "id": "pick", "type": "flow.merge", "params": { "inputs": 3 } },
    { "id": "smooth", "type": "control.low_pass", "params": { "tau": 0.5 } },
    { "id": "hyst", "type": "logic.threshold", "params": { "low": 0.5, "high": 1.5 } },
    { "id": "label", "type": "logic.select" },
    { "id": "on", "type": "flow.data", "params": { "value": "far" } },
    { "id": "off", "type": "flow.data", "params": { "value": "near" } },
    { "id": "route", "type": "flow.switch", "params": { "cases": ["far", "near"] } },
    { "id": "mode", "type": "flow.merge" },
    { "id": "ticks", "type": "logic.counter" },
    { "id": "store", "type": "flow.variable", "params": { "name": "last" } }
  ],
  "wires": [
    { "from": "inputs.state", "to": "master.in" },
    { "from": "inputs.state", "to": "self.in" },
    { "from": "master.out", "to": "mpos.pose" },
    { "from": "self.out", "to": "spos.pose" },
    { "from": "mpos.position", "to": "delta.a" },
    { "from": "spos.position", "to": "delta.b" },
    { "from": "delta.out", "to": "dist.v" },
    { "from": "spos.position", "to": "heading.from" },
    { "from": "mpos.position", "to": "heading.to" },
    { "from": "dist.out", "to": "near.a" },
    { "from": "inputs.state", "to": "limit.trigger" },
    { "from": "limit.out", "to": "near.b" },
    { "from": "dist.out", "to": "both.d" },
    { "from": "heading.heading", "to": "both.h" },
    { "from": "near.out", "to": "both.near" },
    { "from": "both.out", "to": "decide.in" },
    { "from": "decide.case1", "to": "slow.in" },
    { "from": "decide.case2", "to": "fast.in" },
    { "from": "decide.else", "to": "cruise.in" },
    { "from": "slow.out", "to": "pick.in1" },
    { "from": "fast.out", "to": "pick.in2" },
    { "from": "cruise.out", "to": "pick.in3" },
    { "from": "pick.out", "to": "smooth.in" },
    { "from": "smooth.out", "to": "outputs.speed" },
    { "from": "smooth.out", "to": "store.set" },
    { "from": "dist.out", "to": "hyst.x" },
    { "from": "hyst.out", "to": "label.cond" },
    { "from": "inputs.state", "to": "on.trigger" },
    { "from": "inputs.state", "to": "off.trigger" },
    { "from": "on.out", "to": "label.a" },
    { "from": "off.out", "to": "label.b" },
    { "from": "label.out", "to": "route.in" },
    { "from": "route.far", "to": "ticks.increment" },
    { "from": "route.near", "to": "mode.in1" },
    { "from": "route.far", "to": "mode.in2" },
    { "from": "mode.out", "to": "outputs.mode" },
    { "from": "ticks.count", "to": "outputs.count" }
  ]
})";

void BM_FireHeavyDiagram(benchmark::State& state) {
  auto schedule = compile_or_skip(state, kFireHeavy, "fire_heavy.diagram.json");
  if (!schedule) return;
  Runtime runtime;
  InstanceId id = runtime.add(schedule, "follower");
  double speed = 0;
  int64_t outputs = 0;
  runtime.on_output([&](InstanceId, const std::string& o, Instant, const Value& v) {
    if (o == "speed") speed = v.as_number();
    ++outputs;
  });
  runtime.start();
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
  // Every wave must have produced its speed and its mode (and a count when far), or the
  // figure would time a diagram that stopped half-way.
  if (outputs < 2 * static_cast<int64_t>(state.iterations()) || !std::isfinite(speed) ||
      speed <= 0) {
    state.SkipWithError("the fire-heavy diagram did not produce its outputs");
  }
  state.counters["outputs_per_wave"] =
      static_cast<double>(outputs) / static_cast<double>(state.iterations());
  benchmark::DoNotOptimize(speed);
}
BENCHMARK(BM_FireHeavyDiagram);

}  // namespace
}  // namespace formica
