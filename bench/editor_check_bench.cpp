// The editor's live check (issue "Formica Studio, part 2", point 5: within 200 ms for the
// follower diagram; docs/performance.md, "Studio: the editor's check"). BM_EditorCheck is
// the real round trip the page makes on every edit: POST /api/check to a StudioServer on
// loopback with the follower's text, answered with its diagnostics and its diagram view.
// BM_FormicaCheck, the baseline in the same run, is what `formica check FILE` does for the
// same file (sim::check_file). Read the medians of --benchmark_repetitions=9; the ratio
// editor / check is the server's own cost (HTTP, JSON, the view).
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sim/file_check.h"
#include "studio/server/studio_server.h"

namespace formica {
namespace {

const std::string kSource = FORMICA_SOURCE_DIR;
const std::string kFollower = "diagrams/follower.diagram.json";

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_FormicaCheck(benchmark::State& state) {
  const std::string path = kSource + "/" + kFollower;
  for (auto _ : state) {
    Diagnostics diags = sim::check_file(path);
    if (diags.has_errors()) state.SkipWithError("the follower does not check");
    benchmark::DoNotOptimize(diags);
  }
}
BENCHMARK(BM_FormicaCheck)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EditorCheck(benchmark::State& state) {
  studio::StudioServer server({.dir = kSource, .port = 0, .token = "bench"});
  std::string error;
  if (!server.listen(error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::thread serving([&] { server.serve(); });
  httplib::Client client("127.0.0.1", server.port());
  client.set_default_headers({{"X-Formica-Token", "bench"}});
  const std::string body =
      nlohmann::json{{"path", kFollower}, {"text", read_all(kSource + "/" + kFollower)}}.dump();
  double server_ms = 0;
  for (auto _ : state) {
    auto res = client.Post("/api/check", body, "application/json");
    if (!res || res->status != 200) {
      state.SkipWithError("POST /api/check failed");
      break;
    }
    auto got = nlohmann::json::parse(res->body);
    if (!got["ok"].get<bool>()) state.SkipWithError("the follower does not check");
    server_ms += got["ms"].get<double>();
  }
  state.counters["server_ms"] = benchmark::Counter(server_ms, benchmark::Counter::kAvgIterations);
  server.stop();
  serving.join();
}
BENCHMARK(BM_EditorCheck)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace formica
