// A scenario running inside the studio server: its own thread steps the runner in slices
// (at one time real time, ten times, or as fast as it goes), writes the run's files, and
// streams frames and events to every browser tab watching it (docs/studio-api.md).
//
//   auto run = LiveRun::create(1, "paper.scenario.json", "out/studio/paper", diags);
//   auto tab = run->subscribe("leader");   // a stream: header, then frames and events
//   run->play();
//   std::string chunk = tab->next(std::chrono::milliseconds(250));
//
// Everything the runner touches stays on the run's thread: controls from other threads are
// queued to it, and frames are built there. A stream never makes the run wait: a slow one
// gets the newest frame instead of a queue of them, and one that goes away is dropped.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/diagnostics.h"
#include "sim/breakpoints.h"
#include "sim/run_files.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace formica::studio {

/// One browser tab's view of a run: the server-sent events it has not read yet.
class Stream {
 public:
  explicit Stream(std::string robot) : robot_(std::move(robot)) {}
  const std::string& robot() const { return robot_; }

  /// The next text to send (one or more whole SSE events), waiting up to `wait`; "" when
  /// nothing came. Events first, in order, then the newest frame.
  std::string next(std::chrono::milliseconds wait);
  bool closed() const;

  // From the run's thread.
  void push_event(std::string sse);
  void set_frame(std::string sse);
  void close();

  static constexpr size_t kMaxQueued = 4096;  // events kept for a tab that does not read

 private:
  std::string robot_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::string> events_;
  std::string frame_;
  size_t dropped_ = 0;
  bool closed_ = false;
};

/// "event: NAME\ndata: JSON\n\n".
std::string sse(std::string_view name, const nlohmann::ordered_json& data);

enum class RunState { Paused, Running, Finished };
const char* to_string(RunState state);

class LiveRun {
 public:
  /// Loads and builds the scenario, its files going to `out_dir`. Null, with the problems in
  /// diags, if it does not build. The run starts paused.
  static std::unique_ptr<LiveRun> create(int id, const std::string& scenario_path,
                                         const std::string& out_dir, Diagnostics& diags);
  ~LiveRun();  // stops the thread; the files hold the run so far
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  int id() const { return id_; }
  const std::string& scenario() const { return scenario_path_; }
  const std::string& out_dir() const { return out_dir_; }

  // Controls, from any thread; they act on the run's thread, in the order given.
  void play();
  void pause();
  /// Advances `dt` of simulated time (paused afterwards).
  void step(Time dt);
  /// 1 is real time, 10 ten times faster; 0 as fast as it goes.
  void set_speed(double speed);
  /// Ends the run: the summary is written, the streams are told.
  void stop();
  /// Runs one wave (of whichever robot's diagram is next; paused afterwards).
  void step_wave();
  /// Runs `fn` on the run's thread with the runner (a live operator input, a breakpoint).
  void post(std::function<void(sim::ScenarioRunner&)> fn);
  /// Runs `fn` there and waits for it: "" when it returned, else what it threw.
  std::string call(std::function<void(sim::ScenarioRunner&)> fn);

  /// The live operator's axes and buttons, taking effect at the next physics step and
  /// recorded in inputs.jsonl. "" or why not (not live, an axis out of [-1, 1], ...).
  std::string operator_input(sim::OperatorInput input);
  /// A breakpoint on a robot's wire: its index, or throws std::invalid_argument (an
  /// unknown robot or wire, a condition that does not fit the wire).
  size_t add_breakpoint(sim::Breakpoint breakpoint);
  void clear_breakpoints();
  /// Removes the breakpoint at `index` (the later ones move up); false if there is none.
  bool remove_breakpoint(size_t index);
  /// [{"robot", "wire", "condition", "operand"}]
  nlohmann::ordered_json breakpoints() const;
  /// The robot's diagram as the studio draws it (engine/compile/diagram_view.h), or null for
  /// an unknown robot: as edited (edit()), with "params", the root diagram's parameter
  /// values in this run.
  nlohmann::ordered_json diagram_view(const std::string& robot);
  /// Edits a running robot's diagram (POST /api/runs/ID/edit, docs/studio-api.md) on the
  /// run's thread, at the next wave boundary: `body` is {"robot", "kind": "param", "name",
  /// "value", "block"?} or {"robot", "kind": "diagram", "file" (absolute), "text"}; robot
  /// "*" edits every robot whose diagram uses the file. Returns {"t_ns", "t", "applied",
  /// "robots": [...], "kept": {robot: {...}}}. Throws sim::EditRefused (the run unchanged)
  /// or std::invalid_argument (no such robot, a bad body).
  nlohmann::ordered_json edit(const nlohmann::json& body);

  /// A new stream: the header first, then frames and events. `robot` selects whose laser
  /// the frames carry ("" for none).
  std::shared_ptr<Stream> subscribe(const std::string& robot);
  void unsubscribe(const std::shared_ptr<Stream>& stream);
  size_t stream_count() const;

  /// {"id", "scenario", "state", "t", "duration", "speed", "out"}.
  nlohmann::ordered_json status() const;
  const nlohmann::ordered_json& header() const { return header_; }
  /// Waits (for tests) until the run's thread has done every control posted so far.
  void sync();

  static constexpr auto kFramePeriod = std::chrono::milliseconds(33);

 private:
  class Tap;
  LiveRun(int id, std::string scenario_path, std::string out_dir, sim::ScenarioSpec spec,
          Diagnostics& diags);
  void loop();
  bool take_commands(std::unique_lock<std::mutex>& lock);
  void advance();
  void publish_frame();
  void broadcast(const std::string& sse_text);
  void finish_run(const char* reason);
  void paused_at(const char* reason, nlohmann::ordered_json detail);
  nlohmann::ordered_json edit_on_thread(const nlohmann::json& body);
  void rearm_breakpoints();
  nlohmann::ordered_json frame_json(const std::string& robot);
  nlohmann::ordered_json make_header() const;

  int id_;
  std::string scenario_path_;
  std::string out_dir_;
  sim::ScenarioSpec spec_;
  std::unique_ptr<sim::ScenarioRunner> runner_;
  std::unique_ptr<sim::RunFileSink> files_;
  std::unique_ptr<Tap> tap_;
  std::unique_ptr<sim::Breakpoints> breakpoints_;
  nlohmann::ordered_json breakpoint_list_ = nlohmann::ordered_json::array();  // under mutex_
  nlohmann::ordered_json header_;

  mutable std::mutex mutex_;  // guards what follows, up to the thread
  std::condition_variable wake_;
  std::deque<std::function<void()>> commands_;
  uint64_t posted_ = 0;
  uint64_t done_ = 0;
  std::condition_variable done_cv_;
  std::vector<std::shared_ptr<Stream>> streams_;
  RunState state_ = RunState::Paused;
  double speed_ = 1;
  double t_ = 0;  // simulated seconds, as of the last frame
  bool quit_ = false;

  // The run's thread only.
  std::chrono::steady_clock::time_point last_frame_{};
  std::chrono::steady_clock::time_point pace_wall_{};
  Time pace_sim_ = 0;
  std::optional<Time> step_until_;
  bool step_wave_ = false;
  std::deque<std::pair<std::chrono::steady_clock::time_point, Time>> rtf_window_;
  std::thread thread_;
};

}  // namespace formica::studio
