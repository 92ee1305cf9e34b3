// What `formica check` costs per block (issue 15, "Inputs in linear time";
// docs/performance.md): sim::check_text on a generated diagram of n blocks, good or bad in
// one of three ways, for n = 1,000, 10,000 and 100,000. Linear means the same time per
// block at every n.
//   BM_Check/<kind>/<n>   kind 0 good, 1 unknown types, 2 wrong parameters, 3 broken wires
// The counter ns_per_block is the time of one check divided by n.
#include <benchmark/benchmark.h>

#include <string>

#include "engine/core/diagnostics.h"
#include "sim/file_check.h"

namespace formica {
namespace {

enum Kind { kGood, kUnknownTypes, kWrongParams, kBrokenWires };

// A clock feeding n math.clamp blocks; the bad kinds break every block or wire the same way,
// each with a different name, so that no cache of names can help.
std::string diagram(Kind kind, int n) {
  std::string s =
      "{\"format\": \"formica-diagram/1\", \"blocks\": [\n"
      "{\"id\": \"tick\", \"type\": \"flow.clock\"}";
  for (int i = 0; i < n; ++i) {
    const std::string id = std::to_string(i);
    s += ",\n{\"id\": \"b" + id + "\", \"type\": ";
    if (kind == kUnknownTypes) {
      s += "\"math.zz" + id + "\"}";
    } else if (kind == kWrongParams) {
      s += "\"math.clamp\", \"params\": {\"kk" + id + "\": 1}}";
    } else {
      s += "\"math.clamp\", \"params\": {\"lo\": -2}}";
    }
  }
  s += "],\n\"wires\": [";
  for (int i = 0; i < n; ++i) {
    s += std::string(i ? ",\n" : "\n") + "{\"from\": \"tick.tick\", \"to\": \"" +
         (kind == kBrokenWires ? "c" : "b") + std::to_string(i) + ".x\"}";
  }
  return s + "]}\n";
}

void BM_Check(benchmark::State& state) {
  const auto kind = static_cast<Kind>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const std::string text = diagram(kind, n);
  size_t errors = 0;
  for (auto _ : state) {
    sim::TextCheck c = sim::check_text(text, "bench.diagram.json");
    errors = c.diags.error_count();
    benchmark::DoNotOptimize(errors);
  }
  if ((kind == kGood) != (errors == 0)) state.SkipWithError("unexpected diagnostics");
  state.counters["ns_per_block"] = benchmark::Counter(
      static_cast<double>(n) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["errors"] = static_cast<double>(errors);
}
BENCHMARK(BM_Check)
    ->ArgsProduct({{kGood, kUnknownTypes, kWrongParams, kBrokenWires}, {1000, 10000, 100000}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formica
