// The progress line of a scenario run: on a terminal (a pseudo-terminal here) rewritten in
// place and cleared before the summary; off one nothing, unless --progress asks; --quiet
// and --verbose (docs/cli.md, "Progress, --quiet and --verbose").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/run_console.h"
#include "formica_process.h"

namespace formica {
namespace {

constexpr const char* kPaper = "diagrams/scenarios/paper.scenario.json";

// For the runs in process, which do not start in the source folder.
std::string path(const std::string& rel) {
  return (testing::source_dir() / rel).string();
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CliProgress, OnATerminalALineIsRewrittenInPlaceAndClearedBeforeTheSummary) {
  // 30 simulated seconds take about a wall second here, more in a sanitizer build.
  auto ran = testing::run_formica_on_terminal({"run", kPaper, "--duration", "30"});
  EXPECT_EQ(ran.code, cli::kExitOk) << ran.out;
  const size_t first = ran.out.find("\r\x1b[Kt = ");
  ASSERT_NE(first, std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find(" / 30.0 s  \u00d7"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find(" real time  "), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find(" s left"), std::string::npos) << ran.out;
  // Cleared (erased, no newline) before the summary, which starts a line of its own.
  const size_t summary = ran.out.find("{");
  ASSERT_NE(summary, std::string::npos);
  EXPECT_LT(first, summary);
  EXPECT_EQ(ran.out.rfind("\r\x1b[K", summary), summary - 4) << ran.out;
  EXPECT_EQ(ran.out.find("real time", summary), std::string::npos);
}

TEST(CliProgress, OffATerminalNothingComesBeforeTheSummary) {
  auto ran = testing::run_formica({"run", kPaper, "--duration", "30"});
  EXPECT_EQ(ran.code, cli::kExitOk) << ran.err;
  EXPECT_EQ(ran.err, "");
  EXPECT_EQ(ran.out.find('\r'), std::string::npos);
  EXPECT_EQ(ran.out.rfind("{", 0), 0u) << ran.out;
}

TEST(CliProgress, ForcedOffATerminalItIsPlainLinesAndNoProgressIsNone) {
  auto ran = testing::run_formica({"run", kPaper, "--duration", "30", "--progress"});
  EXPECT_EQ(ran.code, cli::kExitOk) << ran.err;
  EXPECT_GE(count(ran.err, "t = "), 1u) << ran.err;
  EXPECT_EQ(count(ran.err, "t = "), count(ran.err, "\n")) << ran.err;
  EXPECT_EQ(ran.err.find('\r'), std::string::npos);
  auto quiet = testing::run_formica_on_terminal({"run", kPaper, "-d", "30", "--no-progress"});
  EXPECT_EQ(quiet.code, cli::kExitOk);
  EXPECT_EQ(quiet.out.find("real time"), std::string::npos) << quiet.out;
}

TEST(CliProgress, TheLineSaysTimeRealTimeFactorAndTimeLeft) {
  // 12.3 simulated seconds in 0.3 wall seconds: 41 times real time, 57.7 s to go.
  const double factor = 12.3 / 0.3;
  char left[32];
  std::snprintf(left, sizeof left, "%.1f s left", (70.0 - 12.3) / factor);
  EXPECT_EQ(cli::RunConsole::progress_line(12.3, 70, 0.3),
            "t = 12.3 / 70.0 s  \u00d741.0 real time  " + std::string(left));
  EXPECT_EQ(cli::RunConsole::progress_line(1, 1000, 1),
            "t = 1.0 / 1000.0 s  \u00d71.0 real time  16 min 39 s left");
  EXPECT_EQ(cli::RunConsole::progress_line(0, 70, 0), "t = 0.0 / 70.0 s");
}

TEST(CliQuietVerbose, QuietPrintsNothingButErrors) {
  const auto dir = testing::scratch_dir("quiet");
  auto scenario = testing::run_formica(
      {"run", kPaper, "-d", "2", "--quiet", "--progress", "--out", (dir / "run").string()});
  EXPECT_EQ(scenario.code, cli::kExitOk);
  EXPECT_EQ(scenario.out + scenario.err, "");
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "summary.json"));
  auto diagram =
      testing::run_line({"run", path("diagrams/examples/counter.diagram.json"), "-d", "3", "-q"});
  EXPECT_EQ(diagram.code, cli::kExitOk);
  EXPECT_EQ(diagram.out + diagram.err, "");
  auto broken =
      testing::run_line({"run", path("tests/data/bad/E021-unknown-input-port.diagram.json"), "-q"});
  EXPECT_EQ(broken.code, cli::kExitFailed);
  EXPECT_NE(broken.err.find("error[E021]"), std::string::npos) << broken.err;
}

TEST(CliQuietVerbose, VerboseSaysWhatWasLoadedEveryEventAndTheFilesWritten) {
  const auto dir = testing::scratch_dir("verbose");
  auto ran = testing::run_line(
      {"run", path(kPaper), "-d", "20", "--verbose", "--out", (dir / "run").string()});
  EXPECT_EQ(ran.code, cli::kExitOk) << ran.err;
  for (const char* robot : {"leader", "f1", "f2", "f3"}) {
    EXPECT_NE(ran.err.find(std::string("robot ") + robot + ": diagram "), std::string::npos)
        << ran.err;
  }
  // Every line of events.jsonl, as it happened.
  const std::string events = testing::read_text(dir / "run" / "events.jsonl");
  ASSERT_FALSE(events.empty());
  std::istringstream lines(events);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_NE(ran.err.find("event " + line + "\n"), std::string::npos) << line;
  }
  EXPECT_NE(ran.err.find("wrote "), std::string::npos);
  EXPECT_NE(ran.err.find("trajectory.csv"), std::string::npos);

  const std::string counter = path("diagrams/examples/counter.diagram.json");
  auto diagram = testing::run_line({"run", counter, "-d", "1", "-v"});
  EXPECT_NE(diagram.err.find("diagram 'counter' from " + counter + ": "), std::string::npos)
      << diagram.err;
  EXPECT_NE(diagram.err.find("outputs: count, odd"), std::string::npos) << diagram.err;
}

}  // namespace
}  // namespace formica
