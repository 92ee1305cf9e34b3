// `formica run DIAGRAM --inputs FILE` (answers to prompts and messages to inputs, the dialogs
// printed as outputs are) and the refusal to run a diagram holding vpl.unsupported (E081),
// which `formica check` only warns about (W080) and `formica graph` still draws.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "support/paths.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

std::string path(const std::string& rel) {
  return (formica::testing::source_dir() / rel).string();
}

std::string inputs_file(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / "formica-vpl-run-test";
  fs::create_directories(dir);
  fs::path file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

size_t count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(CliRunInputs, AnswersPromptsAndPrintsTheDialogsInOrder) {
  cli::RunOptions options;
  options.file = path("tests/data/vpl/prompt.diagram.json");
  options.duration = 2.0;
  options.inputs_file =
      inputs_file("answers.jsonl", "{\"t\": 1, \"kind\": \"answer\", \"text\": \"3\"}\n");
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(cli::run_diagram(options, out, err), 0) << err.str();
  const std::string s = out.str();
  const size_t prompt = s.find("t=0.000  dialog.prompt = \"How many?\"\n");
  const size_t answer = s.find("t=1.000  dialog.answer = \"3\"\n");
  const size_t alert = s.find("t=1.000  dialog.alert = \"3\"\n");
  const size_t speech = s.find("t=1.000  speech = \"3\"\n");
  ASSERT_NE(prompt, std::string::npos) << s;
  ASSERT_NE(answer, std::string::npos) << s;
  ASSERT_NE(alert, std::string::npos) << s;
  ASSERT_NE(speech, std::string::npos) << s;
  EXPECT_LT(prompt, answer);
  EXPECT_LT(answer, alert);
  EXPECT_LT(alert, speech);

  // Without an answer the prompt waits: nothing after it.
  options.inputs_file.clear();
  std::ostringstream waiting;
  ASSERT_EQ(cli::run_diagram(options, waiting, err), 0) << err.str();
  EXPECT_NE(waiting.str().find("dialog.prompt"), std::string::npos) << waiting.str();
  EXPECT_EQ(waiting.str().find("dialog.answer"), std::string::npos) << waiting.str();
}

TEST(CliRunInputs, InputLinesAreLikeDashI) {
  cli::RunOptions options;
  options.file = path("tests/data/sub/two_offsets.diagram.json");
  options.duration = 1.0;
  options.inputs_file = inputs_file(
      "inputs.jsonl", "\n{\"t\": 0.5, \"kind\": \"input\", \"name\": \"x\", \"value\": 2}\n");
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(cli::run_diagram(options, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("t=0.500  big = 102"), std::string::npos) << out.str();
}

TEST(CliRunInputs, BadLinesNameFileAndLine) {
  cli::RunOptions options;
  options.file = path("tests/data/sub/two_offsets.diagram.json");
  const std::string good = "{\"t\": 0, \"kind\": \"answer\", \"text\": \"a\"}\n";
  const std::pair<const char*, const char*> cases[] = {
      {"{\"t\": 0, \"kind\": \"answr\", \"text\": \"a\"}", ":2: unknown kind 'answr'"},
      {"not json", ":2: not a JSON object"},
      {"{\"kind\": \"answer\", \"text\": \"a\"}", ":2: \"t\" must be a time"},
      {"{\"t\": 1, \"kind\": \"answer\", \"text\": 3}", ":2: an answer needs \"text\""},
      {"{\"t\": 1, \"kind\": \"input\", \"value\": 3}", ":2: an input needs \"name\""},
      {"{\"t\": 1, \"kind\": \"answer\", \"text\": \"a\", \"at\": 2}",
       ":2: a line of kind 'answer' has no key 'at'"},
  };
  for (const auto& [line, expected] : cases) {
    options.inputs_file = inputs_file("bad.jsonl", good + line + "\n");
    std::ostringstream out;
    std::ostringstream err;
    EXPECT_EQ(cli::run_diagram(options, out, err), cli::kExitUsage) << line;
    EXPECT_NE(err.str().find(options.inputs_file + expected), std::string::npos) << line << "\n"
                                                                                 << err.str();
  }
  // An input the diagram does not have is named by its line too.
  options.inputs_file = inputs_file(
      "bad.jsonl", good + "{\"t\": 1, \"kind\": \"input\", \"name\": \"q\", \"value\": 3}\n");
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(cli::run_diagram(options, out, err), cli::kExitUsage);
  EXPECT_NE(err.str().find("--inputs " + options.inputs_file + ":2: the diagram has no input 'q'"),
            std::string::npos)
      << err.str();
}

TEST(CliRunInputs, ScenariosRefuseTheOption) {
  cli::RunOptions options;
  options.file = path("tests/data/vpl/prompt.scenario.json");
  options.inputs_file = inputs_file("answers.jsonl", "");
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(cli::run(options, out, err), cli::kExitUsage);
  EXPECT_NE(err.str().find("--inputs is for diagrams"), std::string::npos) << err.str();
}

const char* kHalfImported = "tests/data/bad-scenarios/robots/vpl-unsupported.diagram.json";

TEST(CliVplUnsupported, RunRefusesNamingEveryBlock) {
  cli::RunOptions options;
  options.file = path(kHalfImported);
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(cli::run(options, out, err), cli::kExitFailed);
  EXPECT_EQ(count(err.str(), "error[E081]"), 2u) << err.str();
  EXPECT_NE(err.str().find("block 'tone'"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("block 'sound'"), std::string::npos) << err.str();
  EXPECT_EQ(out.str().find("ran "), std::string::npos) << "nothing ran: " << out.str();

  options.file = path("tests/data/bad-scenarios/E081-vpl-unsupported.scenario.json");
  std::ostringstream scenario_out;
  std::ostringstream scenario_err;
  EXPECT_EQ(cli::run(options, scenario_out, scenario_err), cli::kExitFailed);
  EXPECT_EQ(count(scenario_err.str(), "error[E081]"), 2u) << scenario_err.str();
}

TEST(CliVplUnsupported, CheckWarnsAndGraphDraws) {
  std::ostringstream out;
  EXPECT_EQ(cli::check({{path(kHalfImported)}}, out), 0) << out.str();
  EXPECT_EQ(count(out.str(), "warning[W080]"), 2u) << out.str();
  EXPECT_NE(out.str().find("LEGO NXT Brick"), std::string::npos) << out.str();

  cli::GraphOptions graph;
  graph.file = path(kHalfImported);
  graph.format = "dot";
  std::ostringstream dot;
  std::ostringstream err;
  EXPECT_EQ(cli::graph(graph, dot, err), 0) << err.str();
  EXPECT_NE(dot.str().find("tone"), std::string::npos) << dot.str();
}

TEST(CliVplUnsupported, TestRefusesTheScenario) {
  cli::TestOptions options;
  options.files = {path("tests/data/bad-scenarios/E081-vpl-unsupported.scenario.json")};
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_NE(cli::test(options, out, err), 0) << out.str();
  EXPECT_NE((out.str() + err.str()).find("error[E081]"), std::string::npos)
      << out.str() << err.str();
  EXPECT_EQ(out.str().find("max_collisions"), std::string::npos) << "nothing ran: " << out.str();
}

}  // namespace
}  // namespace formica
