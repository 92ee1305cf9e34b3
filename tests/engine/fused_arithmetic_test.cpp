// Fused arithmetic (docs/semantics.md): runs of kernel blocks in a wave compute without a
// call per block. A fused wave must give exactly what the ordinary path gives, block by
// block: the same outputs, the same faults, nothing from a block whose inputs are missing.
// A traced wave always takes the ordinary path, so tracing is the reference here.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

// root = sqrt(x) raises math.domain for x < 0; ratio = root / x raises math.div_zero for
// x = 0, and its fault is wired to an output; sum = ratio + d needs d in the same wave, which
// a wave started at x never has; twice = (x + x) * x; scaled = (1 / x) * x is a run of its own
// after g_inv, an expression (not a kernel) that emits nothing for x = 0, so scaled's run
// then lacks an input from outside it.
const char* kDiagram = R"({
  "format": "formica-diagram/1", "name": "fused",
  "inputs": { "x": { "type": "number" }, "d": { "type": "number" } },
  "outputs": { "ratio": { "type": "number" }, "sum": { "type": "number" },
               "twice": { "type": "number" }, "problem": { "type": "fault" },
               "neg": { "type": "number" }, "scaled": { "type": "number" } },
  "blocks": [
    { "id": "a_root", "type": "math.sqrt" }, { "id": "b_ratio", "type": "math.div" },
    { "id": "c_sum", "type": "math.add" }, { "id": "d_double", "type": "math.add" },
    { "id": "e_twice", "type": "math.mul" }, { "id": "f_neg", "type": "math.neg" },
    { "id": "g_inv", "type": "flow.calculate", "params": { "expression": "1 / value" } },
    { "id": "h_scaled", "type": "math.mul" }
  ],
  "wires": [
    { "from": "inputs.x", "to": "a_root.x" },
    { "from": "a_root.out", "to": "b_ratio.a" }, { "from": "inputs.x", "to": "b_ratio.b" },
    { "from": "b_ratio.out", "to": "outputs.ratio" },
    { "from": "b_ratio.error", "to": "outputs.problem" },
    { "from": "b_ratio.out", "to": "c_sum.a" }, { "from": "inputs.d", "to": "c_sum.b" },
    { "from": "c_sum.out", "to": "outputs.sum" },
    { "from": "inputs.x", "to": "d_double.a" }, { "from": "inputs.x", "to": "d_double.b" },
    { "from": "d_double.out", "to": "e_twice.a" }, { "from": "inputs.x", "to": "e_twice.b" },
    { "from": "e_twice.out", "to": "outputs.twice" },
    { "from": "e_twice.out", "to": "f_neg.x" }, { "from": "f_neg.out", "to": "outputs.neg" },
    { "from": "inputs.x", "to": "g_inv.in" },
    { "from": "g_inv.out", "to": "h_scaled.a" }, { "from": "inputs.x", "to": "h_scaled.b" },
    { "from": "h_scaled.out", "to": "outputs.scaled" }
  ]
})";

std::shared_ptr<const Schedule> schedule() {
  static auto s = [] {
    Diagnostics diags;
    auto spec = load_diagram_text(kDiagram, "fused.diagram.json", diags);
    EXPECT_TRUE(spec) << format_diagnostics(diags);
    auto compiled = compile(*spec, standard_library(), diags);
    EXPECT_TRUE(compiled) << format_diagnostics(diags);
    return compiled;
  }();
  return s;
}

// Every output and unhandled fault of a run, one line each, in order.
std::vector<std::string> run(bool traced,
                             const std::vector<std::pair<std::string, double>>& posts) {
  Runtime runtime;
  InstanceId id = runtime.add(schedule(), "main");
  std::vector<std::string> log;
  runtime.on_output([&](InstanceId, const std::string& output, Instant at, const Value& v) {
    log.push_back(std::to_string(at.t) + " " + output + " " + v.str());
  });
  runtime.on_fault([&](InstanceId, const FaultRecord& f) {
    log.push_back(std::to_string(f.at.t) + " fault " + f.block + " " + f.code + " " + f.message);
  });
  StringTrace trace;
  if (traced) runtime.set_trace(&trace);
  runtime.start();
  Time t = 0;
  for (const auto& [input, value] : posts) {
    t += kMillisecond;
    runtime.post_input(id, input, t, Value(value));
  }
  runtime.run_until(t + kSecond);
  return log;
}

const std::vector<std::pair<std::string, double>> kPosts = {
    {"x", 4.0}, {"x", -1.0}, {"x", 0.0}, {"d", 2.0}, {"x", 9.0}, {"x", 1e200}, {"x", 2.25}};

TEST(FusedArithmetic, SameOutputsAndFaultsAsBlockByBlock) {
  auto fused = run(false, kPosts);
  auto ordinary = run(true, kPosts);
  EXPECT_EQ(fused, ordinary);
}

// The expected values come from the equations, not from a run.
TEST(FusedArithmetic, FiresWhatTheFiringRulesSay) {
  auto log = run(false, {{"x", 4.0}, {"x", -1.0}, {"x", 0.0}, {"d", 2.0}});
  auto has = [&](const std::string& line) {
    return std::find(log.begin(), log.end(), line) != log.end();
  };
  std::string t1 = std::to_string(kMillisecond);
  EXPECT_TRUE(has(t1 + " ratio " + Value(std::sqrt(4.0) / 4.0).str()));
  EXPECT_TRUE(has(t1 + " twice " + Value((4.0 + 4.0) * 4.0).str()));
  EXPECT_TRUE(has(t1 + " neg " + Value(-(4.0 + 4.0) * 4.0).str()));
  EXPECT_TRUE(has(t1 + " scaled " + Value((1.0 / 4.0) * 4.0).str()));
  // sqrt(-1): a_root raises math.domain (unhandled), so b_ratio does not fire at all.
  std::string t2 = std::to_string(2 * kMillisecond);
  int domain = 0;
  for (const auto& line : log) {
    if (line.rfind(t2 + " fault a_root math.domain", 0) == 0) ++domain;
    EXPECT_NE(line.rfind(t2 + " ratio", 0), 0u) << line;
    EXPECT_NE(line.rfind(t2 + " problem", 0), 0u) << line;
  }
  EXPECT_EQ(domain, 1);
  EXPECT_TRUE(has(t2 + " twice " + Value((-1.0 + -1.0) * -1.0).str()));
  // 0 / 0: b_ratio's fault goes out on its wired error output, and no ratio.
  std::string t3 = std::to_string(3 * kMillisecond);
  bool problem = false;
  for (const auto& line : log) {
    problem |=
        line.rfind(t3 + " problem ", 0) == 0 && line.find("math.div_zero") != std::string::npos;
    EXPECT_NE(line.rfind(t3 + " ratio", 0), 0u) << line;
  }
  EXPECT_TRUE(problem);
  // 1 / 0 in g_inv: its fault is recorded, and h_scaled, missing an input, stays silent.
  int inverse = 0;
  for (const auto& line : log) {
    if (line.rfind(t3 + " fault g_inv math.div_zero", 0) == 0) ++inverse;
    EXPECT_NE(line.rfind(t3 + " scaled", 0), 0u) << line;
  }
  EXPECT_EQ(inverse, 1);
  // c_sum needs x's and d's messages in one wave; they are separate waves, so it never fires.
  for (const auto& line : log) EXPECT_EQ(line.find(" sum "), std::string::npos) << line;
}

TEST(FusedArithmetic, OverflowMidRunRaisesTheBlocksFault) {
  // (1e200 + 1e200) * 1e200 overflows in e_twice: the fault names it, f_neg stays silent.
  auto log = run(false, {{"x", 1e200}});
  int overflow = 0;
  for (const auto& line : log) {
    if (line.find("fault e_twice math.overflow") != std::string::npos) ++overflow;
    EXPECT_EQ(line.find(" neg "), std::string::npos) << line;
    EXPECT_EQ(line.find(" twice "), std::string::npos) << line;
  }
  EXPECT_EQ(overflow, 1);
  EXPECT_EQ(log, run(true, {{"x", 1e200}}));
}

TEST(FusedArithmetic, ConsecutiveKernelBlocksFormRuns) {
  const Schedule& s = *schedule();
  int x = s.find_input("x");
  ASSERT_GE(x, 0);
  size_t longest = 0;
  for (const WaveStep& step : s.waves[static_cast<size_t>(x)]) {
    if (step.run != kNoSlot) longest = std::max<size_t>(longest, s.runs[step.run].length);
  }
  // a_root, b_ratio, d_double, e_twice and f_neg sort together by path; c_sum has no step in
  // x's waves, since it also needs d.
  EXPECT_EQ(longest, 5u);
}

}  // namespace
}  // namespace formica
