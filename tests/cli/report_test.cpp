// report.html (cli/report.h, docs/runs.md): `formica run SCENARIO --out DIR` writes the run
// as one self-contained page: the viewer bundle and the run's texts inlined, an SVG of
// every diagram the run used, the trajectory decimated to a budget; --no-report turns it
// off; no bundle, no page and one warning.
#include "cli/report.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <nlohmann/json.hpp>
#include <set>

#include "formica_process.h"

namespace formica {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const char* kPaper = "diagrams/scenarios/paper.scenario.json";

// A stand-in for the built viewer: its script closes a script element in a string, which
// the page must escape.
fs::path fake_bundle() {
  const fs::path web = testing::scratch_dir("report-bundle");
  fs::create_directories(web / "assets");
  std::ofstream(web / "assets" / "studio.js") << "console.log(\"viewer </script> here\");\n";
  std::ofstream(web / "assets" / "studio.css") << "body { color: #123; }\n";
  return web;
}

// The environment variable for this process and the programs it starts.
struct Env {
  Env(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~Env() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  const char* name_;
  std::optional<std::string> old_;
};

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// window.__FORMICA_REPORT__ as the page gives it to the viewer.
json inlined_data(const std::string& html) {
  const std::string start = "window.__FORMICA_REPORT__ = ";
  size_t from = html.find(start);
  EXPECT_NE(from, std::string::npos);
  from += start.size();
  size_t to = html.find(";</script>", from);
  return json::parse(html.substr(from, to - from));
}

std::vector<std::string> data_lines(const std::string& csv) {
  std::vector<std::string> lines;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

// Each robot's diagram (run.json) and, read from the files, every sub-diagram file that a
// block's type names, beside the file that uses it.
std::set<std::string> diagram_files_of(const fs::path& run_dir) {
  std::set<std::string> files;
  std::vector<std::string> todo;
  const json run = json::parse(testing::read_text(run_dir / "run.json"));
  for (const auto& r : run["robots"]) todo.push_back(r["diagram"]);
  while (!todo.empty()) {
    std::string f = todo.back();
    todo.pop_back();
    if (!files.insert(f).second) continue;
    const json d = json::parse(testing::read_text(testing::source_dir() / f));
    for (const auto& b : d["blocks"]) {
      std::string type = b["type"];
      if (type.ends_with(".diagram.json")) {
        todo.push_back((fs::path(f).parent_path() / type).lexically_normal().string());
      }
    }
  }
  return files;
}

testing::Ran run_paper(const fs::path& dir, std::vector<std::string> extra = {}) {
  // Not --quiet: that prints nothing but errors, and these tests read the warnings.
  std::vector<std::string> args = {"run",   kPaper,       "--duration",   "5",
                                   "--out", dir.string(), "--no-progress"};
  args.insert(args.end(), extra.begin(), extra.end());
  return testing::run_formica(args);
}

TEST(CliReport, RunOutWritesOneSelfContainedPageWithTheRunAndEveryDiagram) {
  Env web("FORMICA_STUDIO_WEB", fake_bundle().string());
  const fs::path dir = testing::scratch_dir("report-page") / "paper";
  testing::Ran r = run_paper(dir);
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  const std::string html = testing::read_text(dir / "report.html");
  ASSERT_FALSE(html.empty());
  // Nothing to load: no script or stylesheet from a file or the network.
  for (const char* ref :
       {"<script src", "<link", "src=\"http", "href=\"http", "@import", "url(http"}) {
    EXPECT_EQ(count(html, ref), 0u) << ref;
  }
  // The bundle inlined, its "</script" escaped: only the page's own two close elements.
  EXPECT_EQ(count(html, "console.log(\"viewer <\\/script> here\")"), 1u);
  EXPECT_EQ(count(html, "</script>"), 2u);
  EXPECT_EQ(count(html, "body { color: #123; }"), 1u);
  const json data = inlined_data(html);
  EXPECT_EQ(data["run"]["run"], testing::read_text(dir / "run.json"));
  EXPECT_EQ(data["run"]["trajectory"], testing::read_text(dir / "trajectory.csv"));
  EXPECT_EQ(data["run"]["obstacles"], testing::read_text(dir / "obstacles.csv"));
  EXPECT_EQ(data["run"]["events"], testing::read_text(dir / "events.jsonl"));
  EXPECT_EQ(data["run"]["summary"], testing::read_text(dir / "summary.json"));
  EXPECT_EQ(data["run"]["inputs"], testing::read_text(dir / "inputs.jsonl"));
  const std::set<std::string> diagrams = diagram_files_of(dir);
  EXPECT_GT(diagrams.size(), 2u);
  EXPECT_EQ(count(html, "<svg"), diagrams.size());
  for (const auto& f : diagrams) {
    EXPECT_EQ(count(html, "<figure data-diagram=\"" + f + "\">"), 1u) << f;
    EXPECT_EQ(data["files"][f], testing::read_text(testing::source_dir() / f)) << f;
  }
  EXPECT_EQ(count(html, "decimated"), 0u);
}

TEST(CliReport, ATrajectoryOverTheBudgetKeepsEveryKthTickTheFirstAndTheLastAndSaysSo) {
  Env web("FORMICA_STUDIO_WEB", fake_bundle().string());
  const fs::path dir = testing::scratch_dir("report-decimated") / "paper";
  testing::Ran r = run_paper(dir, {"--report-rows", "100"});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  const std::string html = testing::read_text(dir / "report.html");
  const auto all = data_lines(testing::read_text(dir / "trajectory.csv"));
  const auto kept = data_lines(inlined_data(html)["run"]["trajectory"]);
  ASSERT_GT(all.size(), 100u);
  EXPECT_LE(kept.size(), 100u);
  EXPECT_GT(kept.size(), 10u);
  EXPECT_EQ(kept.front(), all.front());
  EXPECT_EQ(kept.back(), all.back());
  // Whole ticks: every robot at each time kept.
  std::map<std::string, int> per_time;
  for (const auto& row : kept) ++per_time[row.substr(0, row.find(','))];
  for (const auto& [t, n] : per_time) EXPECT_EQ(n, 4) << t;
  EXPECT_NE(html.find("data-testid=\"report-notes\""), std::string::npos);
  EXPECT_NE(html.find("The trajectory is decimated: " + std::to_string(kept.size()) + " of its " +
                      std::to_string(all.size()) + " rows"),
            std::string::npos);
}

TEST(CliReport, NoReportWritesNone) {
  Env web("FORMICA_STUDIO_WEB", fake_bundle().string());
  const fs::path dir = testing::scratch_dir("report-none") / "paper";
  testing::Ran r = run_paper(dir, {"--no-report"});
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_EQ(r.err, "");
}

TEST(CliReport, AMissingBundleWritesNoPageAndOneWarning) {
  Env web("FORMICA_STUDIO_WEB", (testing::scratch_dir("report-no-bundle") / "none").string());
  const fs::path dir = testing::scratch_dir("report-no-bundle") / "paper";
  testing::Ran r = run_paper(dir);
  ASSERT_EQ(r.code, cli::kExitOk) << r.err;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_EQ(count(r.err, "\n"), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("formica: warning: no report.html", 0), 0u) << r.err;
}

TEST(CliReport, WithoutDotThePageAndAWarningSaySoAndTheRunSucceeds) {
  Env web("FORMICA_STUDIO_WEB", fake_bundle().string());
  const fs::path dir = testing::scratch_dir("report-no-dot") / "paper";
  std::ostringstream out, err;
  int code;
  {
    Env path("PATH", testing::scratch_dir("report-no-dot-path").string());
    code = cli::run_command_line({"run", (testing::source_dir() / kPaper).string(), "--duration",
                                  "2", "--out", dir.string(), "--no-progress"},
                                 out, err);
  }
  ASSERT_EQ(code, cli::kExitOk) << err.str();
  const std::string html = testing::read_text(dir / "report.html");
  EXPECT_EQ(count(html, "<svg"), 0u);
  EXPECT_NE(html.find("Graphviz's dot program is not installed"), std::string::npos);
  EXPECT_EQ(count(err.str(), "formica: warning: report.html has no pictures"), 1u) << err.str();
}

TEST(CliReport, DecimateRowsKeepsWholeTimesAndTheLast) {
  std::string csv = "t,robot\n";
  for (int t = 0; t < 10; ++t) csv += std::to_string(t) + ",a\n" + std::to_string(t) + ",b\n";
  cli::Decimated d = cli::decimate_rows(csv, 8);
  EXPECT_EQ(d.rows_in, 20u);
  EXPECT_LE(d.rows_out, 8u);
  EXPECT_GT(d.every, 1u);
  const auto kept = data_lines(d.text);
  EXPECT_EQ(kept.front(), "0,a");
  EXPECT_EQ(kept.back(), "9,b");
  EXPECT_EQ(kept.size() % 2, 0u);
  EXPECT_EQ(cli::decimate_rows(csv, 20).text, csv);
  EXPECT_EQ(cli::decimate_rows_every(csv, d.every).text, d.text);
}

TEST(CliReport, EscapeScriptTextLeavesNoClosingTag) {
  EXPECT_EQ(cli::escape_script_text("a</script>b</STYLE>c</div>"),
            "a<\\/script>b<\\/STYLE>c</div>");
}

}  // namespace
}  // namespace formica
