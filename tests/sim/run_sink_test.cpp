// A run's outputs are streamed, not held (docs/runs.md): sinks receive rows and events
// while the run is in progress, the files on disk hold the run so far (a stopped run leaves
// valid partial files), the file sink writes exactly what a memory sink receives, and the
// runner's memory does not grow with the run's length.
#include "sim/run_sink.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blocks/library.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

namespace fs = std::filesystem;

ScenarioSpec load(const char* name) {
  Diagnostics diags;
  auto spec = load_scenario_file(
      (formica::testing::source_dir() / "diagrams" / "scenarios" / name).string(), diags);
  EXPECT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  return spec ? *spec : ScenarioSpec{};
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const char* name) {
  fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

// Stops the run at the first row at or after `at`, noting where the run was then.
struct StopAt : RunSink {
  ScenarioRunner* runner = nullptr;
  Time at = 0;
  size_t rows = 0;
  size_t events = 0;
  Time world_time_at_first_row_after_1s = -1;
  void row(const TrajectoryRow& r) override {
    ++rows;
    if (r.t >= kSecond && world_time_at_first_row_after_1s < 0) {
      world_time_at_first_row_after_1s = runner->world().now();
    }
    if (r.t >= at) runner->request_stop();
  }
  void event(const RunEvent&) override { ++events; }
};

TEST(RunSink, ReceivesRowsWhileTheRunIsInProgressAndCanStopIt) {
  ScenarioSpec spec = load("wander.scenario.json");
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  StopAt stop;
  stop.runner = &runner;
  stop.at = from_seconds(2);
  MemorySink memory;
  runner.add_sink(stop);
  runner.add_sink(memory);
  runner.run();
  // The row of t = 1 s came while the world stood at 1 s, not at the end of the run.
  EXPECT_EQ(stop.world_time_at_first_row_after_1s, from_seconds(1));
  // The sink stopped the run at 2 s: the rows of t = 0, 0.1, ..., 2.0 for four robots.
  EXPECT_TRUE(runner.stop_requested());
  EXPECT_EQ(runner.world().now(), from_seconds(2));
  EXPECT_EQ(stop.rows, 4u * 21u);
  EXPECT_EQ(runner.rows_recorded(), 4u * 21u);
  // A stopped run stays stopped.
  runner.run();
  EXPECT_EQ(runner.world().now(), from_seconds(2));
  // Nothing is summarised before finish(); then once.
  EXPECT_FALSE(memory.final_summary);
  EXPECT_FALSE(memory.ended);
  runner.finish();
  runner.finish();
  ASSERT_TRUE(memory.final_summary);
  EXPECT_TRUE(memory.ended);
  EXPECT_DOUBLE_EQ(memory.final_summary->duration, 2.0);
  EXPECT_EQ(memory.header.robots.size(), 4u);
  EXPECT_EQ(memory.header.robots[2].name, "r3");
  EXPECT_EQ(memory.rows.size(), stop.rows);
}

// Reads trajectory.csv from disk while the run is at `at`.
struct PeekAt : RunSink {
  fs::path file;
  Time at = 0;
  std::string seen;
  void row(const TrajectoryRow& r) override {
    if (r.t == at && r.robot == 0) seen = read(file);
  }
};

TEST(RunFileSink, TheFilesHoldTheRunSoFarAndAStoppedRunLeavesValidPartialFiles) {
  // The paper's scenario up to 16 s: formation switches, diagram messages (events) and rows.
  ScenarioSpec spec = load("paper.scenario.json");
  fs::path dir = fresh_dir("formica-stream-test");
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  auto files = std::make_unique<RunFileSink>(dir.string());
  MemorySink memory;
  PeekAt peek;
  peek.file = dir / "trajectory.csv";
  peek.at = from_seconds(10);
  StopAt stop;
  stop.runner = &runner;
  stop.at = from_seconds(16);
  runner.add_sink(*files);
  runner.add_sink(memory);
  runner.add_sink(peek);
  runner.add_sink(stop);
  runner.run();
  ASSERT_EQ(runner.world().now(), from_seconds(16));
  EXPECT_EQ(files->error(), "");

  // At 10 s the file on disk already held the rows up to at least 9 s, in whole lines.
  ASSERT_FALSE(peek.seen.empty());
  EXPECT_EQ(peek.seen.back(), '\n');
  EXPECT_NE(peek.seen.find("\n9.000000,leader,"), std::string::npos);
  EXPECT_EQ(peek.seen.find("\n10.100000,"), std::string::npos);
  const std::string whole_csv = memory.trajectory_csv();
  EXPECT_EQ(whole_csv.compare(0, peek.seen.size(), peek.seen), 0)
      << "what is on disk is the start of the trajectory";

  // Stopped and never finished: the sink goes away (a killed run's files stay as the last
  // flush left them). Both files are whole lines, the start of the run.
  files.reset();
  const std::string csv = read(dir / "trajectory.csv");
  const std::string jsonl = read(dir / "events.jsonl");
  EXPECT_EQ(csv, whole_csv);
  EXPECT_EQ(jsonl, memory.events_jsonl());
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "no summary for an unfinished run";
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "t,robot,x,z,heading,left,right,formation,target_x,target_z,error");
  size_t rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 10) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4u * 161u);
  std::istringstream events(jsonl);
  size_t switches = 0;
  while (std::getline(events, line)) {
    auto j = nlohmann::json::parse(line);  // throws, failing the test, on half a line
    switches += j["kind"] == "formation";
  }
  EXPECT_GE(switches, 4u) << "the leader and its followers switched at 14.3 s";
}

TEST(RunFileSink, WritesWhatAMemorySinkReceivesAndTheSummaryAtTheEnd) {
  ScenarioSpec spec = load("wander.scenario.json");
  spec.duration = from_seconds(4);
  fs::path dir = fresh_dir("formica-files-test");
  // An old summary in the folder is not left beside the new trajectory.
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << "{\"scenario\": \"an earlier run\"}\n";
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok());
  RunFileSink files(dir.string());
  MemorySink memory;
  FanOutSink both;
  both.add(files);
  both.add(memory);
  runner.add_sink(both);
  runner.start();
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  runner.run();
  runner.finish();
  ASSERT_EQ(files.error(), "");
  EXPECT_EQ(read(dir / "trajectory.csv"), memory.trajectory_csv());
  EXPECT_EQ(read(dir / "events.jsonl"), memory.events_jsonl());
  ASSERT_TRUE(memory.final_summary);
  EXPECT_EQ(read(dir / "summary.json"), memory.final_summary->to_json().dump(2) + "\n");
  EXPECT_EQ(memory.final_summary->trajectory_hash, runner.summary()["trajectory_hash"]);
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
  EXPECT_EQ(memory.rows.size(), 4u * 41u);
}

TEST(RunFileSink, ReportsAFolderItCannotWrite) {
  ScenarioSpec spec = load("wander.scenario.json");
  spec.duration = from_seconds(0.5);
  fs::path file = fresh_dir("formica-not-a-folder");
  std::ofstream(file) << "a file where the folder should be\n";
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  RunFileSink files(file.string());
  runner.add_sink(files);
  runner.run();
  runner.finish();
  EXPECT_NE(files.error(), "");
}

// The runner's heap does not grow with the run: ten times the simulated time, the same
// memory. A runner that kept its rows (about 100 bytes each, 40 a second here) or its
// events would grow by megabytes.
TEST(ScenarioRunner, MemoryStaysFlatInALongRun) {
  ScenarioSpec spec = load("wander.scenario.json");
  spec.duration = from_seconds(400);
  Diagnostics diags;
  ScenarioRunner runner(spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok());
  struct Count : RunSink {
    size_t rows = 0;
    void row(const TrajectoryRow&) override { ++rows; }
  } count;
  runner.add_sink(count);
  // Bytes in use: the arena's, and the big blocks malloc maps on their own (a growing
  // vector's storage soon is one).
  auto heap = [] {
    const auto m = mallinfo2();
    return m.uordblks + m.hblkhd;
  };
  runner.run(from_seconds(40));  // every robot has scanned, turned and met a wall
  const size_t before = heap();
  if (before == 0) GTEST_SKIP() << "the allocator does not report its use (a sanitizer build)";
  runner.run();
  const size_t after = heap();
  EXPECT_EQ(count.rows, 4u * 4001u);
  EXPECT_LT(after, before + 64 * 1024) << "the heap grew by " << (after - before) << " bytes";
}

TEST(TrajectorySvgSink, KeepsAtMostMaxPointsARobotAndEndsWhereTheRobotIs) {
  RunHeader header;
  header.scenario = "soak";
  header.robots = {{"r1", "red"}};
  TrajectorySvgSink picture;
  picture.begin(header);
  const size_t n = 5 * TrajectorySvgSink::kMaxPoints + 7;
  for (size_t k = 0; k < n; ++k) {
    TrajectoryRow row;
    row.t = static_cast<Time>(k) * 100 * kMillisecond;
    row.pose = {0.001 * static_cast<double>(k), 0, 0};
    picture.row(row);
  }
  EXPECT_LE(picture.points(0), TrajectorySvgSink::kMaxPoints);
  EXPECT_GE(picture.points(0), TrajectorySvgSink::kMaxPoints / 2);
  std::string svg = picture.svg();
  // The path ends at the last row: x = 0.001 (n - 1), drawn at (max_x - x) * scale px
  // from the plot's right edge (0.5 m of margin), and z = 0 as far from its top.
  size_t end = svg.find("\" fill=\"none\"");
  ASSERT_NE(end, std::string::npos);
  char last[32];
  std::snprintf(last, sizeof last, "%.2f,%.2f ", 0.5 * picture.scale(), 0.5 * picture.scale());
  EXPECT_EQ(svg.substr(end - std::strlen(last), std::strlen(last)), last);
  // The robot drawn every 5 s would be 1 in 50 rows: at most kMaxBodies of them.
  size_t bodies = 0;
  for (size_t at = svg.find("fill-opacity"); at != std::string::npos;
       at = svg.find("fill-opacity", at + 1)) {
    ++bodies;
  }
  EXPECT_LE(bodies, TrajectorySvgSink::kMaxBodies);
  EXPECT_GT(bodies, TrajectorySvgSink::kMaxBodies / 2);
}

TEST(TrajectorySvgSink, AShortRunKeepsEveryRow) {
  RunHeader header;
  header.robots = {{"r1", "red"}, {"r2", "blue"}};
  TrajectorySvgSink picture;
  picture.begin(header);
  for (int k = 0; k < 100; ++k) {
    for (int r = 0; r < 2; ++r) {
      TrajectoryRow row;
      row.t = k * 100 * kMillisecond;
      row.robot = r;
      row.pose = {double(r), 0.01 * k, 0};
      picture.row(row);
    }
  }
  EXPECT_EQ(picture.points(0), 100u);
  EXPECT_EQ(picture.points(1), 100u);
}

}  // namespace
}  // namespace formica::sim
