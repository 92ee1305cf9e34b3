// trajectory.svg (sim/trajectory_svg.cpp): valid XML with axes in metres, a legend entry a
// robot, and a marker for every formation switch, collision, fault and killed robot; still
// readable with 64 robots (docs/runs.md, "The picture").
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#ifdef FORMICA_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

#include "blocks/library.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

#ifdef FORMICA_HAVE_PUGIXML

struct Picture {
  pugi::xml_document doc;
  size_t count(const char* cls) const {
    return doc.select_nodes(("//*[@class='" + std::string(cls) + "']").c_str()).size();
  }
  std::vector<std::string> texts(const char* cls) const {
    std::vector<std::string> out;
    for (auto n : doc.select_nodes(("//*[@class='" + std::string(cls) + "']").c_str())) {
      out.push_back(n.node().child_value());
    }
    return out;
  }
};

// The picture, parsed; a test failure when it is not XML.
void parse(const std::string& svg, Picture& p) {
  auto result = p.doc.load_string(svg.c_str());
  ASSERT_TRUE(result) << result.description() << "\n" << svg.substr(0, 2000);
  ASSERT_STREQ(p.doc.document_element().name(), "svg");
}

struct Recorded {
  MemorySink memory;
  TrajectorySvgSink picture;
};

// `name` is a scenario of diagrams/scenarios/, or a path from diagrams/ when `folder` is "".
void run_scenario(const char* name, Recorded& run, const char* folder = "scenarios") {
  Diagnostics diags;
  auto spec = load_scenario_file(
      (formica::testing::source_dir() / "diagrams" / folder / name).string(), diags);
  ASSERT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  ScenarioRunner runner(*spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  runner.add_sink(run.memory);
  runner.add_sink(run.picture);
  runner.run();
  runner.finish();
}

size_t events_of(const MemorySink& m, const char* kind) {
  size_t n = 0;
  for (const auto& e : m.events) n += e.kind() == kind;
  return n;
}

TEST(TrajectorySvg, ThePaperRunHasAxesInMetresALegendAndAMarkerPerFormationSwitch) {
  Recorded run;
  run_scenario("paper.scenario.json", run);
  ASSERT_TRUE(run.memory.final_summary);
  Picture p;
  parse(run.picture.svg(), p);
  std::vector<std::string> names;
  for (const auto& r : run.memory.header.robots) names.push_back(r.name);
  EXPECT_EQ(p.texts("legend-entry"), names);
  auto ticks = p.texts("tick");
  EXPECT_GE(ticks.size(), 4u);
  for (const auto& t : ticks) {
    size_t used = 0;
    std::stod(t, &used);
    EXPECT_EQ(used, t.size()) << "tick label '" << t << "' is not a number of metres";
  }
  EXPECT_EQ(p.count("scale-bar"), 1u);
  const size_t switches = run.memory.final_summary->formation_switches.size();
  EXPECT_GT(switches, 4u);  // square, then line and back: every robot switches
  EXPECT_EQ(p.count("mark-switch"), switches);
  EXPECT_EQ(p.count("mark-collision"), static_cast<size_t>(run.memory.final_summary->collisions));
}

// The picture's one title line, for a run of the scenario at `path` from diagrams/.
std::string title_of(const char* path, size_t robots) {
  Recorded run;
  run_scenario(path, run, "");
  EXPECT_EQ(run.memory.header.robots.size(), robots) << path;
  Picture p;
  parse(run.picture.svg(), p);
  const auto titles = p.texts("title");
  EXPECT_EQ(titles.size(), 1u) << path;
  return titles.empty() ? std::string() : titles[0];
}

TEST(TrajectorySvg, TheTitleCountsTheRobotsInGoodEnglish) {
  const std::string many = title_of("scenarios/paper.scenario.json", 4);
  EXPECT_NE(many.find(": 4 robots, "), std::string::npos) << many;
  EXPECT_NE(many.find("; robots drawn every "), std::string::npos) << many;
  EXPECT_NE(many.find(" and where they ended"), std::string::npos) << many;
  const std::string single =
      title_of("tutorials/01-drive-straight/drive-straight.scenario.json", 1);
  EXPECT_NE(single.find(": 1 robot, "), std::string::npos) << single;
  EXPECT_NE(single.find("; the robot drawn every "), std::string::npos) << single;
  EXPECT_NE(single.find(" and where it ended"), std::string::npos) << single;
}

TEST(TrajectorySvg, AKilledRobotIsMarkedWhereItStopped) {
  Recorded run;
  run_scenario("failure.scenario.json", run);
  Picture p;
  parse(run.picture.svg(), p);
  ASSERT_EQ(events_of(run.memory, "robot_killed"), 1u);
  EXPECT_EQ(p.count("mark-killed"), 1u);
  // Where f2 ended (its solid body, centred where the rotation turns it), for it stands
  // still once killed: within a chassis length of the mark.
  auto mark = p.doc.select_node("//*[@class='mark-killed']").node();
  const double half = mark.attribute("width").as_double() / 2;
  const double mx = mark.attribute("x").as_double() + half;
  const double mz = mark.attribute("y").as_double() + half;
  auto end = p.doc.select_node("//*[local-name()='rect'][@fill='purple'][@stroke='#222']").node();
  ASSERT_TRUE(end);
  std::string rotate = end.attribute("transform").value();  // rotate(deg cx cy)
  double deg = 0, cx = 0, cz = 0;
  ASSERT_EQ(std::sscanf(rotate.c_str(), "rotate(%lf %lf %lf)", &deg, &cx, &cz), 3) << rotate;
  EXPECT_NEAR(mx, cx, 0.5 * run.picture.scale());
  EXPECT_NEAR(mz, cz, 0.5 * run.picture.scale());
}

// Rows for robots going straight up their own lane, `spacing` m apart in rows of 8, and the
// events given, to the sink.
void feed(TrajectorySvgSink& picture, size_t robots, const std::vector<RunEvent>& events,
          double spacing = 1.5) {
  RunHeader h;
  h.scenario = "synthetic <&>";
  h.duration = from_seconds(20);
  for (size_t i = 0; i < robots; ++i) {
    h.robots.push_back(
        {"robot" + std::to_string(i), "hsl(" + std::to_string(i * 37 % 360) + ", 70%, 45%)"});
  }
  picture.begin(h);
  size_t next_event = 0;
  for (int k = 0; k <= 200; ++k) {
    const Time t = k * 100 * kMillisecond;
    while (next_event < events.size() && events[next_event].t <= t) {
      picture.event(events[next_event++]);
    }
    for (size_t i = 0; i < robots; ++i) {
      TrajectoryRow row;
      row.t = t;
      row.robot = static_cast<int>(i);
      row.pose = {spacing * static_cast<double>(i % 8),
                  spacing * static_cast<double>(i / 8) + 0.01 * k, 0};
      picture.row(row);
    }
  }
  RunSummary s;
  s.duration = 20;
  picture.summary(s);
}

RunEvent event(double t, nlohmann::ordered_json json) {
  json["t"] = t;
  return RunEvent{from_seconds(t), json};
}

TEST(TrajectorySvg, MarksEveryCollisionAndFaultAndEscapesNames) {
  TrajectorySvgSink picture;
  feed(picture, 3,
       {event(2, {{"kind", "collision"},
                  {"robot", "robot0"},
                  {"with", "robot1"},
                  {"x", 0.7},
                  {"z", 0.1}}),
        event(2, {{"kind", "collision"},
                  {"robot", "robot1"},
                  {"with", "robot0"},
                  {"x", 0.7},
                  {"z", 0.1}}),
        event(5, {{"kind", "fault"}, {"robot", "robot2"}, {"block", "drive"}, {"code", "F1"}}),
        event(6, {{"kind", "drive_fault"}, {"robot", "robot1"}, {"fault", "power"}}),
        event(7, {{"kind", "world"}, {"event", "laser_fail"}, {"target", "robot0"}}),
        event(8, {{"kind", "bumper_pressed"}, {"robot", "robot0"}, {"segment", 2}})});
  Picture p;
  parse(picture.svg(), p);
  EXPECT_EQ(p.count("mark-collision"), 2u);
  EXPECT_EQ(p.count("mark-fault"), 3u);  // a bumper press is no fault
  EXPECT_EQ(p.count("mark-switch"), 0u);
  EXPECT_EQ(p.count("legend-entry"), 3u);
}

TEST(TrajectorySvg, SixtyFourRobotsGetALegendInColumnsBesideThePlotAndFewerBodies) {
  TrajectorySvgSink picture;
  std::vector<RunEvent> switches;
  for (int i = 0; i < 64; ++i) {
    switches.push_back(event(10, {{"kind", "formation"},
                                  {"robot", "robot" + std::to_string(i)},
                                  {"formation", "line"},
                                  {"from", "square"}}));
  }
  feed(picture, 64, switches, 0.5);  // 20 px apart: no room for a label each
  const std::string svg = picture.svg();
  Picture p;
  parse(svg, p);
  auto entries = p.doc.select_nodes("//*[@class='legend-entry']");
  ASSERT_EQ(entries.size(), 64u);
  std::set<std::string> names;
  std::set<double> columns;
  for (auto e : entries) {
    names.insert(e.node().child_value());
    columns.insert(e.node().attribute("x").as_double());
  }
  EXPECT_EQ(names.size(), 64u);
  EXPECT_GE(columns.size(), 2u);
  EXPECT_EQ(p.count("mark-switch"), 64u);
  // 64 labels "line" at once would be a smear: only those with room are written.
  size_t labels = 0;
  for (auto t : p.doc.select_nodes("//*[@class='markers']/*[local-name()='text']")) {
    labels += std::string(t.node().child_value()) == "line";
  }
  EXPECT_GE(labels, 1u);
  EXPECT_LT(labels, 64u);
  // Drawn every 5 s a robot would be 5 bodies each and the end; thinned, fewer.
  size_t bodies = 0;
  for (size_t at = svg.find("fill-opacity"); at != std::string::npos;
       at = svg.find("fill-opacity", at + 1)) {
    ++bodies;
  }
  EXPECT_LT(bodies, 64u * 5u);
  EXPECT_GE(bodies, 64u);
}

#else
TEST(TrajectorySvg, NeedsPugixml) {
  GTEST_SKIP() << "built without pugixml";
}
#endif

}  // namespace
}  // namespace formica::sim
