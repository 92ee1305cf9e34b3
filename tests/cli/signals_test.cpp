// SIGINT and SIGTERM stop a run at a wave boundary and leave every output whole and
// consistent: the real program, started in the background and sent the signal mid-run
// (docs/runs.md, "Stopping a run").
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#ifdef FORMICA_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

#include "formica_process.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

// Waits until `file` holds more than `bytes` (a run under way), at most a minute.
void wait_for_bytes(const fs::path& file, uintmax_t bytes) {
  for (int i = 0; i < 600; ++i) {
    std::error_code ec;
    if (fs::exists(file, ec) && fs::file_size(file, ec) > bytes) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << file << " never grew past " << bytes << " bytes";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The paper's scenario, run far beyond its duration and stopped by `signal` once rows are
// on disk: the exit code, and the folder's files checked against each other.
void stop_a_scenario_run(int signal, int expected_code, const char* name) {
  const auto dir = testing::scratch_dir(std::string("signal-") + name);
  const auto out = dir / "run";
  pid_t pid = testing::start_formica({"run", "diagrams/scenarios/paper.scenario.json", "--out",
                                      out.string(), "--duration", "100000"},
                                     dir / "stdout", dir / "stderr");
  ASSERT_GT(pid, 0);
  wait_for_bytes(out / "trajectory.csv", 4000);  // flushed every simulated second
  ::kill(pid, signal);
  EXPECT_EQ(testing::wait_for(pid), expected_code);
  EXPECT_NE(testing::read_text(dir / "stderr").find(std::string("by ") + name), std::string::npos)
      << testing::read_text(dir / "stderr");

  auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["stopped_early"], true);
  const double t = summary["duration"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 100000.0);

  // trajectory.csv ends at a whole line, with every robot's row of the summary's time.
  const std::string csv = testing::read_text(out / "trajectory.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  auto rows = lines_of(csv);
  ASSERT_GT(rows.size(), 1u);
  const std::string last_t = rows.back().substr(0, rows.back().find(','));
  EXPECT_DOUBLE_EQ(std::stod(last_t), t) << rows.back();
  size_t at_last_t = 0;
  for (const auto& row : rows) at_last_t += row.substr(0, row.find(',')) == last_t;
  EXPECT_EQ(at_last_t, summary["robots"].get<size_t>());

  // events.jsonl: whole JSON lines, the last one no later than the summary's time.
  const std::string events = testing::read_text(out / "events.jsonl");
  ASSERT_FALSE(events.empty());  // the paper's robots say their formation at t = 0
  EXPECT_EQ(events.back(), '\n');
  for (const auto& line : lines_of(events)) {
    auto e = nlohmann::json::parse(line, nullptr, false);
    ASSERT_TRUE(e.is_object()) << line;
    EXPECT_LE(e["t"].get<double>(), t);
  }

  const auto svg = out / "trajectory.svg";
  ASSERT_TRUE(fs::exists(svg));
#ifdef FORMICA_HAVE_PUGIXML
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_file(svg.c_str())) << "trajectory.svg is not XML";
  EXPECT_STREQ(doc.document_element().name(), "svg");
#endif
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

TEST(CliSignals, SigintStopsAScenarioRunWithWholeConsistentFilesAndExits130) {
  stop_a_scenario_run(SIGINT, cli::kExitInterrupted, "SIGINT");
}

TEST(CliSignals, SigtermStopsAScenarioRunWithWholeConsistentFilesAndExits143) {
  stop_a_scenario_run(SIGTERM, cli::kExitTerminated, "SIGTERM");
}

TEST(CliSignals, AScenarioRunThatEndsSaysItDidNotStopEarly) {
  auto ran = testing::run_line(
      {"run", (testing::source_dir() / "diagrams/scenarios/wander.scenario.json").string(), "-d",
       "1"});
  auto summary = nlohmann::json::parse(ran.out.substr(0, ran.out.rfind('}') + 1), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << ran.out << ran.err;
  EXPECT_EQ(ran.code, cli::kExitOk);
  EXPECT_EQ(summary["stopped_early"], false);
  EXPECT_EQ(summary["duration"], 1.0);
}

TEST(CliSignals, ADiagramRunStopsBetweenWavesAndSaysWhere) {
  for (auto [signal, code, name] : {std::tuple{SIGINT, cli::kExitInterrupted, "SIGINT"},
                                    {SIGTERM, cli::kExitTerminated, "SIGTERM"}}) {
    const auto dir = testing::scratch_dir(std::string("signal-diagram-") + name);
    pid_t pid = testing::start_formica(
        {"run", "diagrams/examples/counter.diagram.json", "--duration", "1e9", "-p", "period=1e-3"},
        dir / "stdout", dir / "stderr");
    ASSERT_GT(pid, 0);
    wait_for_bytes(dir / "stdout", 0);  // outputs come only once the handlers are in place
    ::kill(pid, signal);
    EXPECT_EQ(testing::wait_for(pid), code) << name;
    const std::string out = testing::read_text(dir / "stdout");
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.back(), '\n');
    const std::string last = out.substr(out.rfind('\n', out.size() - 2) + 1);
    EXPECT_EQ(last.rfind("ran ", 0), 0u) << last;
    EXPECT_NE(last.find(std::string("(stopped by ") + name + ")"), std::string::npos) << last;
  }
}

}  // namespace
}  // namespace formica
