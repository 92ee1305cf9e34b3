// The command line through the program `formica` itself: every kind of bad usage exits 2
// with one line that names what was wrong and the --help to read (never CLI11's own 105,
// 106 or 109); --help ends with examples; --version prints one.
#include <gtest/gtest.h>

#include <cctype>

#include "formica_process.h"

namespace formica {
namespace {

using testing::Ran;
using testing::run_formica;

constexpr const char* kDiagram = "diagrams/examples/counter.diagram.json";
constexpr const char* kScenario = "diagrams/scenarios/wander.scenario.json";

// Exit 2, nothing on stdout, one line on stderr that says `what` and ends with the help
// of `command`.
void expect_usage_error(const std::vector<std::string>& args, const std::string& what,
                        const std::string& command) {
  std::string line;
  for (const auto& a : args) line += " " + a;
  Ran r = run_formica(args);
  EXPECT_EQ(r.code, cli::kExitUsage) << "formica" << line << "\n" << r.err;
  EXPECT_EQ(r.out, "") << "formica" << line;
  EXPECT_NE(r.err.find(what), std::string::npos) << "formica" << line << "\n" << r.err;
  const std::string help = "; see 'formica" + (command.empty() ? "" : " " + command) + " --help'\n";
  EXPECT_TRUE(r.err.starts_with("formica: ")) << r.err;
  EXPECT_TRUE(r.err.ends_with(help)) << "formica" << line << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliUsage, AnUnknownOptionNamesItselfAndTheCommand) {
  expect_usage_error({"run", kDiagram, "--frobnicate"}, "unknown option '--frobnicate' for 'run'",
                     "run");
  expect_usage_error({"check", "--frobnicate=3", kDiagram}, "unknown option '--frobnicate=3'",
                     "check");
  expect_usage_error({"--frobnicate"}, "unknown option '--frobnicate'", "");
  // Before the argument it left without a home: the option is the mistake.
  expect_usage_error({"run", "--frobnicate"}, "unknown option '--frobnicate' for 'run'", "run");
}

TEST(CliUsage, AnUnknownCommandIsNamedWithTheClosestOne) {
  expect_usage_error({"frobnicate"}, "unknown command 'frobnicate' (expected one of: check, run",
                     "");
  expect_usage_error({"chek", kDiagram}, "unknown command 'chek' (did you mean 'check'?)", "");
  expect_usage_error({}, "no command given; the commands are check, run, test", "");
}

TEST(CliUsage, AMissingArgumentIsNamed) {
  expect_usage_error({"check"}, "missing argument FILE", "check");
  expect_usage_error({"run", "--quiet"}, "missing argument FILE", "run");
  expect_usage_error({"run", kDiagram, "--duration"}, "missing value for --duration", "run");
  expect_usage_error({"dot", kDiagram, kDiagram}, "unexpected argument", "dot");
}

TEST(CliUsage, ABadValueIsNamed) {
  expect_usage_error({"run", kDiagram, "--duration", "abc"},
                     "bad value for --duration: 'abc' is not a number of seconds", "run");
  expect_usage_error({"run", kDiagram, "--duration", "-1"},
                     "bad value for --duration: '-1' is not between 0 and 1e9 seconds", "run");
  expect_usage_error({"run", kScenario, "--seed", "-3"},
                     "bad value for --seed: '-3' is not a seed (a whole number, 0 or more)", "run");
  expect_usage_error({"blocks", "--json", "--markdown"}, "--markdown excludes --json", "blocks");
  expect_usage_error({"run", kDiagram, "--param", "period"},
                     "--param expects name=value, got 'period'", "run");
  expect_usage_error({"run", kDiagram, "--param", "perod=1"},
                     "has no parameter 'perod' (did you mean 'period'?)", "run");
  expect_usage_error({"run", kDiagram, "--param", "period=fast"},
                     "parameter 'period' is number, not string", "run");
  expect_usage_error({"run", kDiagram, "--input", "x=1@soon"}, "'soon' is not a time", "run");
}

TEST(CliUsage, AScenarioParamNamesARobotAndOneOfItsDiagramsParameters) {
  expect_usage_error({"run", kScenario, "--param", "cruise=0.3"},
                     "a scenario's parameters belong to its robots: write robot.name=value", "run");
  expect_usage_error({"run", kScenario, "--param", "r9.cruise=0.3"},
                     "scenario 'wander' has no robot 'r9' (did you mean 'r1'?)", "run");
  expect_usage_error({"run", kScenario, "--param", "r1.crusie=0.3"},
                     "has no parameter 'crusie' (did you mean 'cruise'?)", "run");
  expect_usage_error({"run", kScenario, "--param", "r1.cruise=[1]"},
                     "parameter 'cruise' is number, not list<int>", "run");
}

TEST(CliUsage, AnOptionForTheOtherKindOfFileIsRefused) {
  expect_usage_error({"run", kScenario, "--input", "x=1"}, "--input is for diagrams", "run");
  expect_usage_error({"run", kScenario, "--trace-robot", "r1"}, "--trace-robot needs --trace",
                     "run");
  expect_usage_error({"run", kScenario, "--trace", "/dev/null", "--trace-robot", "r7"},
                     "--trace-robot r7: scenario 'wander' has no robot 'r7'", "run");
  for (const char* option : {"--out", "--seed", "--trace-robot"}) {
    expect_usage_error({"run", kDiagram, option, "1"},
                       std::string(option) + " is for scenarios; this is a diagram", "run");
  }
}

TEST(CliUsage, InputsTheDiagramRefusesAreBadUsage) {
  const std::string file = "tests/data/sub/two_offsets.diagram.json";
  expect_usage_error({"run", file, "--input", "y=1"},
                     "--input: the diagram has no input 'y' (did you mean 'x'?)", "run");
  // What the runtime refuses: a time in the past, a value of the wrong type.
  expect_usage_error({"run", file, "--input", "x=2@-1"}, "--input x=2@-1: Runtime::post_input",
                     "run");
  expect_usage_error({"run", file, "--input", "x=\"two\""},
                     "--input x=\"two\": Runtime::post_input", "run");
}

// The commands, as `formica --help` lists them.
std::vector<std::string> listed_commands() {
  Ran r = run_formica({"--help"});
  std::vector<std::string> names;
  size_t at = r.out.find("Subcommands:\n");
  if (at == std::string::npos) return names;
  std::istringstream lines(r.out.substr(at));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    // An entry is "  name  what it does"; the list ends at the first line that is not one.
    if (!line.starts_with("  ") || line.size() < 3 ||
        !std::islower(static_cast<unsigned char>(line[2])))
      break;
    size_t end = line.find(' ', 2);
    if (end == std::string::npos) break;
    names.push_back(line.substr(2, end - 2));
  }
  return names;
}

TEST(CliUsage, EveryCommandsHelpEndsWithExamples) {
  const auto names = listed_commands();
  ASSERT_GE(names.size(), 6u);
  for (const auto& name : names) {
    Ran r = run_formica({name, "--help"});
    EXPECT_EQ(r.code, cli::kExitOk) << name;
    size_t at = r.out.find("\nExamples:\n");
    ASSERT_NE(at, std::string::npos) << name << "\n" << r.out;
    std::istringstream tail(r.out.substr(at + 11));
    int examples = 0;
    for (std::string line; std::getline(tail, line);) {
      if (line.empty()) continue;
      EXPECT_TRUE(line.starts_with("  formica " + name)) << name << ": " << line;
      ++examples;
    }
    EXPECT_GE(examples, 2) << name;
    EXPECT_LE(examples, 3) << name;
  }
  Ran top = run_formica({"--help"});
  EXPECT_NE(top.out.find("Exit codes: 0 ok; 1 a check, test or run failed; 2 bad usage"),
            std::string::npos)
      << top.out;
}

TEST(CliUsage, VersionPrintsTheVersion) {
  Ran r = run_formica({"--version"});
  EXPECT_EQ(r.code, cli::kExitOk);
  EXPECT_EQ(r.out, cli::version_text() + "\n");
  // "formica MAJOR.MINOR.PATCH ...": three dot-separated numbers after the name.
  ASSERT_TRUE(r.out.starts_with("formica ")) << r.out;
  std::istringstream version(r.out.substr(8));
  int major = -1, minor = -1, patch = -1;
  char dot1 = 0, dot2 = 0;
  version >> major >> dot1 >> minor >> dot2 >> patch;
  EXPECT_TRUE(version && dot1 == '.' && dot2 == '.' && major >= 0 && minor >= 0 && patch >= 0)
      << r.out;
}

TEST(CliUsage, ACheckThatFindsErrorsExitsOneNotTwo) {
  Ran r = run_formica({"check", "tests/data/bad/E021-unknown-input-port.diagram.json"});
  EXPECT_EQ(r.code, cli::kExitFailed) << r.err;
  EXPECT_NE(r.out.find("error[E021]"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace formica
