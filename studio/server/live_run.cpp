#include "studio/server/live_run.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "blocks/library.h"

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
  void event(const sim::RunEvent& event) override { run_.broadcast(sse("event", event.json)); }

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
  std::set<std::string> buttons;
  for (const auto& step : spec_.operator_timeline) {
    for (const auto& [name, value] : step.buttons) buttons.insert(name);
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
            {"live", false},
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
  for (auto& c : commands) c();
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
