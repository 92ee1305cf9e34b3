// The studio server over HTTP: who may talk to it, what it reads, and runs with their
// streams (docs/studio-api.md).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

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
      "/api/runs", std::string(R"({"scenario": ")") + kPaper + R"(", "speed": 0, "play": true})",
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
