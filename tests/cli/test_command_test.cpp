// `formica test FILE...` end to end, through the program itself: a shipped scenario passes
// and the report names each expectation with what was measured and its limit; a scenario
// that breaks one exits 1 and names it; a scenario with nothing to check fails and says so;
// --junit writes XML that parses; -j 2 prints the very bytes -j 1 does.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formica_process.h"

#ifdef FORMICA_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

namespace formica {
namespace {

namespace fs = std::filesystem;
using testing::Ran;

std::string path(const std::string& rel) {
  return (testing::source_dir() / rel).string();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The line that starts with `start`, or "" when there is none.
std::string line_starting(const std::string& text, const std::string& start) {
  for (const auto& l : lines_of(text)) {
    if (l.starts_with(start)) return l;
  }
  return "";
}

// waypoint.scenario.json, with r1's reach tightened to 0.1 mm, written to dir: the same run,
// so everything it measures is the same, but that bound cannot hold.
fs::path broken_waypoint(const fs::path& dir) {
  std::ifstream in(path("diagrams/scenarios/waypoint.scenario.json"));
  auto j = nlohmann::ordered_json::parse(in);
  for (auto& r : j["robots"]) r["diagram"] = path("diagrams/examples/waypoint.diagram.json");
  j["expect"]["reach"][0]["within"] = 0.0001;
  const fs::path file = dir / "broken-waypoint.scenario.json";
  std::ofstream(file) << j.dump(2);
  return file;
}

// One run of the shipped waypoint scenario and its broken twin, read by several tests.
struct WaypointRuns {
  Ran ran;
  fs::path broken;
  fs::path junit;
};

const WaypointRuns& waypoint_runs() {
  static const WaypointRuns runs = [] {
    WaypointRuns w;
    const fs::path dir = testing::scratch_dir("test-waypoint");
    w.broken = broken_waypoint(dir);
    w.junit = dir / "results.xml";
    w.ran = testing::run_formica({"test", "--junit", w.junit.string(),
                                  "diagrams/scenarios/waypoint.scenario.json", w.broken.string()});
    return w;
  }();
  return runs;
}

TEST(CliTest, AShippedScenarioPassesAndTheReportNamesEachExpectationWithItsValueAndLimit) {
  const std::string& out = waypoint_runs().ran.out;
  const auto l = lines_of(out);
  ASSERT_GE(l.size(), 5u) << out;
  EXPECT_EQ(l[0], "diagrams/scenarios/waypoint.scenario.json: scenario 'waypoint', 30 s simulated");
  EXPECT_EQ(l[1], "  ok   max_collisions: 0 <= 0");
  for (const char* reach : {"  ok   reach r1 (3, 4) within 0.1 m by 20 s: ",
                            "  ok   reach r2 (-4, -3) within 0.1 m by 20 s: "}) {
    const std::string line = line_starting(out, reach);
    ASSERT_FALSE(line.empty()) << reach << "\n" << out;
    EXPECT_TRUE(line.ends_with(" m <= 0.1 m")) << line;
    const double measured = std::stod(line.substr(std::string(reach).size()));
    EXPECT_GE(measured, 0.0);
    EXPECT_LE(measured, 0.1);
  }
  EXPECT_EQ(l[4], "  ok   max_faults: 0 <= 0");
}

TEST(CliTest, AScenarioThatBreaksAnExpectationExitsOneAndTheReportNamesIt) {
  const WaypointRuns& w = waypoint_runs();
  EXPECT_EQ(w.ran.code, 1) << w.ran.out << w.ran.err;
  const std::string out = w.ran.out;
  // The same run as the shipped file's: the broken bound fails on the same measured value.
  const std::string ok = line_starting(out, "  ok   reach r1 (3, 4) within 0.1 m by 20 s: ");
  ASSERT_FALSE(ok.empty()) << out;
  const std::string measured = ok.substr(ok.find(": ") + 2, ok.find(" m <=") - ok.find(": ") - 2);
  EXPECT_NE(out.find(w.broken.string() + ": scenario 'waypoint', 30 s simulated\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  FAIL reach r1 (3, 4) within 0.0001 m by 20 s: " + measured +
                     " m > 0.0001 m\n       the largest distance of r1 from (3, 4) in its rows "
                     "from 20 s on\n"),
            std::string::npos)
      << out;
  EXPECT_EQ(lines_of(out).back(), "7 passed, 1 failed");
}

TEST(CliTest, AScenarioWithNothingToCheckFailsAndSaysSo) {
  Ran r = testing::run_formica({"test", "diagrams/scenarios/wander.scenario.json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out,
            "diagrams/scenarios/wander.scenario.json: scenario 'wander', not run\n"
            "  FAIL expect: the scenario has no \"expect\" section, so there is nothing to check "
            "(docs/runs.md lists the keys)\n"
            "0 passed, 1 failed\n");
}

TEST(CliTest, ADiagramOrAFileThatDoesNotLoadIsAFailureNotASkip) {
  Ran r = testing::run_formica({"test", "diagrams/examples/counter.diagram.json",
                                "tests/data/bad-scenarios/E106-reach-unknown-robot.scenario.json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("  FAIL kind: a diagram has nothing to test on its own"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("error[E106]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  FAIL load: the scenario does not load"), std::string::npos) << r.out;
  EXPECT_EQ(lines_of(r.out).back(), "0 passed, 2 failed");
}

// A batch ends with what failed, a line each, before the counts: what to look at after 500.
TEST(CliTest, ManyFilesEndWithTheFailuresAgainBeforeTheCounts) {
  const WaypointRuns& w = waypoint_runs();
  const auto lines = lines_of(w.ran.out);
  ASSERT_GE(lines.size(), 3u) << w.ran.out;
  EXPECT_EQ(lines[lines.size() - 3], "failed in 1 of 2 files:") << w.ran.out;
  EXPECT_TRUE(lines[lines.size() - 2].starts_with("  " + w.broken.string() +
                                                  ": reach r1 (3, 4) within 0.0001 m by 20 s: "))
      << w.ran.out;
  EXPECT_TRUE(lines[lines.size() - 2].ends_with(" m > 0.0001 m")) << w.ran.out;
  // One file, or no failure: nothing is repeated.
  Ran one = testing::run_formica({"test", "diagrams/scenarios/wander.scenario.json"});
  EXPECT_EQ(one.out.find("failed in"), std::string::npos) << one.out;
  Ran good = testing::run_formica(
      {"test", "tests/data/rules/join.cases.json", "tests/data/rules/join.cases.json"});
  EXPECT_EQ(good.code, 0) << good.out;
  EXPECT_EQ(good.out.find("failed in"), std::string::npos) << good.out;
}

TEST(CliTest, JunitHasASuitePerFileAndACasePerCheckWithItsFailure) {
  const WaypointRuns& w = waypoint_runs();
  ASSERT_TRUE(fs::exists(w.junit));
  EXPECT_FALSE(fs::exists(w.junit.string() + ".tmp"));
#ifdef FORMICA_HAVE_PUGIXML
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(w.junit.c_str())) << testing::read_text(w.junit);
  pugi::xml_node root = doc.child("testsuites");
  EXPECT_EQ(root.attribute("tests").as_int(), 8);
  EXPECT_EQ(root.attribute("failures").as_int(), 1);
  EXPECT_EQ(root.attribute("errors").as_int(), 0);
  EXPECT_GT(root.attribute("time").as_double(), 0.0);
  std::vector<std::string> suites;
  for (pugi::xml_node s : root.children("testsuite")) {
    suites.push_back(s.attribute("name").value());
    EXPECT_EQ(s.attribute("tests").as_int(), 4);
    EXPECT_GT(s.attribute("time").as_double(), 0.0);
    for (pugi::xml_node c : s.children("testcase")) {
      EXPECT_FALSE(c.attribute("time").empty());
      EXPECT_EQ(std::string(c.attribute("classname").value()), suites.back());
    }
  }
  EXPECT_EQ(suites, (std::vector<std::string>{"diagrams/scenarios/waypoint.scenario.json",
                                              w.broken.string()}));
  pugi::xml_node failure =
      root.find_node([](pugi::xml_node n) { return std::string(n.name()) == "failure"; });
  ASSERT_TRUE(failure);
  EXPECT_EQ(std::string(failure.parent().attribute("name").value()),
            "reach r1 (3, 4) within 0.0001 m by 20 s");
  EXPECT_TRUE(std::string(failure.attribute("message").value()).ends_with(" m > 0.0001 m"));
#else
  GTEST_SKIP() << "pugixml not found at configure time";
#endif
}

TEST(CliTest, TwoJobsPrintTheSameBytesAsOneAtATime) {
  // The slowest first, so that with two jobs the second file finishes before the first.
  const std::vector<std::string> files = {
      "diagrams/scenarios/bumper.scenario.json", "diagrams/scenarios/waypoint.scenario.json",
      "tests/data/rules/join.cases.json", "diagrams/scenarios/failure.scenario.json"};
  auto run = [&](const char* jobs) {
    std::vector<std::string> args = {"test", "-j", jobs, "--duration", "6"};
    args.insert(args.end(), files.begin(), files.end());
    return testing::run_formica(args);
  };
  Ran one = run("1");
  Ran two = run("2");
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.code, two.code);
  EXPECT_EQ(one.err, two.err);
  // Every file is there, in the order given, and the six seconds were run.
  size_t at = 0;
  for (const auto& f : files) {
    size_t found = one.out.find(f + ": ", at);
    EXPECT_NE(found, std::string::npos) << f << "\n" << one.out;
    at = found == std::string::npos ? at : found;
  }
  EXPECT_NE(one.out.find("scenario 'bumper', 6 s simulated"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("  ok   "), std::string::npos) << one.out;
}

TEST(CliTest, ABadJobCountIsBadUsage) {
  Ran r = testing::run_line({"test", "-j", "0", "diagrams/scenarios/waypoint.scenario.json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "formica: bad value for --jobs: '0' is not a number of jobs (1 to 256); see 'formica "
            "test --help'\n");
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace formica
