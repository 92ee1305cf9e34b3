// `formica run SCENARIO`: --param robot.name=value overrides that robot's diagram
// parameter as the scenario file would; --trace writes the chosen robots' waves and
// changes nothing of the run; Ctrl-C stops the run and exits 130.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "formica_process.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

std::string path(const std::string& rel) {
  return (testing::source_dir() / rel).string();
}

// The summary a run prints, as JSON.
nlohmann::json run_summary(cli::RunOptions options) {
  std::ostringstream out;
  std::ostringstream err;
  int code = cli::run(options, out, err);
  EXPECT_EQ(code, cli::kExitOk) << err.str();
  auto summary = nlohmann::json::parse(out.str(), nullptr, false);
  EXPECT_TRUE(summary.is_object()) << out.str() << err.str();
  return summary;
}

cli::RunOptions wander(double seconds) {
  cli::RunOptions options;
  options.file = path("diagrams/scenarios/wander.scenario.json");
  options.duration = seconds;
  return options;
}

// wander.scenario.json with robot r1's "params" set, its diagrams by absolute path.
std::string wander_with_r1_params(const nlohmann::ordered_json& params) {
  auto scenario = nlohmann::ordered_json::parse(
      testing::read_text(path("diagrams/scenarios/wander.scenario.json")));
  for (auto& robot : scenario["robots"]) {
    robot["diagram"] =
        (fs::path(path("diagrams/scenarios")) / robot["diagram"].get<std::string>()).string();
    if (robot["name"] == "r1") robot["params"] = params;
  }
  auto file = testing::scratch_dir("params") / "wander.scenario.json";
  std::ofstream(file) << scenario.dump(2);
  return file.string();
}

TEST(CliRunScenario, AParamOverrideChangesTheRunAsTheScenarioFileWould) {
  const auto plain = run_summary(wander(5));
  auto overridden_options = wander(5);
  overridden_options.params = {"r1.cruise=0.3"};
  const auto overridden = run_summary(overridden_options);
  auto from_file_options = wander(5);
  from_file_options.file = wander_with_r1_params({{"cruise", 0.3}});
  const auto from_file = run_summary(from_file_options);

  ASSERT_TRUE(plain.contains("trajectory_hash"));
  EXPECT_NE(overridden["trajectory_hash"], plain["trajectory_hash"]);
  EXPECT_EQ(overridden["trajectory_hash"], from_file["trajectory_hash"]);
  EXPECT_EQ(overridden["world_hash"], from_file["world_hash"]);

  // An override of a parameter the file sets wins over the file: r3 cruises at 0.4 there.
  auto r3 = wander(5);
  r3.params = {"r3.cruise=0.5"};
  auto as_default = wander(5);
  as_default.file = wander_with_r1_params(nlohmann::ordered_json::object());
  EXPECT_NE(run_summary(r3)["trajectory_hash"], run_summary(as_default)["trajectory_hash"]);
}

// The instance column (the fourth) of each line of a trace file.
std::map<std::string, size_t> traced_instances(const fs::path& file) {
  std::map<std::string, size_t> count;
  std::istringstream lines(testing::read_text(file));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string field;
    for (int k = 0; k < 4 && std::getline(fields, field, '\t'); ++k) {
    }
    ++count[field];
  }
  return count;
}

TEST(CliRunScenario, TraceWritesTheChosenRobotsWavesAndChangesNothing) {
  const auto dir = testing::scratch_dir("trace");
  const auto plain = run_summary(wander(1));

  auto all = wander(1);
  all.trace_path = (dir / "all.tsv").string();
  const auto traced = run_summary(all);
  EXPECT_EQ(traced["trajectory_hash"], plain["trajectory_hash"]);
  EXPECT_EQ(traced["waves"], plain["waves"]);
  auto everyone = traced_instances(dir / "all.tsv");
  EXPECT_EQ(everyone.size(), 4u);
  for (const char* robot : {"r1", "r2", "r3", "r4"}) EXPECT_GT(everyone[robot], 10u) << robot;

  auto chosen = wander(1);
  chosen.trace_path = (dir / "r2.tsv").string();
  chosen.trace_robots = {"r2", "r4"};
  run_summary(chosen);
  auto two = traced_instances(dir / "r2.tsv");
  EXPECT_EQ(two.size(), 2u);
  EXPECT_EQ(two["r2"], everyone["r2"]);
  EXPECT_EQ(two["r4"], everyone["r4"]);
}

TEST(CliRunScenario, CtrlCStopsTheRunKeepsWhatItDidAndExits130) {
  const auto dir = testing::scratch_dir("sigint");
  const std::string binary = (fs::path(FORMICA_BINARY_DIR) / "cli" / "formica").string();
  const std::string scenario = path("diagrams/scenarios/paper.scenario.json");
  const std::string out = (dir / "run").string();
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen((dir / "stderr").c_str(), "w", stderr);
    execl(binary.c_str(), binary.c_str(), "run", scenario.c_str(), "--out", out.c_str(),
          "--duration", "100000", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Rows on disk: the run is under way and its handler is in place.
  const auto csv = dir / "run" / "trajectory.csv";
  for (int i = 0; i < 600 && !(fs::exists(csv) && fs::file_size(csv) > 1000); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), cli::kExitInterrupted);
  EXPECT_NE(testing::read_text(dir / "stderr").find("stopped at t = "), std::string::npos);
  auto summary =
      nlohmann::json::parse(testing::read_text(dir / "run" / "summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object());
  EXPECT_LT(summary["duration"].get<double>(), 100000.0);
}

}  // namespace
}  // namespace formica
