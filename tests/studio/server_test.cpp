// The studio server over HTTP: who may talk to it, what it reads, and runs with their
// streams (docs/studio-api.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "cli/commands.h"
#include "studio_test_util.h"

namespace formica::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char* kPaper = "diagrams/scenarios/paper.scenario.json";

TEST(StudioServer, EveryRequestWithoutTheTokenIsRefused) {
  LiveStudio studio(studio_project("token"));
  ASSERT_TRUE(studio.ok());
  auto anonymous = studio.client(false);
  for (const char* path : {"/", "/index.html", "/api/project", "/api/runs",
                           "/api/file?path=diagrams/leader.diagram.json"}) {
    auto r = anonymous->Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
  }
  auto wrong = anonymous->Get("/api/project", {{"X-Formica-Token", "guess"}});
  EXPECT_EQ(wrong->status, 403);
  EXPECT_EQ(studio.client()->Get("/api/project")->status, 200);
}

// Debian's cpp-httplib compresses with brotli at its best quality on every request (seconds
// for the bundle); on loopback the server answers uncompressed whatever the browser accepts.
TEST(StudioServer, AnswersUncompressedWhateverTheClientAccepts) {
  LiveStudio studio(studio_project("encoding"));
  ASSERT_TRUE(studio.ok());
  auto c = studio.client();
  c->set_decompress(false);
  for (const char* encodings : {"gzip, deflate, br", "br", "gzip"}) {
    auto r = c->Get("/api/catalog", {{"Accept-Encoding", encodings}});
    ASSERT_TRUE(r) << encodings;
    EXPECT_EQ(r->status, 200) << encodings;
    EXPECT_FALSE(r->has_header("Content-Encoding")) << encodings;
    EXPECT_TRUE(nlohmann::json::accept(r->body)) << encodings;
  }
}

TEST(StudioServer, TheTokenInTheUrlSetsACookieThatLaterRequestsUse) {
  LiveStudio studio(studio_project("cookie"));
  auto c = studio.client(false);
  auto page = c->Get("/?token=t0k3n");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  std::string cookie = page->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("formica_token=t0k3n"), std::string::npos);
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  auto later = c->Get("/api/project", {{"Cookie", "formica_token=t0k3n"}});
  EXPECT_EQ(later->status, 200);
}

TEST(StudioServer, AForeignHostOrOriginIsRefusedEvenWithTheToken) {
  LiveStudio studio(studio_project("origin"));
  auto c = studio.client();
  // DNS rebinding: the browser names the attacker's host.
  auto rebound =
      c->Get("/api/project", {{"Host", "evil.example:" + std::to_string(studio.port())}});
  EXPECT_EQ(rebound->status, 403);
  auto cross =
      c->Post("/api/runs", {{"Origin", "http://evil.example"}},
              R"({"scenario": "diagrams/scenarios/paper.scenario.json"})", "application/json");
  EXPECT_EQ(cross->status, 403);
  std::string own = "http://127.0.0.1:" + std::to_string(studio.port());
  auto same = c->Get("/api/project", {{"Origin", own}});
  EXPECT_EQ(same->status, 200);
}

TEST(StudioServer, NoFileOutsideTheProjectIsRead) {
  fs::path dir = studio_project("traversal");
  fs::create_symlink("/etc", dir / "etc-link");
  LiveStudio studio(dir);
  auto c = studio.client();
  for (const char* path : {"/api/file?path=../../etc/passwd", "/api/file?path=%2Fetc%2Fpasswd",
                           "/api/file?path=etc-link/passwd", "/api/file?path=diagrams/../../x"}) {
    auto r = c->Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
  auto runs = c->Post("/api/runs", R"({"scenario": "../../etc/passwd"})", "application/json");
  EXPECT_EQ(runs->status, 403);
  auto inside = c->Get("/api/file?path=diagrams/leader.diagram.json");
  EXPECT_EQ(inside->status, 200);
  EXPECT_NE(inside->body.find("formica-diagram/1"), std::string::npos);
}

TEST(StudioServer, ABrokenScenarioGivesItsDiagnosticsAndTheServerGoesOn) {
  fs::path dir = studio_project("broken");
  std::ofstream(dir / "diagrams/scenarios/broken.scenario.json")
      << R"({"format": "formica-scenario/1", "name": "broken", "robots": [{"name": "r", "diagram": "missing.diagram.json"}]})";
  std::ofstream(dir / "diagrams/scenarios/garbage.scenario.json") << "{ not json";
  LiveStudio studio(dir);
  auto c = studio.client();
  for (const char* file : {"broken", "garbage"}) {
    std::string body =
        std::string(R"({"scenario": "diagrams/scenarios/)") + file + R"(.scenario.json"})";
    auto r = c->Post("/api/runs", body, "application/json");
    ASSERT_TRUE(r) << file;
    EXPECT_EQ(r->status, 422) << file;
    auto j = json_of(r);
    ASSERT_TRUE(j.contains("diagnostics")) << r->body;
    EXPECT_FALSE(j["diagnostics"].empty()) << file;
  }
  auto bad_body = c->Post("/api/runs", "[1, 2", "application/json");
  EXPECT_EQ(bad_body->status, 400);
  auto project = json_of(c->Get("/api/project"));
  bool listed = false;
  for (auto& f : project["files"]) {
    if (f["path"] == "diagrams/scenarios/broken.scenario.json") listed = f["errors"] > 0;
  }
  EXPECT_TRUE(listed);
  EXPECT_EQ(
      c->Post("/api/runs", std::string(R"({"scenario": ")") + kPaper + "\"}", "application/json")
          ->status,
      201);
}

TEST(StudioServer, AHalfImportedVplDiagramDoesNotStartARun) {
  fs::path dir = studio_project("vpl-unsupported");
  std::ofstream(dir / "diagrams/half.diagram.json") << R"({"format": "formica-diagram/1",
    "name": "half", "blocks": [{"id": "begin", "type": "flow.start"},
    {"id": "tone", "type": "vpl.unsupported", "params": {"service": "LEGO NXT Brick",
     "operation": "PlayTone"}}], "wires": [{"from": "begin.out", "to": "tone.in"}]})";
  std::ofstream(dir / "diagrams/scenarios/half.scenario.json")
      << R"({"format": "formica-scenario/1", "name": "half", "robots": [{"name": "r",
       "diagram": "../half.diagram.json"}]})";
  LiveStudio studio(dir);
  auto c = studio.client();
  auto r = c->Post("/api/runs", R"({"scenario": "diagrams/scenarios/half.scenario.json"})",
                   "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  bool refused = false;
  const auto answer = json_of(r);
  for (const auto& d : answer["diagnostics"]) {
    refused = refused || (d["code"] == "E081" && d["block"] == "tone");
  }
  EXPECT_TRUE(refused) << r->body;
  // The editor still opens it: checking it only warns.
  auto file = c->Get("/api/file?path=diagrams/half.diagram.json");
  EXPECT_EQ(file->status, 200);
}

// Reads the stream until `done` says so about an event, or 20 s pass.
bool read_stream(httplib::Client& c, const std::string& path,
                 const std::function<bool(const std::string& name, const nlohmann::json&)>& done) {
  std::string buffer;
  bool finished = false;
  auto start = std::chrono::steady_clock::now();
  c.Get(path, [&](const char* data, size_t n) {
    buffer.append(data, n);
    for (size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
      std::string block = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      if (!block.starts_with("event: ")) continue;
      size_t nl = block.find('\n');
      std::string name = block.substr(7, nl - 7);
      auto data_json = nlohmann::json::parse(block.substr(nl + 7), nullptr, false);
      if (done(name, data_json)) finished = true;
    }
    return !finished && std::chrono::steady_clock::now() - start < 20s;
  });
  return finished;
}

TEST(StudioServer, ARunStreamsItsHeaderFramesAndEventsAsItGoes) {
  LiveStudio studio(studio_project("stream"));
  auto c = studio.client();
  auto created = c->Post(
      "/api/runs", std::string(R"({"scenario": ")") + kPaper + R"(", "speed": 20, "play": true})",
      "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  int id = json_of(created)["id"];
  bool header = false;
  double last_t = -1;
  int frames = 0;
  bool moved = false;
  std::vector<double> first_x;
  bool saw_event = false;
  read_stream(*c, "/api/runs/" + std::to_string(id) + "/stream?robot=leader",
              [&](const std::string& name, const nlohmann::json& data) {
                if (name == "header") {
                  header = data["robots"].size() == 4 && data["robots"][0]["name"] == "leader";
                }
                if (name == "event") saw_event = true;
                if (name != "frame") return false;
                ++frames;
                EXPECT_GE(data["t"].get<double>(), last_t);
                last_t = data["t"];
                std::vector<double> xs;
                for (auto& r : data["robots"]) xs.push_back(r["x"]);
                if (first_x.empty()) first_x = xs;
                moved = moved || xs != first_x;
                EXPECT_EQ(data["laser"]["robot"], "leader");
                return moved && last_t > 2 && saw_event;
              });
  EXPECT_TRUE(header);
  EXPECT_GT(frames, 2);
  EXPECT_TRUE(moved);
  EXPECT_TRUE(saw_event);
  // The run writes the same files as `formica run --out`.
  auto status = json_of(c->Get("/api/runs/" + std::to_string(id)));
  fs::path out = status["out"].get<std::string>();
  EXPECT_TRUE(fs::exists(out / "trajectory.csv")) << out;
  EXPECT_TRUE(fs::exists(out / "events.jsonl")) << out;
}

TEST(StudioServer, ControlsPauseStepAndStopARun) {
  LiveStudio studio(studio_project("controls"));
  auto c = studio.client();
  auto created =
      c->Post("/api/runs", std::string(R"({"scenario": ")") + kPaper + "\"}", "application/json");
  std::string base = "/api/runs/" + std::to_string(json_of(created)["id"].get<int>());
  auto control = [&](const std::string& body) {
    return json_of(c->Post(base + "/control", body, "application/json"));
  };
  EXPECT_EQ(json_of(c->Get(base))["state"], "paused");
  control(R"({"action": "step", "seconds": 0.5})");
  // The step runs on the run's thread; wait for its frame.
  double t = 0;
  for (int i = 0; i < 200 && t < 0.5; ++i) {
    std::this_thread::sleep_for(20ms);
    t = json_of(c->Get(base))["t"];
  }
  EXPECT_NEAR(t, 0.5, 1e-9);
  std::this_thread::sleep_for(100ms);
  EXPECT_NEAR(json_of(c->Get(base))["t"].get<double>(), 0.5, 1e-9);  // paused after the step
  auto bad = c->Post(base + "/control", R"({"action": "fly"})", "application/json");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("fly"), std::string::npos);
  EXPECT_EQ(
      c->Post(base + "/control", R"({"action": "speed", "value": -1})", "application/json")->status,
      400);
  EXPECT_EQ(control(R"({"action": "stop"})")["state"], "finished");
  EXPECT_EQ(c->Post("/api/runs/99/control", R"({"action": "play"})", "application/json")->status,
            404);
  EXPECT_EQ(c->Delete(base)->status, 200);
  EXPECT_EQ(c->Get(base)->status, 404);
}

TEST(StudioServer, AClientThatGoesAwayMidStreamIsForgotten) {
  LiveStudio studio(studio_project("disconnect"));
  auto c = studio.client();
  auto created = c->Post(
      "/api/runs", std::string(R"({"scenario": ")") + kPaper + R"(", "speed": 0, "play": true})",
      "application/json");
  int id = json_of(created)["id"];
  std::string path = "/api/runs/" + std::to_string(id) + "/stream";
  int chunks = 0;
  // The client stops reading after a few chunks and closes the connection.
  auto quitter = studio.client();
  quitter->Get(path, [&](const char*, size_t) { return ++chunks < 3; });
  EXPECT_GE(chunks, 3);
  // The server notices at its next write and lets the stream go; the run goes on.
  auto status = json_of(c->Get("/api/runs/" + std::to_string(id)));
  double t0 = status["t"];
  double t1 = t0;
  for (int i = 0; i < 100 && t1 <= t0; ++i) {
    std::this_thread::sleep_for(20ms);
    t1 = json_of(c->Get("/api/runs/" + std::to_string(id)))["t"];
  }
  EXPECT_GT(t1, t0);
  int streams = 1;
  for (int i = 0; i < 100 && streams > 0; ++i) {
    std::this_thread::sleep_for(20ms);
    streams = json_of(c->Get("/api/runs/" + std::to_string(id)))["streams"];
  }
  EXPECT_EQ(streams, 0);
  EXPECT_EQ(c->Get("/api/project")->status, 200);
}

TEST(StudioServer, TwoTabsSeeTheSameRunAndClosingOneLeavesTheOther) {
  LiveStudio studio(studio_project("tabs"));
  auto c = studio.client();
  auto created = c->Post(
      "/api/runs", std::string(R"({"scenario": ")") + kPaper + R"(", "speed": 5, "play": true})",
      "application/json");
  std::string path = "/api/runs/" + std::to_string(json_of(created)["id"].get<int>()) + "/stream";
  double first_t = -1;
  std::thread first([&] {
    auto tab = studio.client();
    read_stream(*tab, path, [&](const std::string& name, const nlohmann::json& data) {
      if (name == "frame") first_t = data["t"];
      return first_t > 0.5;  // then this tab goes away
    });
  });
  std::vector<double> second_t;
  auto tab = studio.client();
  read_stream(*tab, path, [&](const std::string& name, const nlohmann::json& data) {
    if (name == "frame") second_t.push_back(data["t"]);
    return !second_t.empty() && second_t.back() > first_t + 1 && first_t > 0.5;
  });
  first.join();
  ASSERT_GE(second_t.size(), 3u);
  EXPECT_GT(second_t.back(), first_t + 1);  // the second tab went on after the first left
  EXPECT_TRUE(std::is_sorted(second_t.begin(), second_t.end()));
}

TEST(StudioServer, ABusyPortIsAClearError) {
  LiveStudio first(studio_project("busy"));
  ASSERT_TRUE(first.ok());
  studio::StudioServer second({.dir = studio_project("busy2"), .port = first.port()});
  std::string error;
  EXPECT_FALSE(second.listen(error));
  EXPECT_NE(error.find(std::to_string(first.port())), std::string::npos) << error;
  EXPECT_NE(error.find("busy"), std::string::npos) << error;
}

}  // namespace
}  // namespace formica::testing

namespace formica::testing {
namespace {

// POSTs `body` to the run's `what` and returns the reply.
httplib::Result post(httplib::Client& c, int run, const std::string& what,
                     const std::string& body) {
  return c.Post("/api/runs/" + std::to_string(run) + "/" + what, body, "application/json");
}

int create_run(httplib::Client& c, const std::string& scenario, const std::string& extra = "") {
  auto r =
      c.Post("/api/runs", R"({"scenario": ")" + scenario + "\"" + extra + "}", "application/json");
  return r && r->status == 201 ? json_of(r)["id"].get<int>() : -1;
}

// Waits until the run's simulated time reaches t (or 20 s pass); returns its status.
nlohmann::json wait_for_time(httplib::Client& c, int run, double t) {
  nlohmann::json status;
  for (int i = 0; i < 1000; ++i) {
    status = json_of(c.Get("/api/runs/" + std::to_string(run)));
    if (status["t"].get<double>() >= t - 1e-9 || status["state"] == "finished") break;
    std::this_thread::sleep_for(20ms);
  }
  return status;
}

TEST(StudioServer, TheLiveOperatorDrivesAndItsInputsReplayHeadlessToTheSameHash) {
  fs::path dir = studio_project("operator");
  LiveStudio studio(dir);
  auto c = studio.client();
  int id = create_run(*c, "diagrams/scenarios/drive.scenario.json");
  ASSERT_GT(id, 0);
  auto header = json_of(c->Get("/api/runs/" + std::to_string(id)))["header"];
  EXPECT_EQ(header["operator"]["live"], true);
  EXPECT_EQ(header["operator"]["buttons"], nlohmann::json({"line", "square"}));
  EXPECT_EQ(header["operator"]["axes"], nlohmann::json({"forward", "turn"}));
  ASSERT_EQ(post(*c, id, "operator", R"({"axes": {"forward": 0.5, "turn": 0.4}})")->status, 200);
  post(*c, id, "control", R"({"action": "step", "seconds": 3})");
  wait_for_time(*c, id, 3);
  ASSERT_EQ(
      post(*c, id, "operator", R"({"axes": {"turn": -0.4}, "buttons": {"line": true}})")->status,
      200);
  post(*c, id, "control", R"({"action": "step", "seconds": 2})");
  wait_for_time(*c, id, 5);
  auto bad = post(*c, id, "operator", R"({"axes": {"forward": 7}})");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("forward"), std::string::npos) << bad->body;
  auto stopped = json_of(post(*c, id, "control", R"({"action": "stop"})"));
  ASSERT_EQ(stopped["state"], "finished");
  fs::path out = stopped["out"].get<std::string>();
  std::string inputs = read_text(out / "inputs.jsonl");
  EXPECT_EQ(std::count(inputs.begin(), inputs.end(), '\n'), 2) << inputs;
  // The leader drove off (it stands still without the operator) ...
  std::string rows = read_text(out / "trajectory.csv");
  size_t leader = rows.rfind(",leader,");
  ASSERT_NE(leader, std::string::npos);
  double x = std::stod(rows.substr(leader + 8));
  double z = std::stod(rows.substr(rows.find(',', leader + 8) + 1));
  EXPECT_GT(std::hypot(x, z), 0.5) << rows.substr(leader, 80);
  auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  // ... and what the operator did makes the same run headless.
  std::ostringstream o, e;
  int code =
      cli::run_command_line({"replay", out.string(), "--out", (dir / "again").string()}, o, e);
  EXPECT_EQ(code, 0) << o.str() << e.str();
  EXPECT_NE(o.str().find(summary["trajectory_hash"].get<std::string>()), std::string::npos)
      << o.str();
  // The operator of a scenario that is not live is refused.
  int paper = create_run(*c, kPaper);
  auto refused = post(*c, paper, "operator", R"({"axes": {"forward": 0.5}})");
  EXPECT_EQ(refused->status, 400);
  EXPECT_NE(refused->body.find("live"), std::string::npos);
}

TEST(StudioServer, StepWaveRunsOneWaveAndSaysWhose) {
  LiveStudio studio(studio_project("wave"));
  auto c = studio.client();
  int id = create_run(*c, kPaper);
  std::vector<nlohmann::json> paused;
  std::thread reader([&] {
    auto r = studio.client();
    read_stream(*r, "/api/runs/" + std::to_string(id) + "/stream",
                [&](const std::string& name, const nlohmann::json& data) {
                  if (name == "paused") paused.push_back(data);
                  return paused.size() >= 3;
                });
  });
  std::this_thread::sleep_for(200ms);
  for (int i = 0; i < 3; ++i) post(*c, id, "control", R"({"action": "step_wave"})");
  reader.join();
  ASSERT_EQ(paused.size(), 3u);
  uint64_t wave = 0;
  for (auto& p : paused) {
    EXPECT_EQ(p["reason"], "wave");
    EXPECT_GT(p["wave"].get<uint64_t>(), wave);
    wave = p["wave"];
    EXPECT_FALSE(p["robot"].get<std::string>().empty());
    EXPECT_LE(p["t"].get<double>(), 0.1);
  }
  EXPECT_EQ(json_of(c->Get("/api/runs/" + std::to_string(id)))["state"], "paused");
}

TEST(StudioServer, ABreakpointOnAWireStopsTheRunWithThatWavesValues) {
  LiveStudio studio(studio_project("breakpoint"));
  auto c = studio.client();
  int id = create_run(*c, kPaper);
  std::string base = "/api/runs/" + std::to_string(id);
  auto view = json_of(c->Get(base + "/diagram?robot=leader"));
  ASSERT_TRUE(view.contains("wires")) << view.dump();
  // The look-out's "ahead": the wire the leader's switch to the line hangs on.
  std::string wire;
  for (auto& w : view["wires"]) {
    if (w["type"] == "bool" && w["probe"].is_string() &&
        w["probe"].get<std::string>().ends_with(".ahead")) {
      wire = w["probe"];
    }
  }
  ASSERT_FALSE(wire.empty()) << view["wires"].dump();
  auto bad =
      post(*c, id, "breakpoints",
           R"({"robot": "leader", "wire": ")" + wire + R"(", "condition": "above", "value": 1})");
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(post(*c, id, "breakpoints",
                 R"({"robot": "leader", "wire": "no.such", "condition": "changes"})")
                ->status,
            400);
  auto added =
      post(*c, id, "breakpoints",
           R"({"robot": "leader", "wire": ")" + wire + R"(", "condition": "becomes_true"})");
  ASSERT_EQ(added->status, 201) << added->body;
  nlohmann::json hit;
  nlohmann::json frame_after;
  std::thread reader([&] {
    auto r = studio.client();
    read_stream(*r, base + "/stream?robot=leader",
                [&](const std::string& name, const nlohmann::json& data) {
                  if (name == "paused" && data["reason"] == "breakpoint") hit = data;
                  if (name == "frame" && !hit.is_null() && data["state"] == "paused") {
                    frame_after = data;
                  }
                  return !frame_after.is_null();
                });
  });
  std::this_thread::sleep_for(200ms);
  post(*c, id, "control", R"({"action": "speed", "value": 0})");
  post(*c, id, "control", R"({"action": "play"})");
  reader.join();
  ASSERT_FALSE(hit.is_null());
  EXPECT_EQ(hit["wire"], wire);
  EXPECT_EQ(hit["value"], true);
  EXPECT_EQ(hit["wires"][wire], true);
  auto status = json_of(c->Get(base));
  EXPECT_EQ(status["state"], "paused");
  EXPECT_LT(status["t"].get<double>(), status["duration"].get<double>());
  EXPECT_NEAR(status["t"].get<double>(), hit["t"].get<double>(), 0.011);
  // The frames carry the selected robot's wires.
  EXPECT_EQ(frame_after["wires"][wire], true);
  // Breakpoints go one by one.
  EXPECT_EQ(c->Delete(base + "/breakpoints/3")->status, 404);
  auto left = c->Delete(base + "/breakpoints/0");
  EXPECT_EQ(left->status, 200);
  EXPECT_EQ(json_of(left), nlohmann::json::array());
}

}  // namespace
}  // namespace formica::testing

namespace formica::testing {
namespace {

// The leader's diagram in the scratch project with the stick's forward wire going to `to`.
std::string leader_rewired(const fs::path& project, const std::string& to) {
  auto d = nlohmann::ordered_json::parse(read_text(project / "diagrams" / "leader.diagram.json"));
  d["blocks"].push_back(
      {{"id", "slow"}, {"type", "flow.calculate"}, {"params", {{"expression", "value * 0.5"}}}});
  for (auto& w : d["wires"]) {
    if (w["from"] == "stick.forward" && w["to"] == "pace.forward") w["to"] = "slow.in";
  }
  d["wires"].push_back({{"from", "slow.out"}, {"to", to}});
  return d.dump(2);
}

TEST(StudioServer, AnEditOnALiveRunShowsInItsFramesAndItsDiagramAndIsRecorded) {
  fs::path dir = studio_project("edit");
  LiveStudio studio(dir);
  auto c = studio.client();
  int id = create_run(*c, kPaper);
  ASSERT_GT(id, 0);
  const std::string base = "/api/runs/" + std::to_string(id);
  std::vector<nlohmann::json> frames;
  nlohmann::json edit_event;
  std::mutex mutex;
  std::thread reader([&] {
    auto r = studio.client();
    read_stream(*r, base + "/stream", [&](const std::string& name, const nlohmann::json& data) {
      std::lock_guard lock(mutex);
      if (name == "frame") frames.push_back(data);
      if (name == "event" && data["kind"] == "edit") edit_event = data;
      return name == "finished";
    });
  });
  std::this_thread::sleep_for(200ms);
  auto step_to = [&](double seconds, double t) {
    post(*c, id, "control", R"({"action": "step", "seconds": )" + std::to_string(seconds) + "}");
    wait_for_time(*c, id, t);
    std::this_thread::sleep_for(100ms);  // the paused frame
  };
  step_to(2, 2);
  step_to(1, 3);
  auto edited = post(*c, id, "edit",
                     R"({"robot": "leader", "kind": "param", "name": "speed", "value": 0.3})");
  ASSERT_EQ(edited->status, 200) << edited->body;
  auto reply = json_of(edited);
  EXPECT_EQ(reply["t_ns"], 3010000000LL);
  EXPECT_EQ(reply["applied"], true);
  EXPECT_TRUE(reply["kept"]["blocks"].is_array()) << reply.dump();
  EXPECT_EQ(json_of(c->Get(base + "/diagram?robot=leader"))["params"]["speed"], 0.3);
  // 400: no such robot, parameter or block; 422: a diagram that does not check.
  for (const char* body :
       {R"({"robot": "nobody", "kind": "param", "name": "speed", "value": 0.3})",
        R"({"robot": "leader", "kind": "param", "name": "sped", "value": 0.3})",
        R"({"robot": "leader", "kind": "param", "block": "nothing", "name": "k", "value": 1})",
        R"({"robot": "leader", "kind": "knob"})"}) {
    EXPECT_EQ(post(*c, id, "edit", body)->status, 400) << body;
  }
  nlohmann::json broken = {{"robot", "leader"},
                           {"kind", "diagram"},
                           {"file", "diagrams/leader.diagram.json"},
                           {"text", leader_rewired(dir, "speed.nope")}};
  auto refused = post(*c, id, "edit", broken.dump());
  ASSERT_EQ(refused->status, 422) << refused->body;
  bool e021 = false;
  const nlohmann::json diagnostics = json_of(refused)["diagnostics"];
  for (auto& d : diagnostics) e021 = e021 || d["code"] == "E021";
  EXPECT_TRUE(e021) << refused->body;
  step_to(3, 6);
  step_to(1, 7);
  post(*c, id, "control", R"({"action": "stop"})");
  reader.join();
  // The leader's speed in the frames: 0.5 m/s before the edit, the new limit after it.
  auto leader_at = [&](double t) {
    std::lock_guard lock(mutex);
    for (auto& f : frames) {
      if (std::fabs(f["t"].get<double>() - t) < 1e-6) return f["robots"][0];
    }
    return nlohmann::json();
  };
  auto speed = [&](double a, double b) {
    auto p = leader_at(a);
    auto q = leader_at(b);
    if (p.is_null() || q.is_null()) return -1.0;
    return std::hypot(q["x"].get<double>() - p["x"].get<double>(),
                      q["z"].get<double>() - p["z"].get<double>()) /
           (b - a);
  };
  EXPECT_NEAR(speed(2, 3), 0.5, 0.05);
  EXPECT_NEAR(speed(6, 7), 0.3, 0.03);
  EXPECT_EQ(edit_event["robot"], "leader");
  EXPECT_EQ(edit_event["edit"], "param");
  // Recorded, and replayed headless to the same hashes.
  fs::path out = dir / "out" / "studio" / ("paper-" + std::to_string(id));
  std::string inputs = read_text(out / "inputs.jsonl");
  EXPECT_EQ(std::count(inputs.begin(), inputs.end(), '\n'), 1) << inputs;
  std::ostringstream o, e;
  EXPECT_EQ(cli::run_command_line({"replay", out.string()}, o, e), 0) << o.str() << e.str();
}

}  // namespace
}  // namespace formica::testing
