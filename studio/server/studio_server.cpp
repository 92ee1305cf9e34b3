#include "studio/server/studio_server.h"

#include <httplib.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "engine/load/loader.h"
#include "sim/file_check.h"
#include "studio/server/access.h"
#include "studio/server/editor_routes.h"
#include "studio/server/live_run.h"
#include "studio/server/project_dir.h"

namespace formica::studio {

namespace fs = std::filesystem;

std::filesystem::path default_web_dir() {
  if (const char* env = std::getenv("FORMICA_STUDIO_WEB"); env && *env) return env;
#ifdef FORMICA_STUDIO_WEB_DIR
  return FORMICA_STUDIO_WEB_DIR;
#else
  return {};
#endif
}

namespace {

constexpr size_t kMaxRuns = 8;

void reply(httplib::Response& res, int status, const nlohmann::ordered_json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void fail(httplib::Response& res, int status, const std::string& what) {
  reply(res, status, {{"error", what}});
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const char* content_type(const fs::path& path) {
  std::string ext = path.extension().string();
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".html") return "text/html";
  return "text/plain; charset=utf-8";
}

// The body as a JSON object, or a 400 saying why not.
std::optional<nlohmann::json> body_json(const httplib::Request& req, httplib::Response& res) {
  auto body = nlohmann::json::parse(req.body.empty() ? "{}" : req.body, nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    fail(res, 400, "the request's body must be a JSON object");
    return std::nullopt;
  }
  return body;
}

}  // namespace

struct StudioServer::Impl {
  StudioOptions options;
  ProjectDir project;
  std::unique_ptr<Access> access;
  httplib::Server server;
  std::atomic<bool> stopping{false};
  std::atomic<bool> serving{false};
  int port = 0;

  std::mutex runs_mutex;
  std::map<int, std::shared_ptr<LiveRun>> runs;
  int next_run = 1;

  explicit Impl(StudioOptions o) : options(std::move(o)), project(options.dir) {
    if (options.web_dir.empty()) options.web_dir = default_web_dir();
    if (options.token.empty()) options.token = random_token();
    // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server
    // binds a port that is already taken instead of saying so.
    server.set_socket_options([](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
    });
  }

  std::shared_ptr<LiveRun> find_run(const std::string& id) {
    std::lock_guard lock(runs_mutex);
    auto it = runs.find(std::atoi(id.c_str()));
    return it == runs.end() ? nullptr : it->second;
  }

  httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res);
  void routes();
  void project_routes();
  void run_routes();
  void create_run(const httplib::Request& req, httplib::Response& res);
  void control(const httplib::Request& req, httplib::Response& res);
  void stream(const httplib::Request& req, httplib::Response& res);
  void operator_input(const httplib::Request& req, httplib::Response& res);
  void add_breakpoint(const httplib::Request& req, httplib::Response& res);
  void edit(const httplib::Request& req, httplib::Response& res);
  void robot_routes();
};

// Host and Origin first (a rebinding page never gets as far as the token), then the token.
httplib::Server::HandlerResponse StudioServer::Impl::guard(const httplib::Request& req,
                                                           httplib::Response& res) {
  using R = httplib::Server::HandlerResponse;
  // Debian's cpp-httplib is built with brotli, and compresses every response of a
  // compressible type (the 1.9 MB bundle, the catalog's JSON) at brotli's best quality, on
  // every request: 9 s for the bundle on a loaded machine, to save nothing on loopback. So
  // the server answers uncompressed. The request is the server's own object, not a const
  // one, so taking the header out here is well defined.
  const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
  if (!access->host_ok(req.get_header_value("Host"))) {
    fail(res, 403, "this server answers only to its own address (Host)");
    return R::Handled;
  }
  if (!access->origin_ok(req.get_header_value("Origin"))) {
    fail(res, 403, "cross-origin requests are refused (Origin)");
    return R::Handled;
  }
  std::string query = req.get_param_value("token");
  if (!access->token_ok(query, req.get_header_value(Access::kHeader),
                        req.get_header_value("Cookie"))) {
    fail(res, 403, "no valid access token: open the URL formica studio printed");
    return R::Handled;
  }
  if (!query.empty()) {
    res.set_header("Set-Cookie", std::string(Access::kCookie) + "=" + access->token() +
                                     "; Path=/; HttpOnly; SameSite=Strict");
  }
  res.set_header("Cache-Control", "no-store");
  return R::Unhandled;
}

void StudioServer::Impl::routes() {
  server.new_task_queue = [] { return new httplib::ThreadPool(32); };
  // The accept loop looks up every 100 ms, so a stop() that raced its start still ends it.
  server.set_idle_interval(0, 100000);
  server.set_pre_routing_handler(
      [this](const httplib::Request& req, httplib::Response& res) { return guard(req, res); });
  if (!options.web_dir.empty() && fs::is_directory(options.web_dir)) {
    server.set_mount_point("/", options.web_dir.string());
  }
  server.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    // Only when the mount has no index.html: the bundle was not built.
    res.set_content(
        "<!doctype html><title>Formica Studio</title><p>The web application was "
        "not built (looked in " +
            options.web_dir.string() + "). Run scripts/build-studio.sh, or ./setup.sh, and reload.",
        "text/html");
  });
  project_routes();
  add_editor_routes(server, project);
  run_routes();
  robot_routes();
}

void StudioServer::Impl::project_routes() {
  server.Get("/api/project", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, project.listing());
  });
  server.Get("/api/run-folders", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, project.run_folders());
  });
  server.Get("/api/file", [this](const httplib::Request& req, httplib::Response& res) {
    std::string rel = req.get_param_value("path");
    auto path = project.resolve(rel);
    if (!path) return fail(res, 403, "'" + rel + "' is not inside the project folder");
    std::error_code ec;
    if (!fs::is_regular_file(*path, ec)) return fail(res, 404, "no file '" + rel + "'");
    std::string bytes = read_text(*path);
    std::string stamp = file_stamp(bytes);  // PUT /api/file's expect_stamp
    res.set_header("X-Formica-Stamp", stamp);
    res.set_header("ETag", "\"" + stamp + "\"");
    res.set_content(bytes, content_type(*path));
  });
}

void StudioServer::Impl::run_routes() {
  server.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    std::lock_guard lock(runs_mutex);
    for (auto& [id, run] : runs) list.push_back(run->status());
    reply(res, 200, list);
  });
  server.Post("/api/runs", [this](const httplib::Request& req, httplib::Response& res) {
    create_run(req, res);
  });
  server.Post(R"(/api/runs/(\d+)/control)",
              [this](const httplib::Request& req, httplib::Response& res) { control(req, res); });
  server.Get(R"(/api/runs/(\d+)/stream)",
             [this](const httplib::Request& req, httplib::Response& res) { stream(req, res); });
  server.Get(R"(/api/runs/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    auto run = find_run(req.matches[1]);
    if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
    auto status = run->status();
    status["header"] = run->header();
    reply(res, 200, status);
  });
  server.Delete(R"(/api/runs/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<LiveRun> run;
    {
      std::lock_guard lock(runs_mutex);
      auto it = runs.find(std::atoi(std::string(req.matches[1]).c_str()));
      if (it == runs.end()) return fail(res, 404, "no run " + std::string(req.matches[1]));
      run = std::move(it->second);
      runs.erase(it);
    }
    run->stop();
    run->sync();
    reply(res, 200, {{"deleted", run->id()}});
  });
}

void StudioServer::Impl::create_run(const httplib::Request& req, httplib::Response& res) {
  auto body = body_json(req, res);
  if (!body) return;
  std::string rel = body->value("scenario", "");
  auto path = project.resolve(rel);
  if (!path) return fail(res, 403, "'" + rel + "' is not inside the project folder");
  std::error_code ec;
  if (!fs::is_regular_file(*path, ec)) return fail(res, 404, "no file '" + rel + "'");
  if (sim::file_kind(path->string()) != sim::FileKind::Scenario) {
    return fail(res, 422, "'" + rel + "' is not a scenario");
  }
  int id;
  {
    std::lock_guard lock(runs_mutex);
    if (runs.size() >= kMaxRuns) {
      return fail(res, 429, "at most " + std::to_string(kMaxRuns) + " runs at once: stop one");
    }
    id = next_run++;
  }
  std::string stem = path->filename().string();
  stem = stem.substr(0, stem.find('.'));
  fs::path out = project.root() / "out" / "studio" / (stem + "-" + std::to_string(id));
  Diagnostics diags;
  auto run = LiveRun::create(id, path->string(), out.string(), diags);
  if (!run) {
    nlohmann::ordered_json items = nlohmann::ordered_json::array();
    for (const auto& d : diags.items()) items.push_back(sim::diagnostic_json(d));
    return reply(res, 422, {{"error", "'" + rel + "' does not build"}, {"diagnostics", items}});
  }
  if (body->contains("speed") && (*body)["speed"].is_number()) run->set_speed((*body)["speed"]);
  if (body->value("play", false)) run->play();
  std::lock_guard lock(runs_mutex);
  runs[id] = std::move(run);
  reply(res, 201, {{"id", id}, {"out", project.relative(out)}});
}

void StudioServer::Impl::control(const httplib::Request& req, httplib::Response& res) {
  auto run = find_run(req.matches[1]);
  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
  auto body = body_json(req, res);
  if (!body) return;
  std::string action = body->value("action", "");
  if (action == "play") {
    run->play();
  } else if (action == "pause") {
    run->pause();
  } else if (action == "step") {
    double dt = body->value("seconds", 0.1);
    if (!(dt > 0 && dt <= 3600)) return fail(res, 400, "step: seconds must be in (0, 3600]");
    run->step(from_seconds(dt));
  } else if (action == "speed") {
    auto value = body->find("value");
    if (value == body->end() || !value->is_number() || double(*value) < 0) {
      return fail(res, 400, "speed: value must be a number, 0 (as fast as it goes) or more");
    }
    run->set_speed(*value);
  } else if (action == "step_wave") {
    run->step_wave();
  } else if (action == "stop") {
    run->stop();
  } else {
    return fail(
        res, 400,
        "unknown action '" + action + "' (one of play, pause, step, step_wave, speed, stop)");
  }
  run->sync();
  reply(res, 200, run->status());
}

void StudioServer::Impl::stream(const httplib::Request& req, httplib::Response& res) {
  auto run = find_run(req.matches[1]);
  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
  auto stream = run->subscribe(req.get_param_value("robot"));
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, stream](size_t, httplib::DataSink& sink) {
        if (stopping) return false;
        std::string text = stream->next(std::chrono::milliseconds(250));
        // A comment when there is nothing: it keeps proxies open, and a write is how a
        // client that went away is noticed.
        if (text.empty()) text = ": keepalive\n\n";
        if (!sink.write(text.data(), text.size())) return false;
        if (stream->closed()) sink.done();
        return true;
      },
      [run, stream](bool) { run->unsubscribe(stream); });
}

// What a live run offers inside: the operator, a robot's diagram, breakpoints on its wires.
void StudioServer::Impl::robot_routes() {
  server.Post(
      R"(/api/runs/(\d+)/operator)",
      [this](const httplib::Request& req, httplib::Response& res) { operator_input(req, res); });
  server.Get(R"(/api/runs/(\d+)/diagram)",
             [this](const httplib::Request& req, httplib::Response& res) {
               auto run = find_run(req.matches[1]);
               if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
               std::string robot = req.get_param_value("robot");
               auto view = run->diagram_view(robot);
               if (view.is_null()) return fail(res, 404, "no robot '" + robot + "' in this run");
               reply(res, 200, view);
             });
  server.Post(R"(/api/runs/(\d+)/edit)",
              [this](const httplib::Request& req, httplib::Response& res) { edit(req, res); });
  server.Get(R"(/api/runs/(\d+)/breakpoints)",
             [this](const httplib::Request& req, httplib::Response& res) {
               auto run = find_run(req.matches[1]);
               if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
               reply(res, 200, run->breakpoints());
             });
  server.Post(
      R"(/api/runs/(\d+)/breakpoints)",
      [this](const httplib::Request& req, httplib::Response& res) { add_breakpoint(req, res); });
  server.Delete(R"(/api/runs/(\d+)/breakpoints/(\d+))",
                [this](const httplib::Request& req, httplib::Response& res) {
                  auto run = find_run(req.matches[1]);
                  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
                  size_t index = size_t(std::atoll(std::string(req.matches[2]).c_str()));
                  if (!run->remove_breakpoint(index)) {
                    return fail(res, 404, "no breakpoint " + std::string(req.matches[2]));
                  }
                  reply(res, 200, run->breakpoints());
                });
  server.Delete(R"(/api/runs/(\d+)/breakpoints)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  auto run = find_run(req.matches[1]);
                  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
                  run->clear_breakpoints();
                  reply(res, 200, run->breakpoints());
                });
}

void StudioServer::Impl::operator_input(const httplib::Request& req, httplib::Response& res) {
  auto run = find_run(req.matches[1]);
  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
  auto body = body_json(req, res);
  if (!body) return;
  sim::OperatorInput input;
  // Held here: a range-for over items() of a temporary would outlive it.
  const nlohmann::json axes = body->value("axes", nlohmann::json::object());
  const nlohmann::json buttons = body->value("buttons", nlohmann::json::object());
  if (!axes.is_object() || !buttons.is_object()) {
    return fail(res, 400, "axes and buttons must be objects: {\"axes\": {\"forward\": 0.5}}");
  }
  for (const auto& [name, value] : axes.items()) {
    if (!value.is_number()) return fail(res, 400, "axis '" + name + "' must be a number");
    input.axes[name] = value;
  }
  for (const auto& [name, value] : buttons.items()) {
    if (!value.is_boolean()) return fail(res, 400, "button '" + name + "' must be true or false");
    input.buttons[name] = value;
  }
  if (std::string error = run->operator_input(std::move(input)); !error.empty()) {
    return fail(res, 400, error);
  }
  reply(res, 200, run->status());
}

void StudioServer::Impl::add_breakpoint(const httplib::Request& req, httplib::Response& res) {
  auto run = find_run(req.matches[1]);
  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
  auto body = body_json(req, res);
  if (!body) return;
  sim::Breakpoint b;
  b.robot = body->value("robot", "");
  b.wire = body->value("wire", "");
  std::string condition = body->value("condition", "");
  auto parsed = sim::parse_break_condition(condition);
  if (!parsed) {
    return fail(res, 400,
                "unknown condition '" + condition +
                    "' (one of becomes_true, changes, above, below, equals)");
  }
  b.condition = *parsed;
  const char* key = body->contains("value") ? "value" : "operand";  // either name
  if (body->contains(key) && !(*body)[key].is_null()) {
    auto operand = value_from_json(nlohmann::ordered_json::parse((*body)[key].dump()));
    if (!operand) return fail(res, 400, "the breakpoint's value is not a Formica value");
    b.operand = *operand;
  }
  try {
    size_t index = run->add_breakpoint(std::move(b));
    reply(res, 201, {{"index", index}, {"id", index}, {"breakpoints", run->breakpoints()}});
  } catch (const std::invalid_argument& e) {
    fail(res, 400, e.what());
  }
}

namespace {

// Why an edit's body is not one (api: docs/studio-api.md, "Live tuning"), or "".
std::string bad_edit(const nlohmann::json& body) {
  if (!body.contains("robot") || !body["robot"].is_string()) {
    return "an edit needs \"robot\": a robot's name, or \"*\" for a diagram edit";
  }
  const std::string kind = body.value("kind", "");
  if (kind == "diagram") {
    if (!body.contains("file") || !body["file"].is_string() || !body.contains("text") ||
        !body["text"].is_string()) {
      return "a diagram edit needs \"file\" (a path in the project) and \"text\"";
    }
    return {};
  }
  if (kind != "param") return "unknown kind '" + kind + "' (param or diagram)";
  if (body.value("robot", "") == "*") return "a param edit names one robot";
  if (!body.contains("name") || !body["name"].is_string()) return "a param edit needs \"name\"";
  if (body.contains("block") && !body["block"].is_string()) {
    return "\"block\" is a block path: ids joined by \"/\"";
  }
  if (!body.contains("value") || body["value"].is_null()) return "a param edit needs \"value\"";
  return {};
}

nlohmann::ordered_json diagnostics_json(const Diagnostics& diags) {
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
  for (const auto& d : diags.items()) items.push_back(sim::diagnostic_json(d));
  return items;
}

// Only E030: the edit names a parameter or a block that does not exist (a bad request,
// not a diagram that does not check).
bool unknown_names_only(const Diagnostics& diags) {
  bool any = false;
  for (const auto& d : diags.items()) {
    if (d.severity != Severity::Error) continue;
    if (d.code != "E030" && d.code != "E109") return false;
    any = true;
  }
  return any;
}

}  // namespace

void StudioServer::Impl::edit(const httplib::Request& req, httplib::Response& res) {
  auto run = find_run(req.matches[1]);
  if (!run) return fail(res, 404, "no run " + std::string(req.matches[1]));
  auto body = body_json(req, res);
  if (!body) return;
  if (std::string why = bad_edit(*body); !why.empty()) return fail(res, 400, why);
  if (body->value("kind", "") == "diagram") {
    const std::string rel = body->value("file", "");
    auto path = project.resolve(rel);
    if (!path) return fail(res, 403, "'" + rel + "' is not inside the project folder");
    (*body)["file"] = path->string();
  }
  try {
    reply(res, 200, run->edit(*body));
  } catch (const sim::EditRefused& e) {
    const int status = unknown_names_only(e.diagnostics()) ? 400 : 422;
    reply(res, status, {{"error", e.what()}, {"diagnostics", diagnostics_json(e.diagnostics())}});
  } catch (const std::invalid_argument& e) {
    fail(res, 400, e.what());
  } catch (const std::logic_error& e) {
    fail(res, 409, e.what());
  }
}

StudioServer::StudioServer(StudioOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

StudioServer::~StudioServer() {
  stop();
  std::lock_guard lock(impl_->runs_mutex);
  impl_->runs.clear();
}

bool StudioServer::listen(std::string& error) {
  Impl& s = *impl_;
  if (s.options.port == 0) {
    s.port = s.server.bind_to_any_port(s.options.host);
  } else if (s.server.bind_to_port(s.options.host, s.options.port)) {
    s.port = s.options.port;
  } else {
    s.port = -1;
  }
  if (s.port <= 0) {
    error = "cannot listen on " + s.options.host + ":" + std::to_string(s.options.port) +
            (s.options.port ? " (the port is busy? try --port 0 for any free one)" : "");
    return false;
  }
  std::string port = std::to_string(s.port);
  std::vector<std::string> hosts = {s.options.host + ":" + port, "127.0.0.1:" + port,
                                    "localhost:" + port};
  s.access = std::make_unique<Access>(s.options.token, std::move(hosts));
  s.routes();
  return true;
}

int StudioServer::port() const {
  return impl_->port;
}
const std::string& StudioServer::token() const {
  return impl_->options.token;
}

std::string StudioServer::url() const {
  return "http://" + impl_->options.host + ":" + std::to_string(impl_->port) +
         "/?token=" + impl_->options.token;
}

void StudioServer::serve() {
  Impl& s = *impl_;
  s.serving = true;
  if (!s.stopping) s.server.listen_after_bind();
  s.serving = false;
}

void StudioServer::stop() {
  Impl& s = *impl_;
  s.stopping = true;
  // httplib's stop() does nothing until its accept loop runs, so a stop that comes while
  // serve() starts is said again until serve() has returned (or sees `stopping` first).
  s.server.stop();
  while (s.serving) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    s.server.stop();
  }
}

bool StudioServer::has_web_app() const {
  std::error_code ec;
  return !impl_->options.web_dir.empty() &&
         fs::is_regular_file(impl_->options.web_dir / "index.html", ec);
}

}  // namespace formica::studio
