// The formica command's functions: check reports every diagnostic and exits 1 on errors;
// run prints what a diagram's outputs produced; test runs case files.
#include "cli/commands.h"

#include <gtest/gtest.h>

#include <sstream>

#include "support/paths.h"

namespace formica {
namespace {

std::string path(const std::string& rel) {
  return (formica::testing::source_dir() / rel).string();
}

TEST(CliCheck, GoodFilesPass) {
  std::ostringstream out;
  EXPECT_EQ(cli::check({{path("diagrams/examples/counter.diagram.json"),
                         path("diagrams/examples/wander.diagram.json")}},
                       out),
            0)
      << out.str();
  EXPECT_NE(out.str().find("2 files checked: 0 errors"), std::string::npos) << out.str();
}

TEST(CliCheck, ErrorsExitOneAndPrintLikeACompiler) {
  std::ostringstream out;
  EXPECT_EQ(cli::check({{path("tests/data/sub/bad_period.diagram.json")}}, out), 1);
  EXPECT_NE(out.str().find("error[E032]"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("ticker.diagram.json:"), std::string::npos) << out.str();
}

TEST(CliCheck, MissingFileIsAnError) {
  std::ostringstream out;
  EXPECT_EQ(cli::check({{path("no/such/file.diagram.json")}}, out), 1);
  EXPECT_NE(out.str().find("E007"), std::string::npos) << out.str();
}

TEST(CliRun, PrintsWhatTheOutputsProduced) {
  cli::RunOptions options;
  options.file = path("diagrams/examples/counter.diagram.json");
  options.duration = 1.0;
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(cli::run_diagram(options, out, err), 0) << err.str();
  // Ticks at 0, 0.5 and 1.0 s: counts 1 and 2 are words, 3 is a count.
  EXPECT_NE(out.str().find("t=0.000  odd = \"tick 1\""), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("t=1.000  count = 3"), std::string::npos) << out.str();
}

TEST(CliRun, ParamsAndInputsFromTheCommandLine) {
  cli::RunOptions options;
  options.file = path("tests/data/sub/two_offsets.diagram.json");
  options.duration = 1.0;
  options.inputs = {"x=2@0.5"};
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(cli::run_diagram(options, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("t=0.500  big = 102"), std::string::npos) << out.str();

  options.inputs = {"y=1"};
  std::ostringstream out2;
  std::ostringstream err2;
  EXPECT_EQ(cli::run_diagram(options, out2, err2), cli::kExitUsage);
  EXPECT_NE(err2.str().find("no input 'y'"), std::string::npos) << err2.str();

  // What the runtime refuses (a time in the past, a value of the wrong type) is a usage
  // error, not an exception.
  for (const char* bad : {"x=2@-1", "x=\"two\""}) {
    options.inputs = {bad};
    std::ostringstream o;
    std::ostringstream e;
    EXPECT_EQ(cli::run_diagram(options, o, e), cli::kExitUsage) << bad;
    EXPECT_NE(e.str().find("formica: --input " + std::string(bad) + ": Runtime::post_input"),
              std::string::npos)
        << e.str();
  }

  cli::RunOptions counter;
  counter.file = path("diagrams/examples/counter.diagram.json");
  counter.duration = 1.0;
  counter.params = {"period=0.25"};
  std::ostringstream out3;
  std::ostringstream err3;
  EXPECT_EQ(cli::run_diagram(counter, out3, err3), 0) << err3.str();
  EXPECT_NE(out3.str().find("t=0.500  count = 3"), std::string::npos) << out3.str();
}

TEST(CliTest, RunsCaseFiles) {
  std::ostringstream out;
  EXPECT_EQ(cli::test_cases({path("tests/data/rules/join.cases.json")}, out), 0) << out.str();
  EXPECT_NE(out.str().find("2 passed, 0 failed"), std::string::npos) << out.str();
  std::ostringstream bad;
  EXPECT_EQ(cli::test_cases({path("tests/data/rules-selftest/wrong.cases.json")}, bad), 1);
}

}  // namespace
}  // namespace formica
