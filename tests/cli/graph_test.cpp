// `formica graph`: the diagram drawn for people, on the shipped diagrams (docs/cli.md#graph).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/compile/diagram_dot.h"
#include "engine/load/loader.h"
#include "formica_process.h"
#include "support/paths.h"

#ifdef FORMICA_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

namespace formica {
namespace {

using testing::run_formica;
using testing::run_line;

const char* kLeader = "diagrams/leader.diagram.json";
const char* kFollower = "diagrams/follower.diagram.json";
const char* kWaypoint = "diagrams/examples/waypoint.diagram.json";

DiagramSpec load(const std::string& relative) {
  Diagnostics diags;
  auto spec = load_diagram_file((testing::source_dir() / relative).string(), diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << relative << "\n" << format_diagnostics(diags);
  return spec ? *spec : DiagramSpec{};
}

// Every block of the diagram and of its sub-diagrams, by its node name ("me/gps"), and the
// sub-diagram blocks among them.
struct Drawn {
  std::vector<std::string> blocks;  // plain blocks: one node each
  std::vector<std::string> subs;    // sub-diagram blocks: one cluster each
};
void walk(const DiagramSpec& spec, const std::string& prefix, Drawn& drawn) {
  for (const auto& b : spec.blocks) {
    if (standard_library().find(b.type)) {
      drawn.blocks.push_back(prefix + b.id);
      continue;
    }
    drawn.subs.push_back(prefix + b.id);
    Diagnostics diags;
    auto sub = load_diagram_file(find_sub_diagram_file(b.type, spec.file), diags);
    ASSERT_TRUE(sub) << b.type;
    walk(*sub, prefix + b.id + "/", drawn);
  }
}
Drawn drawn_of(const std::string& relative) {
  Drawn d;
  walk(load(relative), "", d);
  return d;
}

std::string dot_of(const std::string& file) {
  auto r = run_formica({"graph", file, "--format", "dot"});
  EXPECT_EQ(r.code, 0) << r.err;
  return r.out;
}

// The attributes of the edge `from -> to`, or "" when there is none.
std::string edge(const std::string& dot, const std::string& from, const std::string& to) {
  const std::string head = from + " -> " + to + " [";
  size_t at = dot.find(head);
  if (at == std::string::npos) return {};
  return dot.substr(at + head.size(), dot.find('\n', at) - at - head.size());
}

std::string attribute(const std::string& attrs, const std::string& name) {
  const std::string key = name + "=\"";
  size_t at = attrs.find(key);
  if (at == std::string::npos) return {};
  at += key.size();
  return attrs.substr(at, attrs.find('"', at) - at);
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CliGraph, DotHasEveryBlockOfTheFilesPortsAndAClusterPerSubDiagram) {
  for (const char* file : {kLeader, kFollower, kWaypoint}) {
    SCOPED_TRACE(file);
    const std::string dot = dot_of(file);
    const Drawn drawn = drawn_of(file);
    for (const auto& b : drawn.blocks)
      EXPECT_NE(dot.find("\"" + b + "\" [label=<"), std::string::npos) << b;
    for (const auto& s : drawn.subs) {
      const std::string id = s.substr(s.rfind('/') + 1);
      EXPECT_NE(dot.find("label=<<B>" + id + "</B>"), std::string::npos) << s;
    }
    EXPECT_EQ(count(dot, "subgraph cluster_"), drawn.subs.size());
    // Every wire of the root file arrives at a named port or at a sub-diagram's interface.
    const DiagramSpec spec = load(file);
    for (const auto& w : spec.wires) {
      const bool from_sub = std::count(drawn.subs.begin(), drawn.subs.end(), w.from.block) > 0;
      const bool to_sub = std::count(drawn.subs.begin(), drawn.subs.end(), w.to.block) > 0;
      if (w.from.block != "inputs" && !from_sub) {
        EXPECT_NE(dot.find("PORT=\"o_" + w.from.port + "\""), std::string::npos) << w.from.port;
      }
      if (w.to.block != "outputs" && !to_sub) {
        EXPECT_NE(dot.find("PORT=\"i_" + w.to.port + "\""), std::string::npos) << w.to.port;
      }
    }
  }
}

TEST(CliGraph, TheDiagramsOwnInputsAndOutputsAreNodesOfTheirOwn) {
  const std::string dot = dot_of(kLeader);
  const DiagramSpec spec = load(kLeader);
  ASSERT_FALSE(spec.outputs.empty());
  std::string sink = "{ rank=sink;";
  for (const auto& o : spec.outputs) {
    const std::string node = "\"outputs." + o.name + "\"";
    EXPECT_NE(dot.find(node + " [shape=cds"), std::string::npos) << o.name;
    sink += " " + node + ";";
  }
  EXPECT_NE(dot.find(sink), std::string::npos);
  // Inside a sub-diagram's cluster, its interface: own_pose's input tick and output pose.
  EXPECT_NE(dot.find("\"me/inputs.tick\" [shape=cds"), std::string::npos);
  EXPECT_NE(dot.find("\"me/outputs.pose\" [shape=cds"), std::string::npos);
}

TEST(CliGraph, WiresAreColouredByTheTypeTheyCarry) {
  const std::string dot = dot_of(kLeader);
  // The types as the catalog and the sub-diagram file declare them.
  const Type tick = standard_library().find("flow.clock")->outputs[0].type;
  const Type pose = load("diagrams/parts/own_pose.diagram.json").outputs[0].type;
  ASSERT_NE(wire_style(tick).colour, wire_style(pose).colour);

  const std::string to_stick = edge(dot, "\"tick\":\"o_tick\":e", "\"stick\":\"i_read\":w");
  const std::string to_switch = edge(dot, "\"tick\":\"o_tick\":e", "\"switch\":\"i_tick\":w");
  const std::string to_broadcast = edge(dot, "\"me/outputs.pose\"", "\"broadcast/inputs.pose\"");
  ASSERT_FALSE(to_stick.empty() || to_switch.empty() || to_broadcast.empty()) << dot;
  EXPECT_EQ(attribute(to_stick, "color"), wire_style(tick).colour);
  EXPECT_EQ(attribute(to_switch, "color"), attribute(to_stick, "color"));
  EXPECT_EQ(attribute(to_broadcast, "color"), wire_style(pose).colour);

  // A field end: the field's type, and its name on the wire.
  const std::string alpha = edge(dot, "\"me/outputs.pose\"", "\"broadcast/inputs.alpha\"");
  const Type heading = *pose.fields()[static_cast<size_t>(pose.field_index("heading"))].type;
  EXPECT_EQ(attribute(alpha, "label"), "heading");
  EXPECT_EQ(attribute(alpha, "color"), wire_style(heading).colour);

  // The legend names the types used, in their colours.
  for (const Type& t : {tick, pose}) {
    EXPECT_NE(dot.find("<TD BGCOLOR=\"" + std::string(wire_style(t).colour) +
                       "\" WIDTH=\"28\" HEIGHT=\"4\" FIXEDSIZE=\"TRUE\"></TD><TD ALIGN=\"LEFT\">" +
                       std::string(wire_style(t).name) + "</TD>"),
              std::string::npos)
        << wire_style(t).name;
  }
}

TEST(CliGraph, NestedSubDiagramsAreNestedClusters) {
  const auto dir = testing::scratch_dir("graph-nested");
  std::ofstream(dir / "inner.diagram.json") << R"({"format": "formica-diagram/1", "name": "inner",
    "inputs": {"x": {"type": "number"}}, "outputs": {"y": {"type": "number"}},
    "blocks": [{"id": "twice", "type": "math.neg"}],
    "wires": [{"from": "inputs.x", "to": "twice.x"}, {"from": "twice.out", "to": "outputs.y"}]})";
  std::ofstream(dir / "middle.diagram.json") << R"({"format": "formica-diagram/1", "name": "middle",
    "inputs": {"x": {"type": "number"}}, "outputs": {"y": {"type": "number"}},
    "blocks": [{"id": "core", "type": "inner"}],
    "wires": [{"from": "inputs.x", "to": "core.x"}, {"from": "core.y", "to": "outputs.y"}]})";
  std::ofstream(dir / "outer.diagram.json") << R"({"format": "formica-diagram/1", "name": "outer",
    "outputs": {"y": {"type": "number"}},
    "blocks": [{"id": "tick", "type": "flow.clock"}, {"id": "mid", "type": "middle"}],
    "wires": [{"from": "tick.tick", "to": "mid.x"}, {"from": "mid.y", "to": "outputs.y"}]})";
  auto r = run_formica({"graph", (dir / "outer.diagram.json").string(), "--format", "dot"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count(r.out, "subgraph cluster_"), 2u);
  // The inner cluster opens inside the middle one: one indent deeper, before it closes.
  const size_t middle = r.out.find("\n  subgraph cluster_");
  const size_t inner = r.out.find("\n    subgraph cluster_");
  ASSERT_NE(inner, std::string::npos) << r.out;
  EXPECT_LT(middle, inner);
  EXPECT_NE(r.out.find("\"mid/core/twice\" [label=<"), std::string::npos);
  EXPECT_FALSE(edge(r.out, "\"mid/core/outputs.y\"", "\"mid/outputs.y\"").empty()) << r.out;
}

TEST(CliGraph, ADiagramWithErrorsIsDrawnAsFarAsItGoesAndFails) {
  const auto dir = testing::scratch_dir("graph-errors");
  std::ofstream(dir / "loop.diagram.json") << R"({"format": "formica-diagram/1", "name": "loop",
    "inputs": {"x": {"type": "number"}},
    "blocks": [{"id": "again", "type": "loop"}, {"id": "odd", "type": "no.such_block"}],
    "wires": [{"from": "inputs.x", "to": "again.x"}, {"from": "inputs.x", "to": "odd.in"}]})";
  auto r = run_formica({"graph", (dir / "loop.diagram.json").string(), "--format", "dot"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error[E060]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("note: again: uses itself; drawn closed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"again\" [label=<"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"odd\" [label=<"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PORT=\"i_in\""), std::string::npos);  // the port its wire names
}

TEST(CliGraph, LabelsAreEscapedAndLongValuesCut) {
  const auto dir = testing::scratch_dir("graph-escape");
  const std::string expression =
      "value < 1 && value > -1 ? \"in & out\" : \"far away from here, further than forty\"";
  std::ofstream(dir / "d.diagram.json") << R"({"format": "formica-diagram/1", "name": "d",
    "outputs": {"y": {"type": "string"}},
    "blocks": [{"id": "tick", "type": "flow.clock"},
      {"id": "say", "type": "flow.calculate", "params": {"expression": )"
                                        << nlohmann::json(expression).dump() << R"(}}],
    "wires": [{"from": "tick.tick", "to": "say.in"}, {"from": "say.out", "to": "outputs.y"}]})";
  auto r = run_formica({"graph", (dir / "d.diagram.json").string(), "--format", "dot"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string cut = shorten(expression, DiagramDotOptions{}.max_value_chars);
  EXPECT_LT(cut.size(), expression.size());
  EXPECT_TRUE(cut.ends_with("\u2026"));
  EXPECT_NE(r.out.find("expression = " + html_escape(cut)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("value &lt; 1 &amp;&amp; value &gt; -1 ? &quot;in &amp;"),
            std::string::npos);
  EXPECT_EQ(r.out.find("\"in & out\""), std::string::npos);
}

TEST(CliGraph, ShortenCountsCodePoints) {
  EXPECT_EQ(shorten("short", 40), "short");
  EXPECT_EQ(shorten("abcdef", 4), "abc\u2026");
  EXPECT_EQ(shorten("\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9", 4), "\u00e9\u00e9\u00e9\u2026");
  EXPECT_EQ(html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
}

#ifdef FORMICA_HAVE_PUGIXML
// The text of every <text> element of an SVG.
std::set<std::string> svg_texts(const pugi::xml_document& doc) {
  std::set<std::string> texts;
  for (auto t : doc.select_nodes("//*[local-name()='text']")) texts.insert(t.node().text().get());
  return texts;
}

TEST(CliGraph, SvgIsXmlWithEveryBlockIdAsText) {
  for (const char* file : {kLeader, kFollower, kWaypoint}) {
    SCOPED_TRACE(file);
    auto r = run_formica({"graph", file});  // svg by default
    ASSERT_EQ(r.code, 0) << r.err;
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(r.out.c_str())) << r.out.substr(0, 300);
    const auto texts = svg_texts(doc);
    const Drawn drawn = drawn_of(file);
    for (const auto* list : {&drawn.blocks, &drawn.subs}) {
      for (const auto& b : *list) EXPECT_TRUE(texts.count(b.substr(b.rfind('/') + 1))) << b;
    }
  }
}

// docs/img/leader.svg is made by the command (docs/cli.md#graph); Graphviz's output differs
// between its versions, so what is compared is what the picture shows: every block.
TEST(CliGraph, TheLeaderPictureInTheDocsShowsEveryBlockOfTheLeader) {
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((testing::source_dir() / "docs" / "img" / "leader.svg").c_str()));
  const auto texts = svg_texts(doc);
  const Drawn drawn = drawn_of(kLeader);
  for (const auto* list : {&drawn.blocks, &drawn.subs}) {
    for (const auto& b : *list) {
      EXPECT_TRUE(texts.count(b.substr(b.rfind('/') + 1)))
          << b << ": regenerate with build/cli/formica graph " << kLeader
          << " --out docs/img/leader.svg";
    }
  }
}

// The centre of each node of an SVG by its title, from the corners of its shapes.
std::map<std::string, std::pair<double, double>> node_centres(const pugi::xml_document& doc) {
  std::map<std::string, std::pair<double, double>> centres;
  for (auto g : doc.select_nodes("//*[local-name()='g'][@class='node']")) {
    double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
    for (auto shape : g.node().select_nodes(".//*[local-name()='polygon']")) {
      std::istringstream points(shape.node().attribute("points").value());
      double x = 0, y = 0;
      char comma = 0;
      while (points >> x >> comma >> y) {
        min_x = std::min(min_x, x), max_x = std::max(max_x, x);
        min_y = std::min(min_y, y), max_y = std::max(max_y, y);
      }
    }
    const std::string title = g.node().child("title").text().get();
    if (min_x <= max_x) centres[title] = {(min_x + max_x) / 2, (min_y + max_y) / 2};
  }
  return centres;
}

TEST(CliGraph, ViewLayoutPutsBlocksAtTheirViewPositions) {
  auto r = run_formica({"graph", kLeader, "--layout", "view", "--format", "svg"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // every block of the leader has a view position
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(r.out.c_str()));
  const auto centres = node_centres(doc);
  const DiagramSpec spec = load(kLeader);
  ASSERT_GE(spec.view.size(), 2u);
  // The picture is the view scaled and moved: one scale for both axes, y down in both.
  const auto& [a, a_view] = *spec.view.begin();
  const auto& [b, b_view] = *std::prev(spec.view.end());
  ASSERT_TRUE(centres.count(a) && centres.count(b) && a_view.first != b_view.first);
  const double scale = (centres.at(b).first - centres.at(a).first) / (b_view.first - a_view.first);
  EXPECT_GT(scale, 0.5);
  for (const auto& [id, xy] : spec.view) {
    ASSERT_TRUE(centres.count(id)) << id;
    EXPECT_NEAR(centres.at(id).first - centres.at(a).first, scale * (xy.first - a_view.first), 2)
        << id;
    EXPECT_NEAR(centres.at(id).second - centres.at(a).second, scale * (xy.second - a_view.second),
                2)
        << id;
  }
}
#endif

TEST(CliGraph, ViewLayoutPlacesBlocksWithoutAPositionBelowAndSaysSo) {
  const auto dir = testing::scratch_dir("graph-view");
  std::ofstream(dir / "d.diagram.json") << R"({"format": "formica-diagram/1", "name": "d",
    "outputs": {"y": {"type": "number"}},
    "blocks": [{"id": "tick", "type": "flow.clock"}, {"id": "half", "type": "math.neg"},
               {"id": "lost", "type": "math.neg"}],
    "wires": [{"from": "tick.tick", "to": "half.x"}, {"from": "half.out", "to": "lost.x"},
              {"from": "lost.out", "to": "outputs.y"}],
    "view": {"tick": [0, 0], "half": [200, 0]}})";
  auto r = run_formica(
      {"graph", (dir / "d.diagram.json").string(), "--layout", "view", "--format", "dot"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("1 block has no view position, placed in a row below the others: lost"),
            std::string::npos)
      << r.err;
  auto pos = [&](const std::string& node) {
    const std::string attrs = r.out.substr(r.out.find("\"" + node + "\" [label="));
    std::istringstream xy(attribute(attrs.substr(0, attrs.find('\n')), "pos"));
    double x = 0, y = 0;
    char comma = 0;
    xy >> x >> comma >> y;
    return std::pair{x, y};
  };
  EXPECT_LT(pos("tick").first, pos("half").first);
  EXPECT_EQ(pos("tick").second, pos("half").second);
  EXPECT_LT(pos("lost").second, pos("tick").second);  // below: DOT's y grows upwards
}

TEST(CliGraph, PngStartsWithThePngSignature) {
  const std::string signature = "\x89PNG\r\n\x1a\n";
  const auto dir = testing::scratch_dir("graph-png");
  const std::string path = (dir / "leader.png").string();
  auto r = run_formica({"graph", kLeader, "--out", path});  // png by the name
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(testing::read_text(path).substr(0, 8), signature);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  auto to_stdout = run_formica({"graph", kWaypoint, "--format", "png"});
  ASSERT_EQ(to_stdout.code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out.substr(0, 8), signature);
}

TEST(CliGraph, TheFormatFollowsTheOutFileUnlessGiven) {
  auto format = [](std::string given, std::string out) {
    cli::GraphOptions o;
    o.format = std::move(given);
    o.out = std::move(out);
    return cli::graph_format(o);
  };
  EXPECT_EQ(format("", "a.png"), "png");
  EXPECT_EQ(format("", "a.gv"), "dot");
  EXPECT_EQ(format("", "a.dot"), "dot");
  EXPECT_EQ(format("", "a.svg"), "svg");
  EXPECT_EQ(format("", ""), "svg");
  EXPECT_EQ(format("dot", "a.png"), "dot");
}

TEST(CliGraph, AMissingFileFailsABadValueIsBadUsage) {
  auto missing = run_formica({"graph", "diagrams/nope.diagram.json"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.diagram.json"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.out, "");
  auto format = run_formica({"graph", kLeader, "--format", "jpg"});
  EXPECT_EQ(format.code, 2);
  EXPECT_NE(format.err.find("bad value for --format: 'jpg' is not one of svg, png, dot"),
            std::string::npos)
      << format.err;
  auto layout = run_formica({"graph", kLeader, "--layout", "circo"});
  EXPECT_EQ(layout.code, 2);
  EXPECT_NE(layout.err.find("--layout"), std::string::npos) << layout.err;
  EXPECT_EQ(run_formica({"graph"}).code, 2);
}

TEST(CliGraph, WithoutGraphvizItSaysWhatToInstall) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  const std::string file = (testing::source_dir() / kLeader).string();
  ::setenv("PATH", "/nonexistent-formica-test", 1);
  auto svg = run_line({"graph", file, "--format", "svg"});
  auto dot = run_line({"graph", file, "--format", "dot"});
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(svg.code, 1);
  EXPECT_EQ(svg.err, "formica graph needs Graphviz's dot program: apt-get install graphviz\n");
  EXPECT_EQ(svg.out, "");
  EXPECT_EQ(dot.code, 0) << dot.err;  // DOT needs no Graphviz
  EXPECT_TRUE(dot.out.starts_with("digraph \"leader\""));
}

}  // namespace
}  // namespace formica
