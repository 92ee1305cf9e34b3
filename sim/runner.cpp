#include "sim/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "blocks/services.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

double seconds(Time t) {
  return to_seconds(t);
}

// Rounded for files people read; the trajectory hash uses the exact bits.
double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

// The root outputs the runner reads, by their place in robot_outputs().
enum RobotOutputIndex { kFormation, kTarget, kFormationError, kEvent };

// Before the output was called formation_error it was `error`, the name of every block's
// fault output.
constexpr const char* kRetiredErrorOutput = "error";

std::string hex64(uint64_t v) {
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(v));
  return hex;
}

}  // namespace

const std::vector<RobotOutput>& robot_outputs() {
  static const std::vector<RobotOutput> outputs = {
      {"formation", Type::string(), "the formation the robot keeps (square, line, ...)",
       "trajectory.csv's formation column; each change is a `formation` event, listed in "
       "summary.json's formation_switches, and opens settle_after_switch seconds that the "
       "formation error leaves out"},
      {"target", Type::vec2(), "where the robot should be now",
       "trajectory.csv's target_x and target_z columns"},
      {"formation_error", Type::number(), "the robot's distance to its target",
       "trajectory.csv's error column; summary.json's formation_error (steady-state RMS and "
       "max)"},
      {"event", Type::string(), "a line for the log",
       "a `diagram` event in events.jsonl, with the robot's name and the line as message"},
  };
  return outputs;
}

const RobotOutput* find_robot_output(std::string_view name) {
  for (const auto& o : robot_outputs()) {
    if (name == o.name) return &o;
  }
  return nullptr;
}

namespace {

// E110 for a root output the runner reads declared with a type it cannot read, W111 for
// the retired name `error`.
void check_outputs(const DiagramSpec& diagram, const std::string& robot, Diagnostics& diags) {
  std::string known;
  for (const auto& o : robot_outputs()) {
    known += std::string(known.empty() ? "" : ", ") + o.name + " (" + o.type.short_str() + ")";
  }
  for (const DeclSpec& d : diagram.outputs) {
    if (const RobotOutput* o = find_robot_output(d.name)) {
      if (!assignable(d.type, o->type)) {
        diags.add("E110", d.loc,
                  "root output '" + d.name + "' of the diagram of robot '" + robot + "' is " +
                      d.type.short_str() + ", but the scenario runner reads '" + d.name + "' as " +
                      o->type.short_str() + ": " + o->doc,
                  "declare it as " + o->type.short_str() +
                      ", or give it another name if it means something else; the outputs the "
                      "runner reads are " +
                      known,
                  robot);
      }
    } else if (d.name == kRetiredErrorOutput) {
      diags.add("W111", d.loc,
                "root output 'error' of the diagram of robot '" + robot +
                    "' is not read by the scenario runner: a robot's distance to its target is "
                    "called 'formation_error'",
                "rename it to 'formation_error' (its declaration and the wire into "
                "outputs.error); `error` is every block's fault output",
                robot);
    }
  }
}

}  // namespace

// What the runner keeps per robot: the services its diagram sees, and what its diagram's
// root outputs last said.
struct ScenarioRunner::RobotState : public OperatorService,
                                    public RadioService,
                                    public DialogService {
  ScenarioRunner* runner = nullptr;
  int index = 0;
  InstanceId instance = 0;
  RobotServices services;
  CompileOptions options;  // the scenario's params, then every edit
  std::map<std::string, double> axes;
  std::map<std::string, bool> buttons;
  std::string formation;
  double target_x = NAN;
  double target_z = NAN;
  double formation_error = NAN;

  double axis(const std::string& name) const override {
    auto it = axes.find(name);
    return it == axes.end() ? 0.0 : it->second;
  }
  bool button(const std::string& name) const override {
    auto it = buttons.find(name);
    return it != buttons.end() && it->second;
  }
  void publish(const std::string& topic, const Value& value) override {
    runner->publish(index, topic, value);
  }
  void message(DialogKind kind, const std::string& text) override {
    runner->dialog_message(index, kind, text);
  }
  int64_t prompt(const std::string& text) override { return runner->prompt(index, text); }
};

ScenarioRunner::ScenarioRunner(const ScenarioSpec& spec, const BlockRegistry& registry,
                               Diagnostics& diags)
    : spec_(spec),
      world_(std::make_unique<World>(spec.world)),
      runtime_(std::make_unique<Runtime>()),
      registry_(&registry) {
  for (const auto& o : spec_.obstacles) obstacles_.push_back(world_->add_obstacle(o.def));
  // Diagrams are compiled once per (file, parameters): four followers share one schedule.
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const Schedule>> cache;
  std::set<std::string> checked;  // files whose root outputs have been checked
  bool ok = true;
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    const RobotSpec& rs = spec_.robots[i];
    int index = world_->add_robot(rs.def);
    auto state = std::make_unique<RobotState>();
    state->runner = this;
    state->index = index;
    RobotServices from_world = world_->robot(index).services();
    state->services.drive = from_world.drive;
    state->services.gps = from_world.gps;
    state->services.compass = from_world.compass;
    state->services.odometry = from_world.odometry;
    state->services.laser = from_world.laser;
    state->services.bumpers = from_world.bumpers;
    state->services.radio = state.get();
    state->services.dialog = state.get();
    state->options.for_running = true;
    state->options.params = rs.params;
    state->options.params_loc = rs.params_loc;
    if (rs.def.name == spec_.operator_robot) {
      state->services.operator_input = state.get();
      operator_robot_ = index;
    }
    std::shared_ptr<const Schedule> schedule;
    if (!rs.diagram.empty()) {
      std::string key;
      for (const auto& [k, v] : rs.params) key += k + "=" + v.str() + ";";
      auto& cached = cache[{rs.diagram, key}];
      if (!cached) {
        Diagnostics local;
        CompileOptions options;
        options.params = rs.params;
        options.params_loc = rs.params_loc;
        options.for_running = true;
        auto diagram = load_diagram_file(rs.diagram, local);
        if (diagram) {
          auto compiled = compile(*diagram, registry, local, options);
          if (!local.has_errors()) cached = compiled;
        }
        if (local.has_errors()) {
          diags.add("E109", rs.diagram_loc,
                    "the diagram of robot '" + rs.def.name + "' has errors (below)", {},
                    rs.def.name);
        }
        diags.append(local);
        if (diagram && checked.insert(rs.diagram).second) {
          check_outputs(*diagram, rs.def.name, diags);
        }
      }
      schedule = cached;
      if (!schedule) ok = false;
    }
    if (schedule) {
      state->instance = runtime_->add(schedule, rs.def.name, &state->services,
                                      spec_.world.seed * 1000003u + static_cast<uint64_t>(index));
    } else {
      state->instance = UINT32_MAX;  // a robot without a diagram just stands there
    }
    robots_.push_back(std::move(state));
  }
  channel_gps_ = runtime_->channel(kChannelGps);
  channel_compass_ = runtime_->channel(kChannelCompass);
  channel_laser_ = runtime_->channel(kChannelLaser);
  channel_bumper_ = runtime_->channel(kChannelBumper);
  channel_operator_ = runtime_->channel(kChannelOperator);
  channel_motion_ = runtime_->channel(kChannelDriveMotion);
  channel_answer_ = runtime_->channel(kChannelPromptAnswer);
  answers_ = PromptAnswers(timeline_answers(spec_));

  std::map<InstanceId, int> robot_of;
  for (const auto& r : robots_) robot_of[r->instance] = r->index;
  robot_of_instance_.assign(runtime_->instance_count(), -1);
  for (const auto& r : robots_) {
    if (r->instance != UINT32_MAX) robot_of_instance_[r->instance] = r->index;
  }
  runtime_->on_output([this, robot_of](InstanceId id, const std::string& output, Instant at,
                                       const Value& v) {
    auto it = robot_of.find(id);
    if (it == robot_of.end()) return;
    const auto& names = robot_outputs();
    RobotState& r = *robots_[static_cast<size_t>(it->second)];
    // The types were checked when the diagrams were compiled; the value checks stay for
    // outputs declared `any`.
    if (output == names[kFormation].name && v.is_string()) {
      if (v.as_string() != r.formation) {
        log(at.t, json{{"kind", "formation"},
                       {"robot", spec_.robots[static_cast<size_t>(r.index)].def.name},
                       {"formation", v.as_string()},
                       {"from", r.formation}});
      }
      r.formation = v.as_string();
    } else if (output == names[kTarget].name && v.is_record() && v.as_record().fields.size() >= 2) {
      r.target_x = v.field(0).as_number();
      r.target_z = v.field(1).as_number();
    } else if (output == names[kFormationError].name && v.is_numeric()) {
      r.formation_error = v.as_number();
    } else if (output == names[kEvent].name && v.is_string()) {
      log(at.t, json{{"kind", "diagram"},
                     {"robot", spec_.robots[static_cast<size_t>(r.index)].def.name},
                     {"message", v.as_string()}});
    }
  });
  runtime_->on_fault([this, robot_of](InstanceId id, const FaultRecord& f) {
    auto it = robot_of.find(id);
    log(f.at.t,
        json{{"kind", "fault"},
             {"robot",
              it == robot_of.end() ? "" : spec_.robots[static_cast<size_t>(it->second)].def.name},
             {"block", f.block},
             {"code", f.code},
             {"message", f.message}});
  });

  fill_header();
  steady_after_ = from_seconds(spec_.expect.steady_after);
  settle_after_switch_ = spec_.expect.settle_after_switch;
  error_sums_.assign(robots_.size(), ErrorSums{});
  ok_ = ok && !diags.has_errors();
}

ScenarioRunner::~ScenarioRunner() = default;

void ScenarioRunner::fill_header() {
  header_.scenario = spec_.name;
  header_.file = spec_.file;
  std::error_code ec;
  header_.file_absolute = std::filesystem::absolute(spec_.file, ec).lexically_normal().string();
  header_.seed = spec_.world.seed;
  header_.physics_step = spec_.world.step;
  header_.physics_step_ns = world_->step_length();
  header_.control_period = spec_.control_period;
  header_.duration = spec_.duration;
  for (const auto& rs : spec_.robots) {
    RunRobot r{rs.def.name, rs.def.colour, rs.diagram, rs.def.start, json::object()};
    for (const auto& [k, v] : rs.params) r.params[k] = value_to_json(v);
    header_.robots.push_back(std::move(r));
  }
  for (const auto& o : spec_.obstacles) header_.obstacles.push_back(o.def);
  header_.operator_robot = spec_.operator_robot;
  header_.operator_live = spec_.operator_live;
}

void ScenarioRunner::log(Time t, json event) {
  RunEvent e;
  e.t = t;
  e.json = json::object();
  e.json["t"] = round6(seconds(t));
  for (auto& [k, v] : event.items()) e.json[k] = v;
  const std::string kind = e.kind();
  if (kind == "fault") ++faults_;
  if (kind == "bumper_pressed") ++bumper_presses_;
  if (kind == "formation") {
    last_switch_ = t;
    formation_switches_.push_back(e);
  }
  sinks_.event(e);
}

void ScenarioRunner::publish(int from_robot, const std::string& topic, const Value& v) {
  if (from_robot < 0 || static_cast<size_t>(from_robot) >= robots_.size()) {
    throw std::out_of_range(
        "ScenarioRunner::publish: topic '" + topic + "' from robot " + std::to_string(from_robot) +
        ", which does not exist (the scenario has " + std::to_string(robots_.size()) + ")");
  }
  // Every other robot's diagram hears it in the next microstep (Runtime::notify at now).
  int channel = runtime_->channel(radio_channel(topic));
  for (const auto& r : robots_) {
    if (r->index == from_robot || r->instance == UINT32_MAX) continue;
    if (!radio_link_up(from_robot, r->index)) continue;
    runtime_->notify(r->instance, channel, runtime_->now().t, v);
  }
}

bool ScenarioRunner::radio_link_up(int from, int to) const {
  const int n = static_cast<int>(robots_.size());
  if (from < 0 || from >= n || to < 0 || to >= n) {
    throw std::out_of_range("ScenarioRunner::radio_link_up: robots " + std::to_string(from) +
                            " and " + std::to_string(to) + " (the scenario has " +
                            std::to_string(n) + ")");
  }
  if (radio_off_.empty()) return true;  // no radio event yet
  if (radio_off_[static_cast<size_t>(from)] || radio_off_[static_cast<size_t>(to)]) return false;
  return !links_down_.count({std::min(from, to), std::max(from, to)});
}

// radio_loss and radio_restore: one link, or the robot's whole radio (restored, every link
// of it hears again).
void ScenarioRunner::set_radio(const ScenarioEvent& e, int robot, bool up) {
  radio_off_.resize(robots_.size(), false);
  if (e.with.empty()) {
    radio_off_[static_cast<size_t>(robot)] = !up;
    if (up)
      std::erase_if(links_down_,
                    [robot](const auto& l) { return l.first == robot || l.second == robot; });
    return;
  }
  const int other = find_robot(e.with);
  const std::pair<int, int> link{std::min(robot, other), std::max(robot, other)};
  if (up) {
    links_down_.erase(link);
  } else {
    links_down_.insert(link);
  }
}

std::vector<PromptAnswers::Given> ScenarioRunner::timeline_answers(const ScenarioSpec& spec) {
  std::vector<PromptAnswers::Given> answers;
  for (const OperatorStep& step : spec.operator_timeline) {
    if (step.answer) answers.push_back({step.at, *step.answer});
  }
  return answers;
}

void ScenarioRunner::dialog_message(int robot, DialogKind kind, const std::string& text) {
  const std::string& name = spec_.robots[static_cast<size_t>(robot)].def.name;
  if (kind == DialogKind::Speech) {
    log(runtime_->now().t, json{{"kind", "speech"}, {"robot", name}, {"message", text}});
    return;
  }
  const char* dialog = kind == DialogKind::Alert    ? "alert"
                       : kind == DialogKind::Prompt ? "prompt"
                                                    : "answer";
  log(runtime_->now().t,
      json{{"kind", "dialog"}, {"robot", name}, {"dialog", dialog}, {"message", text}});
}

// The prompt's answer is the earliest of the timeline's not yet given, when its time comes.
int64_t ScenarioRunner::prompt(int robot, const std::string& text) {
  dialog_message(robot, DialogKind::Prompt, text);
  const int64_t ticket = answers_.next_ticket();
  const InstanceId instance = robots_[static_cast<size_t>(robot)]->instance;
  if (auto answer = answers_.take(runtime_->now().t); answer && instance != UINT32_MAX) {
    runtime_->notify(instance, channel_answer_, answer->at,
                     PromptAnswer{ticket, answer->text}.to_value());
  }
  return ticket;
}

void ScenarioRunner::apply_due(Time t) {
  apply_edits(t);  // first: a live edit given between two steps was applied before them
  while (next_event_ < spec_.events.size() && spec_.events[next_event_].at <= t) {
    const ScenarioEvent& e = spec_.events[next_event_++];
    json j{{"kind", "world"}, {"event", to_string(e.kind)}, {"target", e.target}};
    apply_event(e, j);
    log(t, std::move(j));
  }
  while (next_operator_ < spec_.operator_timeline.size() &&
         spec_.operator_timeline[next_operator_].at <= t) {
    const OperatorStep& step = spec_.operator_timeline[next_operator_++];
    if (operator_robot_ < 0) continue;
    RobotState& r = *robots_[static_cast<size_t>(operator_robot_)];
    for (const auto& [k, v] : step.axes) r.axes[k] = v;
    for (const auto& [k, v] : step.buttons) r.buttons[k] = v;
    // A step that only answers a prompt changes no control.
    const bool answer_only = step.answer && step.axes.empty() && step.buttons.empty();
    if (r.instance != UINT32_MAX && !answer_only) {
      runtime_->notify(r.instance, channel_operator_, t, Value());
    }
  }
  apply_inputs(t);
}

// One timeline edit of the world; `line` (its events.jsonl line) gains the event's details.
void ScenarioRunner::apply_event(const ScenarioEvent& e, json& line) {
  const int robot = find_robot(e.target);
  ObstacleId obstacle;
  for (size_t i = 0; i < spec_.obstacles.size(); ++i) {
    if (spec_.obstacles[i].def.name == e.target) obstacle = obstacles_[i];
  }
  switch (e.kind) {
    case EventKind::RemoveObstacle:
      world_->remove_obstacle(obstacle);
      break;
    case EventKind::MoveObstacle:
      world_->move_obstacle(obstacle, e.pose);
      break;
    case EventKind::KillRobot:
      world_->kill_robot(robot);
      break;
    case EventKind::GpsDropoutStart:
      world_->set_gps_dropout(robot, true);
      break;
    case EventKind::GpsDropoutEnd:
      world_->set_gps_dropout(robot, false);
      break;
    case EventKind::LaserFail:
      world_->set_laser_failed(robot, true);
      break;
    case EventKind::LaserRestore:
      world_->set_laser_failed(robot, false);
      break;
    case EventKind::RadioLoss:
    case EventKind::RadioRestore:
      set_radio(e, robot, e.kind == EventKind::RadioRestore);
      if (!e.with.empty()) line["with"] = e.with;
      break;
    case EventKind::BumperStuck:
    case EventKind::BumperRelease:
      world_->set_bumper_stuck(robot, e.segment, e.kind == EventKind::BumperStuck);
      line["segment"] = e.segment;
      break;
    case EventKind::WheelSlip:
      world_->set_wheel_slip(robot, e.wheel, e.factor);
      line["wheel"] = e.wheel == 0 ? "left" : "right";
      line["factor"] = e.factor;
      break;
    case EventKind::DriveHang:
    case EventKind::DriveResume:
      world_->set_drive_hung(robot, e.kind == EventKind::DriveHang);
      break;
  }
}

// The live operator's inputs due at t, after the timeline's: the diagram hears one
// notification for all of them.
void ScenarioRunner::apply_inputs(Time t) {
  if (pending_inputs_.empty() || pending_inputs_.front().at > t) return;
  RobotState& r = *robots_[static_cast<size_t>(operator_robot_)];
  while (!pending_inputs_.empty() && pending_inputs_.front().at <= t) {
    const OperatorInput& in = pending_inputs_.front().input;
    for (const auto& [k, v] : in.axes) r.axes[k] = v;
    for (const auto& [k, v] : in.buttons) r.buttons[k] = v;
    sinks_.input(operator_input_line(t, spec_.operator_robot, in.axes, in.buttons));
    pending_inputs_.pop_front();
  }
  if (r.instance != UINT32_MAX) runtime_->notify(r.instance, channel_operator_, t, Value());
}

Time ScenarioRunner::operator_input(OperatorInput input) {
  return operator_input_at(world_->now() + world_->step_length(), std::move(input));
}

Time ScenarioRunner::operator_input_at(Time at, OperatorInput input) {
  const std::string where = "ScenarioRunner::operator_input: scenario '" + spec_.name + "'";
  if (operator_robot_ < 0) {
    throw std::logic_error(where + " has no operator (its \"operator\" names no robot)");
  }
  if (finished_) throw std::logic_error(where + ": the run is finished");
  for (const auto& [name, v] : input.axes) {
    if (!(std::fabs(v) <= 1.0)) {
      throw std::invalid_argument(where + ": axis '" + name + "' is " + std::to_string(v) +
                                  "; it must be in [-1, 1]");
    }
  }
  const Time now = world_->now();
  if (at <= now || (!pending_inputs_.empty() && at < pending_inputs_.back().at)) {
    throw std::invalid_argument(where + ": an input at " + std::to_string(at) +
                                " ns, not after now (" + std::to_string(now) +
                                " ns) or before one already waiting");
  }
  // Steps fall at whole multiples of the step from now on.
  const Time step = world_->step_length();
  const Time due = now + (at - now + step - 1) / step * step;
  pending_inputs_.push_back({due, std::move(input)});
  return due;
}

// Live tuning ------------------------------------------------------------------------------

namespace {

json replacement_json(const ScheduleReplacement& r) {
  return json{{"blocks", r.kept},
              {"retuned", r.retuned},
              {"restarted", r.restarted},
              {"added", r.added},
              {"dropped", r.dropped},
              {"variables", r.variables_kept},
              {"variables_reset", r.variables_reset},
              {"links_dropped", r.links_dropped},
              {"events", r.events_kept},
              {"events_dropped", r.events_dropped}};
}

}  // namespace

json EditReport::to_json() const {
  return json{{"t", to_seconds(at)},
              {"t_ns", at},
              {"applied", applied},
              {"kept", applied ? replacement_json(replacement) : json(nullptr)}};
}

const CompileOptions& ScenarioRunner::robot_options(int robot) const {
  robot_instance(robot);  // throws for no such robot
  return robots_[static_cast<size_t>(robot)]->options;
}

// The robot's diagram compiled with `options`, its root outputs checked (E110): null with
// the problems in diags.
std::shared_ptr<const Schedule> ScenarioRunner::compile_robot(int robot,
                                                              const CompileOptions& options,
                                                              Diagnostics& diags) const {
  const RobotSpec& rs = spec_.robots[static_cast<size_t>(robot)];
  const std::string* text = overlay_text(options.files, rs.diagram);
  auto diagram =
      text ? load_diagram_text(*text, rs.diagram, diags) : load_diagram_file(rs.diagram, diags);
  if (!diagram || diags.has_errors()) return nullptr;
  auto schedule = compile(*diagram, *registry_, diags, options);
  check_outputs(*diagram, rs.def.name, diags);
  return diags.has_errors() ? nullptr : schedule;
}

Time ScenarioRunner::edit(std::optional<Time> at, int robot, const EditFn& change, json line) {
  const auto id = robot_instance(robot);  // throws for no such robot
  const std::string& name = spec_.robots[static_cast<size_t>(robot)].def.name;
  const std::string where = "ScenarioRunner::edit: robot '" + name + "'";
  if (!id) throw std::logic_error(where + " has no diagram to edit");
  if (finished_) throw std::logic_error(where + ": the run is finished");
  const Time now = world_->now();
  const Time step = world_->step_length();
  if (at && (*at <= now || (!pending_edits_.empty() && *at < pending_edits_.back().at))) {
    throw std::invalid_argument(where + ": an edit at " + std::to_string(*at) +
                                " ns, not after now (" + std::to_string(now) +
                                " ns) or before one already waiting");
  }
  RobotState& r = *robots_[static_cast<size_t>(robot)];
  CompileOptions options = r.options;
  change(options);
  Diagnostics diags;
  auto schedule = compile_robot(robot, options, diags);
  if (!schedule) throw EditRefused(where + ": the edited diagram does not check", diags);
  r.options = std::move(options);
  const Time due = at ? now + (*at - now + step - 1) / step * step : now + step;
  line["t"] = to_seconds(due);
  line["t_ns"] = due;
  PendingEdit pending{due, robot, std::move(schedule), RunInput{due, {}}};
  pending.line.json = json{{"t", line["t"]}, {"t_ns", due}};
  for (auto& [k, v] : line.items()) pending.line.json[k] = v;
  last_edit_ = EditReport{robot, due, false, {}};
  // Between two steps, now is the wave boundary before the next one: nothing of the world
  // or the diagrams happens between here and its first wave that the edit could change.
  const bool waiting = !pending_edits_.empty() && pending_edits_.front().at <= due;
  if (!at && started_ && !in_step_ && !waiting) {
    apply_edit(pending);
  } else {
    auto after = std::upper_bound(pending_edits_.begin(), pending_edits_.end(), due,
                                  [](Time t, const PendingEdit& e) { return t < e.at; });
    pending_edits_.insert(after, std::move(pending));
  }
  return due;
}

void ScenarioRunner::apply_edit(PendingEdit& edit) {
  const RobotState& r = *robots_[static_cast<size_t>(edit.robot)];
  ScheduleReplacement kept = runtime_->replace_schedule(r.instance, std::move(edit.schedule));
  sinks_.input(edit.line);
  json event{{"kind", "edit"},
             {"robot", spec_.robots[static_cast<size_t>(edit.robot)].def.name},
             {"edit", edit.line.json.value("kind", "")}};
  for (const char* key : {"block", "name", "value", "file"}) {
    if (edit.line.json.contains(key)) event[key] = edit.line.json[key];
  }
  event["kept"] = replacement_json(kept);
  if (last_edit_ && last_edit_->robot == edit.robot && last_edit_->at == edit.at) {
    last_edit_->applied = true;
    last_edit_->replacement = kept;
  }
  log(edit.at, std::move(event));
}

void ScenarioRunner::apply_edits(Time t) {
  while (!pending_edits_.empty() && pending_edits_.front().at <= t) {
    apply_edit(pending_edits_.front());
    pending_edits_.pop_front();
  }
}

namespace {

json edit_line(const char* kind, const std::string& robot) {
  return json{{"kind", kind}, {"robot", robot}};
}

}  // namespace

Time ScenarioRunner::edit_param(int robot, std::string name, Value value) {
  return edit_param_at_or_now(std::nullopt, robot, std::move(name), std::move(value));
}

Time ScenarioRunner::edit_param_at(Time at, int robot, std::string name, Value value) {
  return edit_param_at_or_now(at, robot, std::move(name), std::move(value));
}

Time ScenarioRunner::edit_block_param(int robot, std::string block, std::string name, Value value) {
  return edit_block_param_at_or_now(std::nullopt, robot, std::move(block), std::move(name),
                                    std::move(value));
}

Time ScenarioRunner::edit_block_param_at(Time at, int robot, std::string block, std::string name,
                                         Value value) {
  return edit_block_param_at_or_now(at, robot, std::move(block), std::move(name), std::move(value));
}

Time ScenarioRunner::edit_diagram(int robot, std::string file, std::string text) {
  return edit_diagram_at_or_now(std::nullopt, robot, std::move(file), std::move(text));
}

Time ScenarioRunner::edit_diagram_at(Time at, int robot, std::string file, std::string text) {
  return edit_diagram_at_or_now(at, robot, std::move(file), std::move(text));
}

Time ScenarioRunner::edit_param_at_or_now(std::optional<Time> at, int robot, std::string name,
                                          Value value) {
  robot_instance(robot);
  json line = edit_line("param", spec_.robots[static_cast<size_t>(robot)].def.name);
  line["name"] = name;
  line["value"] = value_to_json(value);
  return edit(
      at, robot, [&](CompileOptions& o) { o.params[name] = value; }, std::move(line));
}

Time ScenarioRunner::edit_block_param_at_or_now(std::optional<Time> at, int robot,
                                                std::string block, std::string name, Value value) {
  robot_instance(robot);
  json line = edit_line("param", spec_.robots[static_cast<size_t>(robot)].def.name);
  line["block"] = block;
  line["name"] = name;
  line["value"] = value_to_json(value);
  return edit(
      at, robot, [&](CompileOptions& o) { o.block_params[block][name] = value; }, std::move(line));
}

Time ScenarioRunner::edit_diagram_at_or_now(std::optional<Time> at, int robot, std::string file,
                                            std::string text) {
  robot_instance(robot);
  json line = edit_line("diagram", spec_.robots[static_cast<size_t>(robot)].def.name);
  line["file"] = file;
  line["text"] = text;
  return edit(
      at, robot, [&](CompileOptions& o) { o.files[file] = text; }, std::move(line));
}

std::vector<int> ScenarioRunner::robots_using(const std::string& file) const {
  const std::string key = canonical_path(file);
  std::vector<int> out;
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    const RobotState& r = *robots_[i];
    if (r.instance == UINT32_MAX) continue;
    // Every diagram file the robot's diagram reads, from the edited texts where there are.
    std::vector<std::string> todo = {spec_.robots[i].diagram};
    std::set<std::string> seen;
    bool uses = false;
    while (!todo.empty() && !uses && seen.size() < 256) {
      const std::string path = todo.back();
      todo.pop_back();
      if (!seen.insert(canonical_path(path)).second) continue;
      uses = canonical_path(path) == key;
      Diagnostics ignored;
      const std::string* text = overlay_text(r.options.files, path);
      auto spec = text ? load_diagram_text(*text, path, ignored) : load_diagram_file(path, ignored);
      if (!spec) continue;
      for (const auto& b : spec->blocks) {
        if (registry_->find(b.type)) continue;
        std::string sub = find_sub_diagram_file(b.type, path);
        if (!sub.empty()) todo.push_back(sub);
      }
    }
    if (uses) out.push_back(static_cast<int>(i));
  }
  return out;
}

void ScenarioRunner::drain_world() {
  updates_.clear();
  world_->drain_sensor_updates(updates_);
  for (const SensorUpdate& u : updates_) {
    const RobotState& r = *robots_[static_cast<size_t>(u.robot)];
    if (r.instance == UINT32_MAX) {
      if (u.sensor == SensorKind::Laser && sinks_want_scans_) {
        sinks_.scan(RobotScan{u.t, u.robot, &world_->robot(u.robot).laser().scan()});
      }
      continue;
    }
    switch (u.sensor) {
      case SensorKind::Gps:
        // A dropout that began at this step (a timeline event, applied after the sensors)
        // took back the fix it would announce.
        if (world_->robot(u.robot).gps().dropout()) break;
        runtime_->notify(r.instance, channel_gps_, u.t, Value());
        break;
      case SensorKind::Compass:
        runtime_->notify(r.instance, channel_compass_, u.t, Value());
        break;
      case SensorKind::Laser:
        if (sinks_want_scans_) {
          sinks_.scan(RobotScan{u.t, u.robot, &world_->robot(u.robot).laser().scan()});
        }
        runtime_->notify(r.instance, channel_laser_, u.t, Value());
        break;
      case SensorKind::Odometry:
        break;
    }
  }
  world_events_.clear();
  world_->drain_events(world_events_);
  for (const WorldEvent& e : world_events_) {
    const std::string& name = spec_.robots[static_cast<size_t>(e.robot)].def.name;
    const RobotState& r = *robots_[static_cast<size_t>(e.robot)];
    switch (e.kind) {
      case WorldEventKind::BumperPressed:
      case WorldEventKind::BumperReleased: {
        bool pressed = e.kind == WorldEventKind::BumperPressed;
        if (r.instance != UINT32_MAX) {
          runtime_->notify(r.instance, channel_bumper_, e.t,
                           BumperEvent{e.segment, pressed}.to_value());
        }
        log(e.t, json{{"kind", pressed ? "bumper_pressed" : "bumper_released"},
                      {"robot", name},
                      {"segment", e.segment}});
        break;
      }
      case WorldEventKind::CollisionBegan:
      case WorldEventKind::CollisionEnded: {
        bool began = e.kind == WorldEventKind::CollisionBegan;
        std::string other;
        if (e.other.kind == BodyRef::Kind::Robot) {
          other = spec_.robots[e.other.index].def.name;
        } else if (e.other.kind == BodyRef::Kind::Obstacle) {
          for (size_t i = 0; i < obstacles_.size(); ++i) {
            if (obstacles_[i].index == e.other.index &&
                obstacles_[i].generation == e.other.generation) {
              other = spec_.obstacles[i].def.name;
            }
          }
        }
        if (began) ++collisions_;
        log(e.t, json{{"kind", began ? "collision" : "collision_end"},
                      {"robot", name},
                      {"with", other},
                      {"x", round6(e.position.x)},
                      {"z", round6(e.position.z)}});
        break;
      }
      case WorldEventKind::DriveFault:
        log(e.t, json{{"kind", "drive_fault"},
                      {"robot", name},
                      {"fault", std::string(to_string(e.fault))}});
        break;
      case WorldEventKind::RobotKilled:
        log(e.t, json{{"kind", "robot_killed"}, {"robot", name}});
        break;
      case WorldEventKind::MotionCompleted:
      case WorldEventKind::MotionCancelled:
        notify_motion(e);
        break;
    }
  }
}

// A cancellation made in a wave reaches the world's outbox after that wave's step, with the
// wave's time: it starts a wave in the next microstep of that time, before the next step's.
void ScenarioRunner::notify_motion(const WorldEvent& e) {
  const RobotState& r = *robots_[static_cast<size_t>(e.robot)];
  if (r.instance == UINT32_MAX) return;
  const DriveMotionEvent motion{static_cast<int64_t>(e.motion),
                                e.kind == WorldEventKind::MotionCompleted, e.amount};
  runtime_->notify(r.instance, channel_motion_, std::max(e.t, runtime_->now().t),
                   motion.to_value());
}

void ScenarioRunner::record(Time t) {
  // The summary keeps only the smallest clearances of the run, so nothing farther than
  // the larger of the two so far can change it: searching only that far gives the same
  // metrics at a fraction of the cost once robots have passed near something.
  const double reach = std::min(10.0, std::max(min_robot_clearance_, min_obstacle_clearance_));
  auto clearance = world_->min_clearance(reach);
  // Every switch so far happened at or before t, so t is in a switch's transient exactly
  // when it is in the latest one's.
  const bool transient = last_switch_ && t < *last_switch_ + from_seconds(settle_after_switch_);
  auto mix = [this](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      trajectory_hash_ ^= b[i];
      trajectory_hash_ *= 1099511628211ull;
    }
  };
  for (const auto& r : robots_) {
    const Robot& robot = world_->robot(r->index);
    const TrajectoryRow row{
        t,           r->index,    robot.pose(),      robot.wheel_powers(), r->formation,
        r->target_x, r->target_z, r->formation_error};
    mix(&row.t, sizeof row.t);
    mix(&row.pose, sizeof row.pose);
    mix(&row.powers, sizeof row.powers);
    // A killed robot claims no place any more: its error is not the formation's.
    if (!std::isnan(row.formation_error) && t >= steady_after_ && !transient && !robot.killed()) {
      ErrorSums& s = error_sums_[static_cast<size_t>(r->index)];
      s.sum += row.formation_error * row.formation_error;
      s.max = std::max(s.max, row.formation_error);
      ++s.n;
    }
    const Clearance& c = clearance[static_cast<size_t>(r->index)];
    min_robot_clearance_ = std::min(min_robot_clearance_, c.to_robot);
    min_obstacle_clearance_ = std::min(min_obstacle_clearance_, c.to_obstacle);
    ++rows_recorded_;
    sinks_.row(row);
  }
  record_obstacles(t);
}

// The movable obstacles still in the world (obstacles.csv); static ones never move.
void ScenarioRunner::record_obstacles(Time t) {
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    if (!spec_.obstacles[i].def.movable) continue;
    const Obstacle* o = world_->obstacle(obstacles_[i]);
    if (o) sinks_.obstacle(ObstacleRow{t, static_cast<int>(i), o->pose()});
  }
}

// The run so far without the waves at t = 0: those are the first physics step's.
void ScenarioRunner::begin() {
  started_ = true;
  auto wall_start = std::chrono::steady_clock::now();
  sinks_want_scans_ = sinks_.wants_scans();
  sinks_.begin(header_);
  world_->start();
  runtime_->start();
  apply_due(0);
  drain_world();
  in_step_ = true;
  step_time_ = 0;
  wall_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

void ScenarioRunner::start() {
  if (!ok_ || started_) return;
  begin();
  runtime_->run_until(0);
  end_step();
}

void ScenarioRunner::begin_step() {
  auto t0 = std::chrono::steady_clock::now();
  world_->step();
  step_time_ = world_->now();
  apply_due(step_time_);
  drain_world();
  in_step_ = true;
  world_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool ScenarioRunner::wave_due() const {
  const auto next = runtime_->next_event();
  return next && next->t <= step_time_;
}

WaveRun ScenarioRunner::run_one_wave() {
  WaveRun w;
  w.at = *runtime_->next_event();
  w.instance = *runtime_->next_instance();
  w.robot = robot_of_instance(w.instance);
  runtime_->step();
  w.wave = runtime_->waves();
  if (watch_) w.watch_hit = watch_(w.instance);
  watch_hit_ = w.watch_hit;
  return w;
}

// The waves of the current physics step: all of them, or, with a watch, up to the first
// after which it says stop (true). Runtime::run_until is Runtime::step for every event up
// to the step's time, then the runtime's clock set to it: so is the watch's path.
bool ScenarioRunner::run_waves() {
  auto t0 = std::chrono::steady_clock::now();
  bool hit = false;
  if (watch_) {
    while (!hit && wave_due()) hit = run_one_wave().watch_hit;
  }
  if (!hit) runtime_->run_until(step_time_);
  diagram_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return hit;
}

// The physics step's waves are done: its rows, if it is a control tick's (true).
bool ScenarioRunner::end_step() {
  in_step_ = false;
  if (step_time_ < next_row_) return false;
  record(step_time_);
  next_row_ += spec_.control_period;
  return true;
}

void ScenarioRunner::run(std::optional<Time> until) {
  if (!ok_) {
    throw std::logic_error("ScenarioRunner::run: scenario '" + spec_.name +
                           "' did not build (see its diagnostics; check ok() first)");
  }
  if (until && *until < world_->now()) {
    throw std::invalid_argument("ScenarioRunner::run: scenario '" + spec_.name + "' until " +
                                std::to_string(to_seconds(*until)) + " s, before now (" +
                                std::to_string(to_seconds(world_->now())) + " s)");
  }
  if (!started_) begin();
  const Time end = until ? std::min(*until, spec_.duration) : spec_.duration;
  auto wall_start = std::chrono::steady_clock::now();
  watch_hit_ = false;
  // A stop is honoured only once the rows of a control tick are out: every wave up to
  // now has run, and the last row's time is the world's time (and the summary's).
  bool stopping = !in_step_ && stop_requested();
  while (true) {
    if (!in_step_) {
      if (world_->now() >= end || stopping) break;
      begin_step();
    }
    if (run_waves()) break;  // the watch stopped it between two waves
    if (end_step()) stopping = stop_requested();
  }
  wall_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

std::optional<WaveRun> ScenarioRunner::step_wave() {
  if (!ok_) {
    throw std::logic_error("ScenarioRunner::step_wave: scenario '" + spec_.name +
                           "' did not build (see its diagnostics; check ok() first)");
  }
  if (!started_) begin();
  watch_hit_ = false;
  while (true) {
    if (in_step_) {
      if (wave_due()) return run_one_wave();
      runtime_->run_until(step_time_);
      end_step();
    }
    if (world_->now() >= spec_.duration) return std::nullopt;
    begin_step();
  }
}

int ScenarioRunner::find_robot(std::string_view name) const {
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    if (spec_.robots[i].def.name == name) return static_cast<int>(i);
  }
  return -1;
}

std::optional<InstanceId> ScenarioRunner::robot_instance(int robot) const {
  if (robot < 0 || static_cast<size_t>(robot) >= robots_.size()) {
    throw std::out_of_range("ScenarioRunner::robot_instance: no robot " + std::to_string(robot) +
                            " (the scenario has " + std::to_string(robots_.size()) + ")");
  }
  const InstanceId id = robots_[static_cast<size_t>(robot)]->instance;
  if (id == UINT32_MAX) return std::nullopt;
  return id;
}

int ScenarioRunner::robot_of_instance(InstanceId id) const {
  return id < robot_of_instance_.size() ? robot_of_instance_[id] : -1;
}

void ScenarioRunner::finish() {
  if (!ok_ || finished_) return;
  start();  // a run finished before it ran still has its t = 0 row
  if (in_step_) {
    // The rest of a step the watch stopped in: the files end with the step's rows.
    runtime_->run_until(step_time_);
    end_step();
  }
  finished_ = true;
  sinks_.summary(summary_figures());
  sinks_.end();
}

RunSummary ScenarioRunner::summary_figures() const {
  RunSummary s;
  s.scenario = spec_.name;
  s.seed = spec_.world.seed;
  s.duration = seconds(world_->now());
  s.stopped_early = world_->now() < spec_.duration;
  s.physics_step = spec_.world.step;
  s.robots = spec_.robots.size();
  s.collisions = collisions_;
  s.min_robot_clearance = min_robot_clearance_;
  s.min_obstacle_clearance = min_obstacle_clearance_;
  s.steady_after = spec_.expect.steady_after;
  s.settle_after_switch = settle_after_switch_;
  double all_sum = 0;
  double all_max = 0;
  size_t all_n = 0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    const auto [sum, max, n] = error_sums_[i];
    if (n == 0) continue;
    s.per_robot.push_back({spec_.robots[i].def.name, std::sqrt(sum / double(n)), max, n});
    all_sum += sum;
    all_max = std::max(all_max, max);
    all_n += n;
  }
  if (all_n) {
    s.error_rms = std::sqrt(all_sum / double(all_n));
    s.error_max = all_max;
  }
  s.formation_switches = formation_switches_;
  s.faults = faults_;
  s.bumper_presses = bumper_presses_;
  s.waves = runtime_->waves();
  s.wall_seconds = wall_seconds_;
  s.real_time_factor = wall_seconds_ > 0 ? seconds(world_->now()) / wall_seconds_ : 0.0;
  s.trajectory_hash = hex64(trajectory_hash_);
  s.world_hash = hex64(world_->state_hash());
  return s;
}

}  // namespace formica::sim
