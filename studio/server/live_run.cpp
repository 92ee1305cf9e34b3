#include "studio/server/live_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "blocks/library.h"
#include "engine/compile/diagram_view.h"
#include "engine/load/loader.h"
#include "sim/file_check.h"

namespace formica::studio {

namespace {

using Clock = std::chrono::steady_clock;

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

double rounded(double v, double unit) {
  return std::round(v / unit) * unit;
}

const char* shape_name(sim::ObstacleShape shape) {
  return shape == sim::ObstacleShape::Cylinder ? "cylinder" : "box";
}

// The axes and buttons the operator robot's diagram reads: its sensor.operator blocks' own.
void operator_controls(const Schedule& schedule, std::set<std::string>& axes,
                       std::set<std::string>& buttons) {
  for (const CompiledBlock& block : schedule.blocks) {
    if (!block.info || block.info->type != "sensor.operator") continue;
    for (size_t p = 0; p < block.info->params.size(); ++p) {
      const std::string& name = block.info->params[p].name;
      const Value& value = schedule.params[block.param_begin + p];
      if ((name != "axes" && name != "buttons") || !value.is_list()) continue;
      for (const Value& item : value.as_list()) {
        if (item.is_string()) (name == "axes" ? axes : buttons).insert(item.as_string());
      }
    }
  }
}

}  // namespace

// Stream ---------------------------------------------------------------------------------

std::string sse(std::string_view name, const nlohmann::ordered_json& data) {
  std::string text = "event: ";
  text += name;
  text += "\ndata: ";
  text += data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  text += "\n\n";
  return text;
}

std::string Stream::next(std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, wait, [&] { return closed_ || !events_.empty() || !frame_.empty(); });
  std::string out;
  if (dropped_) {
    out += sse("dropped", {{"events", dropped_}});
    dropped_ = 0;
  }
  for (auto& e : events_) out += e;
  events_.clear();
  out += frame_;
  frame_.clear();
  return out;
}

bool Stream::closed() const {
  std::lock_guard lock(mutex_);
  return closed_ && events_.empty() && frame_.empty();
}

void Stream::push_event(std::string text) {
  {
    std::lock_guard lock(mutex_);
    if (events_.size() >= kMaxQueued) {
      events_.pop_front();
      ++dropped_;
    }
    events_.push_back(std::move(text));
  }
  ready_.notify_one();
}

void Stream::set_frame(std::string text) {
  {
    std::lock_guard lock(mutex_);
    frame_ = std::move(text);
  }
  ready_.notify_one();
}

void Stream::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_one();
}

const char* to_string(RunState state) {
  switch (state) {
    case RunState::Paused:
      return "paused";
    case RunState::Running:
      return "running";
    case RunState::Finished:
      return "finished";
  }
  return "paused";
}

// What the run's sinks give the live view: the newest row of each robot, and the events as
// they happen.
class LiveRun::Tap : public sim::RunSink {
 public:
  explicit Tap(LiveRun& run) : run_(run) {}
  void begin(const sim::RunHeader& header) override { latest.resize(header.robots.size()); }
  void row(const sim::TrajectoryRow& row) override {
    if (size_t(row.robot) < latest.size()) latest[size_t(row.robot)] = row;
  }
  void event(const sim::RunEvent& event) override {
    // An edited schedule has other slots: the breakpoints' probes are found again.
    if (event.kind() == "edit") run_.rearm_breakpoints();
    run_.broadcast(sse("event", event.json));
  }

  std::vector<sim::TrajectoryRow> latest;

 private:
  LiveRun& run_;
};

// LiveRun --------------------------------------------------------------------------------

std::unique_ptr<LiveRun> LiveRun::create(int id, const std::string& scenario_path,
                                         const std::string& out_dir, Diagnostics& diags) {
  auto spec = sim::load_scenario_file(scenario_path, diags);
  if (!spec || diags.has_errors()) return nullptr;
  std::unique_ptr<LiveRun> run(new LiveRun(id, scenario_path, out_dir, *spec, diags));
  if (!run->runner_) return nullptr;
  return run;
}

LiveRun::LiveRun(int id, std::string scenario_path, std::string out_dir, sim::ScenarioSpec spec,
                 Diagnostics& diags)
    : id_(id),
      scenario_path_(std::move(scenario_path)),
      out_dir_(std::move(out_dir)),
      spec_(std::move(spec)) {
  auto runner = std::make_unique<sim::ScenarioRunner>(spec_, standard_library(), diags);
  if (!runner->ok()) return;
  runner_ = std::move(runner);
  files_ = std::make_unique<sim::RunFileSink>(out_dir_);
  tap_ = std::make_unique<Tap>(*this);
  runner_->add_sink(*files_);
  runner_->add_sink(*tap_);
  breakpoints_ = std::make_unique<sim::Breakpoints>(*runner_);
  header_ = make_header();
  thread_ = std::thread([this] { loop(); });
}

LiveRun::~LiveRun() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  for (auto& s : streams_) s->close();
}

nlohmann::ordered_json LiveRun::make_header() const {
  const sim::RunHeader& h = runner_->header();
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  for (size_t i = 0; i < h.robots.size(); ++i) {
    robots.push_back({{"name", h.robots[i].name},
                      {"colour", h.robots[i].colour},
                      {"diagram", spec_.robots[i].diagram}});
  }
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (const auto& o : h.obstacles) {
    obstacles.push_back({{"name", o.name},
                         {"shape", shape_name(o.shape)},
                         {"length", o.length},
                         {"width", o.width},
                         {"radius", o.radius},
                         {"x", o.pose.x},
                         {"z", o.pose.z},
                         {"heading", o.pose.heading},
                         {"movable", o.movable}});
  }
  std::set<std::string> axes;
  std::set<std::string> buttons;
  for (const auto& step : spec_.operator_timeline) {
    for (const auto& [name, value] : step.axes) axes.insert(name);
    for (const auto& [name, value] : step.buttons) buttons.insert(name);
  }
  int driven = runner_->find_robot(spec_.operator_robot);
  if (auto id = driven >= 0 ? runner_->robot_instance(driven) : std::nullopt) {
    operator_controls(*runner_->runtime().instance(*id).schedule, axes, buttons);
  }
  return {{"id", id_},
          {"scenario", h.scenario},
          {"file", scenario_path_},
          {"duration", to_seconds(h.duration)},
          {"control_period", to_seconds(h.control_period)},
          {"physics_step", h.physics_step},
          {"robots", std::move(robots)},
          {"obstacles", std::move(obstacles)},
          {"operator",
           {{"robot", spec_.operator_robot},
            {"live", spec_.operator_live},
            {"axes", std::vector<std::string>(axes.begin(), axes.end())},
            {"buttons", std::vector<std::string>(buttons.begin(), buttons.end())}}}};
}

void LiveRun::post(std::function<void(sim::ScenarioRunner&)> fn) {
  {
    std::lock_guard lock(mutex_);
    commands_.push_back([this, fn = std::move(fn)] { fn(*runner_); });
    ++posted_;
  }
  wake_.notify_all();
}

std::string LiveRun::call(std::function<void(sim::ScenarioRunner&)> fn) {
  auto error = std::make_shared<std::string>();
  post([fn = std::move(fn), error](sim::ScenarioRunner& runner) {
    try {
      fn(runner);
    } catch (const std::exception& e) {
      *error = *e.what() ? e.what() : "failed";
    }
  });
  sync();
  return *error;
}

void LiveRun::step_wave() {
  post([this](sim::ScenarioRunner& runner) {
    {
      std::lock_guard lock(mutex_);
      if (state_ == RunState::Finished) return;
      state_ = RunState::Paused;
      step_until_.reset();
    }
    auto wave = runner.step_wave();
    last_frame_ = {};
    if (!wave) return finish_run("end");
    if (wave->watch_hit && breakpoints_->hit()) {
      return paused_at("breakpoint", breakpoints_->hit()->to_json());
    }
    paused_at("wave", {{"robot", wave->robot >= 0 ? runner.header().robots[size_t(wave->robot)].name
                                                  : std::string()},
                       {"t", to_seconds(wave->at.t)},
                       {"microstep", wave->at.microstep},
                       {"wave", wave->wave}});
  });
}

std::string LiveRun::operator_input(sim::OperatorInput input) {
  return call([this, input = std::move(input)](sim::ScenarioRunner& runner) {
    if (!spec_.operator_live) {
      throw std::logic_error("scenario '" + spec_.name +
                             "' has no live operator (its \"operator\" needs \"live\": true)");
    }
    runner.operator_input(input);
    last_frame_ = {};
  });
}

size_t LiveRun::add_breakpoint(sim::Breakpoint breakpoint) {
  size_t index = 0;
  nlohmann::ordered_json entry = {
      {"robot", breakpoint.robot},
      {"wire", breakpoint.wire},
      {"condition", sim::to_string(breakpoint.condition)},
      {"operand", breakpoint.operand.is_nothing() ? nlohmann::ordered_json(nullptr)
                                                  : value_to_json(breakpoint.operand)}};
  std::string error = call([&](sim::ScenarioRunner&) { index = breakpoints_->add(breakpoint); });
  if (!error.empty()) throw std::invalid_argument(error);
  std::lock_guard lock(mutex_);
  breakpoint_list_.push_back(std::move(entry));
  return index;
}

void LiveRun::clear_breakpoints() {
  call([this](sim::ScenarioRunner&) { breakpoints_->clear(); });
  std::lock_guard lock(mutex_);
  breakpoint_list_ = nlohmann::ordered_json::array();
}

bool LiveRun::remove_breakpoint(size_t index) {
  bool removed = false;
  call([&](sim::ScenarioRunner&) {
    std::vector<sim::Breakpoint> kept = breakpoints_->list();
    if (index >= kept.size()) return;
    kept.erase(kept.begin() + long(index));
    breakpoints_->clear();
    for (auto& b : kept) breakpoints_->add(b);  // each was accepted before
    removed = true;
  });
  if (removed) {
    std::lock_guard lock(mutex_);
    breakpoint_list_.erase(breakpoint_list_.begin() + long(index));
  }
  return removed;
}

nlohmann::ordered_json LiveRun::breakpoints() const {
  std::lock_guard lock(mutex_);
  return breakpoint_list_;
}

namespace {

// The robot's root diagram as the run compiles it: the edited text, the edited root-level
// block parameters, the run's parameter values as the declarations' defaults.
std::optional<DiagramSpec> edited_spec(const std::string& file, const CompileOptions& options,
                                       Diagnostics& diags) {
  const std::string* text = overlay_text(options.files, file);
  auto spec = text ? load_diagram_text(*text, file, diags) : load_diagram_file(file, diags);
  if (!spec) return spec;
  for (auto& d : spec->params) {
    if (auto it = options.params.find(d.name); it != options.params.end()) d.value = it->second;
  }
  for (auto& b : spec->blocks) {
    auto it = options.block_params.find(b.id);
    if (it == options.block_params.end()) continue;
    for (const auto& [name, value] : it->second) {
      auto p = std::find_if(b.params.begin(), b.params.end(),
                            [&](const ParamSpec& q) { return q.name == name; });
      if (p == b.params.end()) p = b.params.insert(b.params.end(), ParamSpec{name, {}, {}, {}});
      p->literal = value;
      p->reference.clear();
    }
  }
  return spec;
}

}  // namespace

nlohmann::ordered_json LiveRun::diagram_view(const std::string& robot) {
  nlohmann::ordered_json view;
  // On the run's thread: an edit replaces the schedule there.
  call([&](sim::ScenarioRunner& runner) {
    int index = runner.find_robot(robot);
    if (index < 0) return;
    auto id = runner.robot_instance(index);
    Diagnostics diags;
    auto spec =
        edited_spec(spec_.robots[size_t(index)].diagram, runner.robot_options(index), diags);
    if (!spec) return;
    const Schedule* schedule = id ? runner.runtime().instance(*id).schedule : nullptr;
    view = diagram_view_json(*spec, standard_library(), schedule);
    view["robot"] = robot;
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (const auto& d : spec->params) params[d.name] = value_to_json(d.value);
    view["params"] = std::move(params);
  });
  return view;
}

nlohmann::ordered_json LiveRun::edit(const nlohmann::json& body) {
  nlohmann::ordered_json result;
  std::exception_ptr error;
  post([&](sim::ScenarioRunner&) {
    try {
      result = edit_on_thread(body);
    } catch (...) {
      error = std::current_exception();
    }
  });
  sync();
  if (error) std::rethrow_exception(error);
  return result;
}

nlohmann::ordered_json LiveRun::edit_on_thread(const nlohmann::json& body) {
  const std::string robot = body.value("robot", "");
  const std::string kind = body.value("kind", "");
  const std::string file = body.value("file", "");
  std::vector<int> robots;
  if (robot == "*" && kind == "diagram") {
    robots = runner_->robots_using(file);
    if (robots.empty()) throw std::invalid_argument("no robot of this run uses '" + file + "'");
  } else if (int index = runner_->find_robot(robot); index >= 0) {
    robots.push_back(index);
  } else {
    throw std::invalid_argument("no robot '" + robot + "' in this run");
  }
  nlohmann::ordered_json kept = nlohmann::ordered_json::object();
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  Time at = 0;
  bool applied = true;
  for (int r : robots) {
    if (kind == "diagram") {
      at = runner_->edit_diagram(r, file, body.value("text", ""));
    } else {
      auto value = value_from_json(nlohmann::ordered_json::parse(body["value"].dump()));
      if (!value) throw std::invalid_argument("the value is not a Formica value");
      const std::string name = body.value("name", "");
      at = body.contains("block")
               ? runner_->edit_block_param(r, body.value("block", ""), name, *value)
               : runner_->edit_param(r, name, *value);
    }
    const sim::EditReport* report = runner_->last_edit();
    const std::string& robot_name = runner_->header().robots[size_t(r)].name;
    names.push_back(robot_name);
    applied = applied && report && report->applied;
    kept[robot_name] = report ? report->to_json()["kept"] : nlohmann::ordered_json(nullptr);
  }
  last_frame_ = {};
  return {{"t_ns", at},
          {"t", to_seconds(at)},
          {"applied", applied},
          {"robots", names},
          {"kept", robots.size() == 1 ? kept[names[0].get<std::string>()] : kept}};
}

void LiveRun::rearm_breakpoints() {
  std::vector<sim::Breakpoint> armed = breakpoints_->list();
  breakpoints_->clear();
  std::lock_guard lock(mutex_);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < armed.size(); ++i) {
    try {
      breakpoints_->add(armed[i]);
      if (i < breakpoint_list_.size()) list.push_back(breakpoint_list_[i]);
    } catch (const std::invalid_argument&) {
      // Its wire is gone from the edited diagram: so is the breakpoint.
    }
  }
  breakpoint_list_ = std::move(list);
}

void LiveRun::paused_at(const char* reason, nlohmann::ordered_json detail) {
  {
    std::lock_guard lock(mutex_);
    if (state_ == RunState::Running) state_ = RunState::Paused;
    step_until_.reset();
  }
  last_frame_ = {};
  detail["reason"] = reason;
  if (!detail.contains("t")) detail["t"] = to_seconds(runner_->world().now());
  broadcast(sse("paused", detail));
}

void LiveRun::play() {
  post([this](sim::ScenarioRunner&) {
    std::lock_guard lock(mutex_);
    if (state_ == RunState::Finished) return;
    state_ = RunState::Running;
    last_frame_ = {};
    pace_wall_ = Clock::now();
    pace_sim_ = runner_->world().now();
  });
}

void LiveRun::pause() {
  post([this](sim::ScenarioRunner&) {
    std::lock_guard lock(mutex_);
    if (state_ == RunState::Running) state_ = RunState::Paused;
    step_until_.reset();
    last_frame_ = {};
  });
}

void LiveRun::step(Time dt) {
  post([this, dt](sim::ScenarioRunner& runner) {
    std::lock_guard lock(mutex_);
    if (state_ == RunState::Finished) return;
    state_ = RunState::Paused;
    step_until_ = runner.world().now() + dt;
  });
}

void LiveRun::set_speed(double speed) {
  post([this, speed](sim::ScenarioRunner& runner) {
    std::lock_guard lock(mutex_);
    speed_ = speed;
    last_frame_ = {};
    pace_wall_ = Clock::now();
    pace_sim_ = runner.world().now();
  });
}

void LiveRun::stop() {
  post([this](sim::ScenarioRunner&) { finish_run("user"); });
}

void LiveRun::sync() {
  std::unique_lock lock(mutex_);
  uint64_t target = posted_;
  done_cv_.wait(lock, [&] { return done_ >= target || quit_; });
}

std::shared_ptr<Stream> LiveRun::subscribe(const std::string& robot) {
  auto stream = std::make_shared<Stream>(robot);
  stream->push_event(sse("header", header_));
  {
    std::lock_guard lock(mutex_);
    streams_.push_back(stream);
  }
  // The newest frame comes from the run's thread, even while paused.
  post([this](sim::ScenarioRunner&) { last_frame_ = {}; });
  return stream;
}

void LiveRun::unsubscribe(const std::shared_ptr<Stream>& stream) {
  std::lock_guard lock(mutex_);
  std::erase(streams_, stream);
}

size_t LiveRun::stream_count() const {
  std::lock_guard lock(mutex_);
  return streams_.size();
}

nlohmann::ordered_json LiveRun::status() const {
  std::lock_guard lock(mutex_);
  return {{"id", id_},
          {"scenario", header_["scenario"]},
          {"file", scenario_path_},
          {"state", to_string(state_)},
          {"t", t_},
          {"duration", header_["duration"]},
          {"speed", speed_},
          {"streams", streams_.size()},
          {"out", out_dir_}};
}

void LiveRun::broadcast(const std::string& text) {
  std::lock_guard lock(mutex_);
  for (auto& s : streams_) s->push_event(text);
}

// The run's thread -----------------------------------------------------------------------

void LiveRun::loop() {
  runner_->start();  // unlocked: its events reach broadcast(), which locks
  std::unique_lock lock(mutex_);
  while (!quit_) {
    if (take_commands(lock)) continue;
    bool moving = state_ == RunState::Running || step_until_.has_value();
    lock.unlock();
    if (moving) advance();
    // Frames while it moves; while paused, only when something changed.
    bool dirty = last_frame_ == Clock::time_point{};
    if (dirty || (moving && Clock::now() - last_frame_ >= kFramePeriod)) publish_frame();
    lock.lock();
    if (!moving && commands_.empty() && !quit_) wake_.wait_for(lock, kFramePeriod);
  }
}

// Runs the queued controls, unlocked; true if there were any.
bool LiveRun::take_commands(std::unique_lock<std::mutex>& lock) {
  if (commands_.empty()) return false;
  auto commands = std::move(commands_);
  commands_.clear();
  lock.unlock();
  for (auto& c : commands) {
    try {
      c();
    } catch (const std::exception& e) {
      broadcast(sse("error", {{"message", e.what()}}));
    }
  }
  lock.lock();
  done_ += commands.size();
  done_cv_.notify_all();
  return true;
}

void LiveRun::advance() {
  sim::World& world = runner_->world();
  Time now = world.now();
  if (runner_->finished()) return;
  if (now >= spec_.duration) return finish_run("end");
  Time until;
  double speed;
  std::optional<Time> step_until;
  {
    std::lock_guard lock(mutex_);
    speed = speed_;
    step_until = step_until_;
  }
  if (step_until) {
    until = std::min(*step_until, spec_.duration);
  } else if (speed <= 0) {
    until = std::min(now + 50 * kMillisecond, spec_.duration);
  } else {
    double wall = std::chrono::duration<double>(Clock::now() - pace_wall_).count();
    Time target = pace_sim_ + from_seconds(wall * speed);
    if (target <= now) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      return;
    }
    until = std::min({target, now + 100 * kMillisecond, spec_.duration});
  }
  runner_->run(until);
  if (runner_->watch_hit() && breakpoints_->hit()) {
    paused_at("breakpoint", breakpoints_->hit()->to_json());
  }
  rtf_window_.emplace_back(Clock::now(), world.now());
  while (rtf_window_.size() > 2 &&
         Clock::now() - rtf_window_.front().first > std::chrono::seconds(1)) {
    rtf_window_.pop_front();
  }
  if (step_until && world.now() >= *step_until) {
    std::lock_guard lock(mutex_);
    step_until_.reset();
    last_frame_ = {};
  }
  if (world.now() >= spec_.duration) finish_run("end");
}

void LiveRun::finish_run(const char* reason) {
  if (runner_->finished()) return;
  runner_->finish();
  files_->flush();
  {
    std::lock_guard lock(mutex_);
    state_ = RunState::Finished;
    step_until_.reset();
  }
  last_frame_ = {};
  publish_frame();
  broadcast(sse("finished", {{"t", to_seconds(runner_->world().now())},
                             {"reason", reason},
                             {"summary", runner_->summary()}}));
}

nlohmann::ordered_json LiveRun::frame_json(const std::string& robot) {
  sim::World& world = runner_->world();
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  int selected = -1;
  for (int i = 0; i < world.robot_count(); ++i) {
    const sim::Robot& r = world.robot(i);
    sim::Pose p = r.pose();
    const sim::TrajectoryRow& row = tap_->latest[size_t(i)];
    robots.push_back({{"x", rounded(p.x, 1e-4)},
                      {"z", rounded(p.z, 1e-4)},
                      {"heading", rounded(p.heading, 1e-4)},
                      {"formation", row.formation},
                      {"target_x", number_or_null(row.target_x)},
                      {"target_z", number_or_null(row.target_z)},
                      {"error", number_or_null(row.formation_error)},
                      {"killed", r.killed()}});
    if (runner_->header().robots[size_t(i)].name == robot) selected = i;
  }
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (sim::ObstacleId id : world.obstacles()) {
    const sim::Obstacle* o = world.obstacle(id);
    if (!o) continue;
    sim::Pose p = o->pose();
    obstacles.push_back({{"name", o->def().name},
                         {"x", rounded(p.x, 1e-4)},
                         {"z", rounded(p.z, 1e-4)},
                         {"heading", rounded(p.heading, 1e-4)}});
  }
  double rtf = 0;
  if (rtf_window_.size() >= 2) {
    double wall =
        std::chrono::duration<double>(rtf_window_.back().first - rtf_window_.front().first).count();
    double sim = to_seconds(rtf_window_.back().second - rtf_window_.front().second);
    if (wall > 0) rtf = sim / wall;
  }
  nlohmann::ordered_json frame = {{"t", to_seconds(world.now())},
                                  {"rtf", rounded(rtf, 0.01)},
                                  {"waves", runner_->runtime().waves()},
                                  {"robots", std::move(robots)},
                                  {"obstacles", std::move(obstacles)}};
  {
    std::lock_guard lock(mutex_);
    frame["state"] = step_until_ ? "running" : to_string(state_);
    frame["speed"] = speed_;
  }
  if (selected >= 0) {
    if (auto id = runner_->robot_instance(selected)) {
      frame["wires"] = sim::Breakpoints::wire_values(runner_->runtime().instance(*id));
    }
    const LaserScan& scan = world.robot(selected).laser().scan();
    nlohmann::ordered_json ranges = nlohmann::ordered_json::array();
    for (double r : scan.ranges) ranges.push_back(rounded(r, 1e-3));
    frame["laser"] = {{"robot", robot},
                      {"first_angle", scan.first_angle},
                      {"angle_step", scan.angle_step},
                      {"max_range", scan.max_range},
                      {"ranges", std::move(ranges)}};
  }
  return frame;
}

void LiveRun::publish_frame() {
  last_frame_ = Clock::now();
  std::vector<std::shared_ptr<Stream>> streams;
  {
    std::lock_guard lock(mutex_);
    t_ = to_seconds(runner_->world().now());
    streams = streams_;
  }
  std::map<std::string, std::string> by_robot;  // one frame per selected robot
  for (auto& s : streams) {
    auto it = by_robot.find(s->robot());
    if (it == by_robot.end()) {
      it = by_robot.emplace(s->robot(), sse("frame", frame_json(s->robot()))).first;
    }
    s->set_frame(it->second);
  }
}

}  // namespace formica::studio
