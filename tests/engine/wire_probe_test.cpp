// Wires named as an author writes them (engine/compile/wire_probe.h), read from a running
// instance (engine/run/wire_values.h), and the diagram view the studio draws
// (engine/compile/diagram_view.h). The trace is the reference: what a wire reads after a
// wave is what the trace says its port emitted in that wave.
#include "engine/compile/wire_probe.h"

#include <gtest/gtest.h>

#include <vector>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/compile/diagram_view.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"
#include "engine/run/wire_values.h"
#include "support/paths.h"

namespace formica {
namespace {

// offset adds k through a sub-diagram with a reply; pose_relay passes a pose through two
// removed boundaries and names a field inside; dbl and sq are a fused run.
const char* kDiagram = R"({
  "format": "formica-diagram/1", "name": "probed",
  "inputs": { "x": { "type": "number" }, "p": { "type": "pose" } },
  "outputs": { "y": { "type": "number" }, "h": { "type": "number" },
               "hx": { "type": "number" }, "cube": { "type": "number" } },
  "blocks": [
    { "id": "a", "type": "offset", "params": { "k": 1 } },
    { "id": "relay", "type": "pose_relay" },
    { "id": "dbl", "type": "math.add" },
    { "id": "sq", "type": "math.mul" }
  ],
  "wires": [
    { "from": "inputs.x", "to": "a.x" }, { "from": "a.y", "to": "outputs.y" },
    { "from": "inputs.p", "to": "relay.self" },
    { "from": "relay.heading", "to": "outputs.h" },
    { "from": "relay.pose.x", "to": "outputs.hx" },
    { "from": "inputs.x", "to": "dbl.a" }, { "from": "inputs.x", "to": "dbl.b" },
    { "from": "dbl.out", "to": "sq.a" }, { "from": "inputs.x", "to": "sq.b" },
    { "from": "sq.out", "to": "outputs.cube" }
  ]
})";

std::shared_ptr<const Schedule> probed() {
  static auto s = [] {
    Diagnostics diags;
    const std::string file = (testing::data_dir() / "sub" / "probed.diagram.json").string();
    auto spec = load_diagram_text(kDiagram, file, diags);
    EXPECT_TRUE(spec) << format_diagnostics(diags);
    auto compiled = spec ? compile(*spec, standard_library(), diags) : nullptr;
    EXPECT_TRUE(compiled) << format_diagnostics(diags);
    return compiled;
  }();
  return s;
}

WireProbe must_find(const Schedule& s, std::string_view name) {
  auto p = find_wire(s, name);
  EXPECT_TRUE(p) << name << ": " << unknown_wire_message(s, name);
  return p ? *p : WireProbe{};
}

TEST(FindWire, NamesBlocksInsideSubDiagramsAndTheirBoundaries) {
  const Schedule& s = *probed();
  EXPECT_EQ(must_find(s, "a/sum.out").type, Type::number());
  EXPECT_EQ(must_find(s, "a.y").type, Type::number()) << "a sub-diagram block's output";
  EXPECT_EQ(must_find(s, "a/inputs.x").slot, must_find(s, "inputs.x").slot)
      << "a removed sub-diagram input reads what feeds it";
  EXPECT_EQ(must_find(s, "relay.pose").slot, must_find(s, "inputs.p").slot)
      << "through two removed boundaries";
  EXPECT_EQ(must_find(s, "relay.pose").type, Type::pose());
  const WireProbe heading = must_find(s, "relay/inputs.self.heading");
  EXPECT_EQ(heading.type, Type::number());
  EXPECT_EQ(heading.fields.size(), 1u);
  EXPECT_EQ(must_find(s, "relay.pose.x").type, Type::number());
  const WireProbe field_node = must_find(s, "relay.pose.x.out");
  EXPECT_TRUE(field_node.fields.empty()) << "the trace's name of the field node is its own slot";
  EXPECT_EQ(field_node.type, Type::number());
  EXPECT_EQ(must_find(s, "inputs.x.out").slot, must_find(s, "inputs.x").slot);
  EXPECT_EQ(must_find(s, "dbl.out").type, Type::number());
}

TEST(FindWire, UnknownNamesAreNothing) {
  const Schedule& s = *probed();
  for (const char* name : {"a.z", "nope.out", "relay.pose.q", "dbl", "", "dbl.out.x", "outputs.y",
                           "a/nope.out", ".out", "dbl..out"}) {
    EXPECT_FALSE(find_wire(s, name)) << name;
  }
  const std::string message = unknown_wire_message(s, "dbl.otu");
  EXPECT_NE(message.find("'dbl.otu'"), std::string::npos) << message;
  EXPECT_NE(message.find("'probed'"), std::string::npos) << message;
  EXPECT_NE(message.find("dbl.out"), std::string::npos) << "did you mean: " << message;
}

TEST(ListWires, EveryNameResolvesToItsType) {
  Diagnostics diags;
  auto s = compile_file((testing::source_dir() / "diagrams" / "leader.diagram.json").string(),
                        standard_library(), diags);
  ASSERT_TRUE(s) << format_diagnostics(diags);
  bool alias = false, inner = false;
  for (const auto& w : list_wires(*s)) {
    const WireProbe p = must_find(*s, w.name);
    EXPECT_EQ(p.type, w.type) << w.name;
    alias |= w.name == "look.ahead";
    inner |= w.name == "look/corridor.ahead";
  }
  EXPECT_TRUE(alias) << "the sub-diagram block's output, as the leader's wires name it";
  EXPECT_TRUE(inner) << "the block inside the sub-diagram";
}

// Every record of the trace, kept.
struct Emission {
  uint64_t wave;
  std::string block;
  std::string port;
  Value value;
};
struct Recorder : TraceSink {
  std::vector<Emission> all;
  void record(const TraceRecord& r) override { all.push_back({r.wave, r.block, r.port, r.value}); }
};

// Posts x = 1, 2, ... and poses, one wave each.
void post_inputs(Runtime& rt, InstanceId id) {
  rt.start();
  for (int i = 1; i <= 6; ++i) {
    rt.post_input(id, "x", i * kMillisecond, Value(0.5 * i - 1.0));
    if (i % 2 == 0) rt.post_input(id, "p", i * kMillisecond, Value::pose(i, -i, 0.1 * i));
  }
}

TEST(WireValues, AfterEachWaveAreWhatTheTraceSaysTheWaveEmitted) {
  auto s = probed();
  Runtime rt;
  Recorder trace;
  rt.set_trace(&trace);
  const InstanceId id = rt.add(s, "main");
  const auto wires = list_wires(*s);
  for (const auto& w : wires) EXPECT_FALSE(wire_has_value(rt.instance(id), must_find(*s, w.name)));
  post_inputs(rt, id);
  int waves = 0;
  while (rt.step()) {
    ++waves;
    const InstanceState& inst = rt.instance(id);
    for (const auto& w : wires) {
      const Emission* e = nullptr;
      for (const auto& r : trace.all) {
        if (r.wave == rt.waves() && r.block == w.block && r.port == w.port) e = &r;
      }
      const WireProbe p = must_find(*s, w.name);
      EXPECT_EQ(wire_emitted(inst, p), e != nullptr) << w.name << " in wave " << waves;
      if (!e) continue;
      ASSERT_NE(wire_value(inst, p), nullptr) << w.name;
      EXPECT_EQ(*wire_value(inst, p), e->value) << w.name << " in wave " << waves;
      EXPECT_EQ(wire_value_json(inst, p), value_to_json(e->value)) << w.name;
    }
  }
  EXPECT_EQ(waves, 9);
  // A value stays until its port emits again: the last pose's heading, after x's waves.
  const WireProbe heading = must_find(*s, "relay/inputs.self.heading");
  EXPECT_FALSE(wire_emitted(rt.instance(id), heading));
  EXPECT_EQ(*wire_value(rt.instance(id), heading), Value(0.1 * 6));
}

TEST(WireValues, FusedRunsWriteTheSlotsTheOrdinaryPathWrites) {
  auto s = probed();
  ASSERT_FALSE(s->runs.empty()) << "dbl and sq should be a fused run";
  Runtime traced, fused;
  Recorder trace;
  traced.set_trace(&trace);  // a traced wave takes the ordinary path
  const InstanceId a = traced.add(s, "main");
  const InstanceId b = fused.add(s, "main");
  post_inputs(traced, a);
  post_inputs(fused, b);
  while (traced.step()) {
    ASSERT_TRUE(fused.step());
    for (const auto& w : list_wires(*s)) {
      const WireProbe p = must_find(*s, w.name);
      EXPECT_EQ(wire_emitted(fused.instance(b), p), wire_emitted(traced.instance(a), p)) << w.name;
      EXPECT_EQ(wire_value_json(fused.instance(b), p), wire_value_json(traced.instance(a), p))
          << w.name;
    }
  }
  EXPECT_TRUE(wire_emitted(fused.instance(b), must_find(*s, "sq.out")));
}

TEST(DiagramView, LeaderShowsItsSubDiagramsAndAProbeOnEveryWire) {
  const std::string file = (testing::source_dir() / "diagrams" / "leader.diagram.json").string();
  Diagnostics diags;
  auto spec = load_diagram_file(file, diags);
  ASSERT_TRUE(spec) << format_diagnostics(diags);
  auto s = compile(*spec, standard_library(), diags);
  ASSERT_TRUE(s) << format_diagnostics(diags);
  const auto view = diagram_view_json(*spec, standard_library(), s.get());
  EXPECT_EQ(view["name"], spec->name);
  ASSERT_EQ(view["blocks"].size(), spec->blocks.size());
  ASSERT_EQ(view["wires"].size(), spec->wires.size());
  const nlohmann::ordered_json* look = nullptr;
  for (const auto& b : view["blocks"]) {
    if (b["id"] == "look") look = &b;
    auto at = spec->view.find(b["id"].get<std::string>());
    if (at != spec->view.end()) {
      EXPECT_EQ(b["position"][0], at->second.first) << b["id"];
    }
  }
  ASSERT_NE(look, nullptr);
  ASSERT_TRUE(look->contains("diagram")) << look->dump();
  EXPECT_EQ((*look)["diagram"]["name"], "obstacle_detector");
  int probes = 0;
  auto check = [&](const nlohmann::ordered_json& d, auto&& self) -> void {
    for (const auto& w : d["wires"]) {
      ASSERT_TRUE(w["probe"].is_string()) << w.dump();
      auto p = find_wire(*s, w["probe"].get<std::string>());
      ASSERT_TRUE(p) << w.dump();
      EXPECT_EQ(p->type.short_str(), w["type"]) << w.dump();
      ++probes;
    }
    for (const auto& b : d["blocks"]) {
      if (b.contains("diagram")) self(b["diagram"], self);
    }
  };
  check(view, check);
  EXPECT_GT(probes, static_cast<int>(spec->wires.size()));
  bool ahead = false, inner = false;
  for (const auto& w : view["wires"]) ahead |= w["probe"] == "look.ahead";
  for (const auto& w : (*look)["diagram"]["wires"]) inner |= w["probe"] == "look/corridor.ahead";
  EXPECT_TRUE(ahead && inner) << view.dump(1);
}

}  // namespace
}  // namespace formica
