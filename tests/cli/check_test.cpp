// `formica check` knows a file by its format: a diagram, a scenario with every robot's
// diagram and the robot's parameters, a case file with its diagram; --json gives one
// diagnostic a line with every field.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "formica_process.h"

namespace formica {
namespace {

using testing::Ran;
using testing::run_formica;

std::string path(const std::string& rel) {
  return (testing::source_dir() / rel).string();
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "not a JSON line: " << line;
    out.push_back(j);
  }
  return out;
}

TEST(CliCheck, AScenarioIsCheckedAsAScenarioWithEveryRobotsDiagram) {
  Ran r = run_formica({"check", "diagrams/scenarios/paper.scenario.json"});
  EXPECT_EQ(r.code, cli::kExitOk) << r.out;
  EXPECT_EQ(r.out,
            "diagrams/scenarios/paper.scenario.json: ok\n1 file checked: 0 errors, 0 warnings\n");

  // The wander diagram is fine alone; robot r1's parameter makes it wrong.
  Ran alone = run_formica({"check", "diagrams/examples/wander.diagram.json"});
  EXPECT_EQ(alone.code, cli::kExitOk) << alone.out;
  Ran bad =
      run_formica({"check", "tests/data/bad-scenarios/E109-robot-diagram-errors.scenario.json"});
  EXPECT_EQ(bad.code, cli::kExitFailed) << bad.out;
  EXPECT_NE(bad.out.find("error[E109]: the diagram of robot 'r1' has errors"), std::string::npos)
      << bad.out;
  EXPECT_NE(bad.out.find("error[E031]"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("'cruise'"), std::string::npos) << bad.out;
}

TEST(CliCheck, EveryShippedScenarioChecksClean) {
  auto scenarios =
      testing::files_in(testing::source_dir() / "diagrams" / "scenarios", ".scenario.json");
  ASSERT_GE(scenarios.size(), 5u);
  cli::CheckOptions options;
  for (const auto& s : scenarios) options.files.push_back(s.string());
  std::ostringstream out;
  EXPECT_EQ(cli::check(options, out), cli::kExitOk) << out.str();
  EXPECT_EQ(out.str().find("E009"), std::string::npos) << out.str();
}

TEST(CliCheck, TheKindOfAFileIsItsFormatBeforeItsName) {
  EXPECT_EQ(cli::file_kind(path("diagrams/scenarios/paper.scenario.json")),
            cli::FileKind::Scenario);
  EXPECT_EQ(cli::file_kind(path("tests/data/rules/join.cases.json")), cli::FileKind::Cases);
  EXPECT_EQ(cli::file_kind(path("diagrams/leader.diagram.json")), cli::FileKind::Diagram);
  auto dir = testing::scratch_dir("kind");
  std::ofstream(dir / "plain.json")
      << testing::read_text(path("diagrams/scenarios/wander.scenario.json"));
  EXPECT_EQ(cli::file_kind((dir / "plain.json").string()), cli::FileKind::Scenario);
  // Unreadable or without a format: the name decides, and the loader of that kind reports.
  EXPECT_EQ(cli::file_kind((dir / "gone.scenario.json").string()), cli::FileKind::Scenario);
  EXPECT_EQ(cli::file_kind(path("tests/data/bad/E003-missing-format.diagram.json")),
            cli::FileKind::Diagram);
}

TEST(CliCheck, ACaseFileIsCheckedWithItsDiagramAndNotRun) {
  Ran r = run_formica({"check", "tests/data/rules/join.cases.json"});
  EXPECT_EQ(r.code, cli::kExitOk) << r.out;
  EXPECT_EQ(r.out, "tests/data/rules/join.cases.json: ok\n1 file checked: 0 errors, 0 warnings\n");

  // A case file whose cases fail still checks: check does not run them.
  Ran failing = run_formica({"check", "tests/data/rules-selftest/wrong.cases.json"});
  EXPECT_EQ(failing.code, cli::kExitOk) << failing.out;

  // A case file naming a broken diagram reports the diagram's diagnostics.
  auto dir = testing::scratch_dir("cases");
  std::ofstream(dir / "broken.cases.json")
      << R"({"format": "formica-cases/1", "diagram": ")"
      << path("tests/data/bad/E021-unknown-input-port.diagram.json") << R"(", "cases": []})";
  std::ostringstream out;
  EXPECT_EQ(cli::check({{(dir / "broken.cases.json").string()}}, out), cli::kExitFailed);
  EXPECT_NE(out.str().find("E021-unknown-input-port.diagram.json:"), std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("error[E021]"), std::string::npos) << out.str();
}

TEST(CliCheck, JsonLinesCarryEveryField) {
  Ran r = run_formica({"check", "--json", "tests/data/bad/E021-unknown-input-port.diagram.json",
                       "diagrams/leader.diagram.json"});
  EXPECT_EQ(r.code, cli::kExitFailed) << r.out << r.err;
  auto lines = json_lines(r.out);
  ASSERT_FALSE(lines.empty()) << r.out;
  const std::vector<std::string> keys = {"code",    "severity", "file",    "line", "column",
                                         "pointer", "block",    "message", "hint"};
  for (const auto& j : lines) {
    ASSERT_TRUE(j.is_object());
    std::vector<std::string> got;
    for (const auto& [k, v] : j.items()) got.push_back(k);
    std::sort(got.begin(), got.end());
    auto want = keys;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << j.dump();
    EXPECT_TRUE(j["line"].is_number_integer() && j["column"].is_number_integer()) << j.dump();
  }
  const auto& d = lines.front();
  EXPECT_EQ(d["code"], "E021");
  EXPECT_EQ(d["severity"], "error");
  EXPECT_TRUE(d["file"].get<std::string>().ends_with("E021-unknown-input-port.diagram.json"));
  EXPECT_GT(d["line"].get<int>(), 0);
  EXPECT_GT(d["column"].get<int>(), 0);
  EXPECT_TRUE(d["pointer"].get<std::string>().starts_with("/wires/")) << d.dump();
  EXPECT_FALSE(d["block"].get<std::string>().empty()) << d.dump();
  EXPECT_NE(d["message"].get<std::string>().find("has no input"), std::string::npos);
  EXPECT_NE(d["hint"].get<std::string>().find("did you mean"), std::string::npos) << d.dump();
  // Nothing but diagnostics: no "ok" line for the good file, no count.
  EXPECT_EQ(r.out.find(": ok"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("checked"), std::string::npos) << r.out;
}

TEST(CliCheck, WarningsFailOnlyWithWerror) {
  const std::string file = "tests/data/bad/W026-unwired-input.diagram.json";
  Ran plain = run_formica({"check", file});
  EXPECT_EQ(plain.code, cli::kExitOk) << plain.out;
  EXPECT_NE(plain.out.find("warning[W026]"), std::string::npos) << plain.out;
  Ran strict = run_formica({"check", "--werror", "--json", file});
  EXPECT_EQ(strict.code, cli::kExitFailed) << strict.out;
  auto lines = json_lines(strict.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front()["severity"], "warning");
  EXPECT_EQ(lines.front()["code"], "W026");
}

}  // namespace
}  // namespace formica
