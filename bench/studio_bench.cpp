// The studio's streaming cost (issue "Formica Studio", Performance; docs/performance.md,
// "Studio: streaming cost"): the paper scenario run to its end headless, as `formica run
// --out` does (a ScenarioRunner writing the run folder), and in a studio LiveRun at speed 0
// (as fast as it goes) with one stream subscribed to the leader (its laser and wires in the
// frames), drained by a thread the way the server's event stream does (Stream::next).
// Each iteration runs both, in the same process, the order alternating. Counters:
//   headless_s, studio_s       wall seconds to the end of the run
//   headless_rtf, studio_rtf   simulated seconds per wall second
//   ratio                      studio_rtf / headless_rtf (the target: >= 0.90)
//   cpu_ratio                  headless_cpu_s / studio_cpu_s: the process's CPU seconds
//                              (every thread), steadier than wall time on a shared machine
//   frames                     frames the stream delivered
// Run with --benchmark_repetitions=7 and read the medians.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <thread>

#include "blocks/library.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "studio/server/live_run.h"

namespace formica {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

const std::string kPaper =
    std::string(FORMICA_SOURCE_DIR) + "/diagrams/scenarios/paper.scenario.json";

fs::path out_dir(const char* name) {
  fs::path dir =
      fs::temp_directory_path() / ("formica-studio-bench-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

// Wall seconds to run the paper scenario to its end and write its folder; `hash` its
// trajectory hash.
double headless_seconds(std::string& hash) {
  Diagnostics diags;
  auto spec = sim::load_scenario_file(kPaper, diags);
  if (!spec) throw std::runtime_error(format_diagnostics(diags));
  const auto t0 = Clock::now();
  sim::ScenarioRunner runner(*spec, standard_library(), diags);
  sim::RunFileSink files(out_dir("headless").string());
  runner.add_sink(files);
  runner.start();
  runner.run();
  runner.finish();
  const auto t1 = Clock::now();
  hash = runner.summary()["trajectory_hash"];
  return std::chrono::duration<double>(t1 - t0).count();
}

// The trajectory hash in a "finished" event's summary.
std::string finished_hash(const std::string& text) {
  size_t at = text.find("event: finished\ndata: ");
  size_t from = at + std::string_view("event: finished\ndata: ").size();
  auto data = nlohmann::json::parse(text.substr(from, text.find('\n', from) - from));
  return data["summary"]["trajectory_hash"];
}

// Wall seconds for a LiveRun at full speed to finish, with one drained stream on the leader;
// the frames it delivered, and the run's trajectory hash.
double studio_seconds(size_t& frames, std::string& hash) {
  Diagnostics diags;
  const auto t0 = Clock::now();
  auto run = studio::LiveRun::create(1, kPaper, out_dir("studio").string(), diags);
  if (!run) throw std::runtime_error(format_diagnostics(diags));
  auto stream = run->subscribe("leader");
  Clock::time_point finished;
  frames = 0;
  std::thread tab([&] {
    for (;;) {
      std::string text = stream->next(std::chrono::milliseconds(250));
      for (size_t at = text.find("event: frame"); at != std::string::npos;
           at = text.find("event: frame", at + 1)) {
        ++frames;
      }
      if (text.find("event: finished") != std::string::npos) {
        finished = Clock::now();
        hash = finished_hash(text);
        return;
      }
    }
  });
  run->set_speed(0);
  run->play();
  tab.join();
  return std::chrono::duration<double>(finished - t0).count();
}

void BM_StudioStreamingCost(benchmark::State& state) {
  Diagnostics diags;
  const double simulated = to_seconds(sim::load_scenario_file(kPaper, diags)->duration);
  static int round = 0;
  double headless = 0, studio = 0, headless_cpu = 0, studio_cpu = 0;
  size_t frames = 0;
  std::string headless_hash, studio_hash;
  auto run_headless = [&] {
    const double c0 = process_cpu_seconds();
    headless = headless_seconds(headless_hash);
    headless_cpu = process_cpu_seconds() - c0;
  };
  auto run_studio = [&] {
    const double c0 = process_cpu_seconds();
    studio = studio_seconds(frames, studio_hash);
    studio_cpu = process_cpu_seconds() - c0;
  };
  for (auto _ : state) {
    if (round++ % 2 == 0) {
      run_headless();
      run_studio();
    } else {
      run_studio();
      run_headless();
    }
  }
  // Both ran the whole scenario, the same run.
  if (headless_hash != studio_hash)
    state.SkipWithError("the studio's run differs from the headless one");
  state.counters["headless_s"] = headless;
  state.counters["studio_s"] = studio;
  state.counters["headless_rtf"] = simulated / headless;
  state.counters["studio_rtf"] = simulated / studio;
  state.counters["ratio"] = headless / studio;
  state.counters["headless_cpu_s"] = headless_cpu;
  state.counters["studio_cpu_s"] = studio_cpu;
  state.counters["cpu_ratio"] = headless_cpu / studio_cpu;
  state.counters["frames"] = double(frames);
}
BENCHMARK(BM_StudioStreamingCost)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace formica
