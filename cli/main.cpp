// formica: check, run, picture and report robot behaviours written as diagram files.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"formica: dataflow robot behaviours, run deterministically"};
  app.require_subcommand(1);

  std::vector<std::string> check_files;
  bool werror = false;
  auto* check = app.add_subcommand("check", "Check diagram files; print every diagnostic");
  check->add_option("files", check_files, "diagram files")->required();
  check->add_flag("--werror", werror, "treat warnings as errors");

  formica::cli::RunOptions run;
  std::vector<std::string> params;
  auto* run_cmd = app.add_subcommand("run", "Run a diagram headless and print its outputs");
  run_cmd->add_option("file", run.file, "a diagram file")->required();
  run_cmd->add_option("--duration,-d", run.duration, "simulated seconds to run")
      ->check(CLI::Range(0.0, 1e9));
  run_cmd->add_option("--trace", run.trace_path, "write a record per firing to this file");
  run_cmd->add_option("--param,-p", params, "override a diagram parameter: name=value");
  run_cmd->add_option("--input,-i", run.inputs, "send a message to an input: name=value[@seconds]");
  run_cmd->add_flag("--quiet,-q", run.quiet, "print only the summary");
  std::string out_dir;
  double scenario_duration = -1;
  int64_t seed = -1;
  run_cmd->add_option("--out,-o", out_dir, "scenarios: where to write the outputs");
  run_cmd->add_option("--seed", seed, "scenarios: override the seed")
      ->check(CLI::NonNegativeNumber);

  std::vector<std::string> case_files;
  auto* test = app.add_subcommand("test", "Run table-driven diagram cases (formica-cases/1)");
  test->add_option("files", case_files, "case files")->required();

  bool markdown = false;
  auto* blocks = app.add_subcommand("blocks", "List the block catalog");
  blocks->add_flag("--markdown", markdown, "as docs/blocks.md");

  bool diag_markdown = false;
  auto* diagnostics = app.add_subcommand("diagnostics", "List every diagnostic code");
  diagnostics->add_flag("--markdown", diag_markdown, "as docs/diagnostics.md");

  std::string dot_file;
  auto* dot = app.add_subcommand("dot", "Print a compiled diagram as GraphViz DOT");
  dot->add_option("file", dot_file, "a diagram file")->required();

  CLI11_PARSE(app, argc, argv);

  if (*check) return formica::cli::check(check_files, werror, std::cout);
  if (*run_cmd && run.file.size() > 14 &&
      run.file.compare(run.file.size() - 14, 14, ".scenario.json") == 0) {
    formica::cli::ScenarioOptions so;
    so.file = run.file;
    so.out_dir = out_dir;
    if (run_cmd->count("--duration")) so.duration = run.duration;
    if (seed >= 0) so.seed = static_cast<uint64_t>(seed);
    so.quiet = run.quiet;
    (void)scenario_duration;
    return formica::cli::run_scenario(so, std::cout, std::cerr);
  }
  if (*run_cmd) {
    for (const auto& p : params) {
      auto eq = p.find('=');
      if (eq == std::string::npos) {
        std::cerr << "error: --param expects name=value, got '" << p << "'\n";
        return 2;
      }
      run.params[p.substr(0, eq)] = p.substr(eq + 1);
    }
    return formica::cli::run_diagram(run, std::cout, std::cerr);
  }
  if (*test) return formica::cli::test_cases(case_files, std::cout);
  if (*blocks) return formica::cli::blocks(markdown, std::cout);
  if (*diagnostics) {
    (void)diag_markdown;  // the table is markdown either way
    std::cout << formica::cli::diagnostics_markdown();
    return 0;
  }
  if (*dot) return formica::cli::dot(dot_file, std::cout, std::cerr);
  return 0;
}
