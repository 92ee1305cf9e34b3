// Engine benchmarks (issue "The engine", docs/performance.md):
//   BM_Chain1000Wave          ns per block firing for a chain of 1,000 arithmetic blocks
//   BM_Law20Diagram/BM_Law20HandWritten
//                             a 20-block diagram's wave against the same arithmetic in C++
//   BM_Add20Diagram/BM_Add20HandWritten
//                             the same with the cheapest arithmetic (an honest worst case)
//   BM_LoadCheckCompile1000   load, check and compile a 1,000-block diagram file
// Every figure runs the real engine: diagrams compiled by the compiler, waves run by the
// runtime from its event queue.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

std::shared_ptr<const Schedule> compile_text(const std::string& text) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, "bench.diagram.json", diags);
  if (!spec) throw std::runtime_error(format_diagnostics(diags));
  auto s = compile(*spec, standard_library(), diags);
  if (!s) throw std::runtime_error(format_diagnostics(diags));
  return s;
}

// inputs.x feeds b of every block; block i takes a from block i-1. Alternating add and sub
// keeps the values bounded, so no block faults.
std::string chain_diagram(int n) {
  std::ostringstream s;
  s << "{\"format\": \"formica-diagram/1\", \"name\": \"chain\",\n"
    << "\"inputs\": {\"x\": {\"type\": \"number\"}},\n"
    << "\"outputs\": {\"y\": {\"type\": \"number\"}},\n\"blocks\": [\n";
  for (int i = 0; i < n; ++i) {
    s << (i ? ",\n" : "") << "{\"id\": \"b" << i << "\", \"type\": \"math."
      << (i % 2 ? "sub" : "add") << "\", \"doc\": \"link " << i << " of the chain\"}";
  }
  s << "],\n\"wires\": [\n";
  for (int i = 0; i < n; ++i) {
    if (i == 0) {
      s << "{\"from\": \"inputs.x\", \"to\": \"b0.a\"}";
    } else {
      s << ",\n{\"from\": \"b" << i - 1 << ".out\", \"to\": \"b" << i << ".a\"}";
    }
    s << ",\n{\"from\": \"inputs.x\", \"to\": \"b" << i << ".b\"}";
  }
  s << ",\n{\"from\": \"b" << n - 1 << ".out\", \"to\": \"outputs.y\"}\n],\n\"view\": {";
  for (int i = 0; i < n; ++i)
    s << (i ? ", " : "") << "\"b" << i << "\": [" << 40 * (i % 25) << ", " << 60 * (i / 25) << "]";
  s << "}}\n";
  return s.str();
}

// Runs waves of one diagram: one event at its input per iteration, processed by the
// runtime's queue exactly as in a real run.
void run_waves(benchmark::State& state, const std::shared_ptr<const Schedule>& schedule,
               int firings_per_wave) {
  Runtime runtime;
  InstanceId id = runtime.add(schedule, "main");
  double last = 0;
  runtime.on_output(
      [&](InstanceId, const std::string&, Instant, const Value& v) { last = v.as_number(); });
  runtime.start();
  // A host resolves its inputs once, as the scenario runner resolves its channels.
  auto input = static_cast<uint32_t>(schedule->find_input("x"));
  Time t = 0;
  double x = 0.5;
  for (auto _ : state) {
    t += kMillisecond;
    runtime.post(id, input, t, Value(x));
    runtime.step();
    x = x < 2.0 ? x + 0.25 : 0.5;
  }
  benchmark::DoNotOptimize(last);
  state.counters["ns_per_firing"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * firings_per_wave,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Chain1000Wave(benchmark::State& state) {
  static auto schedule = compile_text(chain_diagram(1000));
  // 1,000 arithmetic blocks plus the input and output boundary blocks.
  run_waves(state, schedule, 1000);
}
BENCHMARK(BM_Chain1000Wave);

// ---------------------------------------------------------------------------------------
// A 20-block law of the paper's kind: from a master position (x, x/2) and the robot at the
// origin, the eq. 6 target for L = 1.2 and theta = x, distance (eq. 8), bearing (eq. 9) and a
// bounded speed. Same arithmetic, block for block, as law_by_hand below.
const char* kLaw20 = R"({
  "format": "formica-diagram/1", "name": "law20",
  "inputs": { "x": { "type": "number" } },
  "outputs": { "speed": { "type": "number" }, "bearing": { "type": "number" } },
  "blocks": [
    { "id": "half", "type": "math.mul" }, { "id": "sin_t", "type": "math.sin" },
    { "id": "cos_t", "type": "math.cos" }, { "id": "l_sin", "type": "math.mul" },
    { "id": "l_cos", "type": "math.mul" }, { "id": "tx", "type": "math.add" },
    { "id": "tz", "type": "math.add" }, { "id": "dx", "type": "math.sub" },
    { "id": "dz", "type": "math.sub" }, { "id": "dist", "type": "math.hypot" },
    { "id": "bearing", "type": "math.atan2" }, { "id": "wrap", "type": "math.wrap_angle" },
    { "id": "err", "type": "math.abs" }, { "id": "slow", "type": "math.cos" },
    { "id": "gain", "type": "math.mul" }, { "id": "v", "type": "math.mul" },
    { "id": "vmin", "type": "math.min" }, { "id": "vmax", "type": "math.max" },
    { "id": "sq", "type": "math.sqrt" }, { "id": "out", "type": "math.add" }
  ],
  "wires": [
    { "from": "inputs.x", "to": "half.a" }, { "from": "inputs.x", "to": "half.b" },
    { "from": "inputs.x", "to": "sin_t.x" }, { "from": "inputs.x", "to": "cos_t.x" },
    { "from": "sin_t.out", "to": "l_sin.a" }, { "from": "inputs.x", "to": "l_sin.b" },
    { "from": "cos_t.out", "to": "l_cos.a" }, { "from": "inputs.x", "to": "l_cos.b" },
    { "from": "inputs.x", "to": "tx.a" }, { "from": "l_sin.out", "to": "tx.b" },
    { "from": "half.out", "to": "tz.a" }, { "from": "l_cos.out", "to": "tz.b" },
    { "from": "tx.out", "to": "dx.a" }, { "from": "inputs.x", "to": "dx.b" },
    { "from": "tz.out", "to": "dz.a" }, { "from": "half.out", "to": "dz.b" },
    { "from": "dx.out", "to": "dist.a" }, { "from": "dz.out", "to": "dist.b" },
    { "from": "dx.out", "to": "bearing.y" }, { "from": "dz.out", "to": "bearing.x" },
    { "from": "bearing.out", "to": "wrap.x" }, { "from": "wrap.out", "to": "err.x" },
    { "from": "err.out", "to": "slow.x" }, { "from": "dist.out", "to": "gain.a" },
    { "from": "slow.out", "to": "gain.b" }, { "from": "gain.out", "to": "v.a" },
    { "from": "inputs.x", "to": "v.b" }, { "from": "v.out", "to": "vmin.a" },
    { "from": "inputs.x", "to": "vmin.b" }, { "from": "vmin.out", "to": "vmax.a" },
    { "from": "half.out", "to": "vmax.b" }, { "from": "vmax.out", "to": "sq.x" },
    { "from": "sq.out", "to": "out.a" }, { "from": "wrap.out", "to": "out.b" },
    { "from": "out.out", "to": "outputs.speed" }, { "from": "wrap.out", "to": "outputs.bearing" }
  ]
})";

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

// The law of kLaw20, one line per block.
double law_by_hand(double x, double& bearing_out) {
  double half = x * x;
  double sin_t = std::sin(x);
  double cos_t = std::cos(x);
  double l_sin = sin_t * x;
  double l_cos = cos_t * x;
  double tx = x + l_sin;
  double tz = half + l_cos;
  double dx = tx - x;
  double dz = tz - half;
  double dist = std::hypot(dx, dz);
  double bearing = std::atan2(dx, dz);
  double wrapped = wrap(bearing);
  double err = std::fabs(wrapped);
  double slow = std::cos(err);
  double gain = dist * slow;
  double v = gain * x;
  double vmin = std::min(v, x);
  double vmax = std::max(vmin, half);
  double sq = std::sqrt(vmax);
  bearing_out = wrapped;
  return sq + wrapped;
}

void BM_Law20Diagram(benchmark::State& state) {
  static auto schedule = compile_text(kLaw20);
  run_waves(state, schedule, 20);
}
BENCHMARK(BM_Law20Diagram);

void BM_Law20HandWritten(benchmark::State& state) {
  double x = 0.5;
  double sum = 0;
  for (auto _ : state) {
    double bearing = 0;
    double speed = law_by_hand(x, bearing);
    // The diagram checks every result for NaN and infinity; so does the hand-written law.
    if (!std::isfinite(speed) || !std::isfinite(bearing)) state.SkipWithError("non-finite");
    sum += speed + bearing;
    benchmark::DoNotOptimize(sum);
    x = x < 2.0 ? x + 0.25 : 0.5;
  }
}
BENCHMARK(BM_Law20HandWritten);

// 20 additions and subtractions: the cheapest arithmetic, so the engine's overhead shows.
std::string add20() {
  return chain_diagram(20);
}

void BM_Add20Diagram(benchmark::State& state) {
  static auto schedule = compile_text(add20());
  run_waves(state, schedule, 20);
}
BENCHMARK(BM_Add20Diagram);

void BM_Add20HandWritten(benchmark::State& state) {
  double x = 0.5;
  for (auto _ : state) {
    double v = x;
    for (int i = 0; i < 20; ++i) {
      benchmark::DoNotOptimize(v = (i % 2) ? v - x : v + x);
    }
    benchmark::DoNotOptimize(v);
    x = x < 2.0 ? x + 0.25 : 0.5;
  }
}
BENCHMARK(BM_Add20HandWritten);

// ---------------------------------------------------------------------------------------
void BM_LoadCheckCompile1000(benchmark::State& state) {
  auto path = std::filesystem::temp_directory_path() / "formica-bench-1000.diagram.json";
  {
    std::ofstream out(path);
    out << chain_diagram(1000);
  }
  size_t blocks = 0;
  for (auto _ : state) {
    Diagnostics diags;
    auto s = compile_file(path.string(), standard_library(), diags);
    if (!s) {
      state.SkipWithError(format_diagnostics(diags).c_str());
      break;
    }
    blocks = s->blocks.size();
    benchmark::DoNotOptimize(s);
  }
  state.counters["blocks"] = static_cast<double>(blocks);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_LoadCheckCompile1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formica
