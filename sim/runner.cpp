#include "sim/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "blocks/services.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

const Type& bumper_event_type() {
  static const Type t =
      Type::record("bumper_event", {{"segment", Type::integer()}, {"pressed", Type::boolean()}});
  return t;
}

double seconds(Time t) {
  return to_seconds(t);
}

// Rounded for files people read; the trajectory hash uses the exact bits.
double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

bool write_atomically(const std::filesystem::path& path, const std::string& text,
                      std::string& error) {
  // Write beside the target, then rename over it: a killed run leaves either the old
  // file or the new one, never half of one.
  auto tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      error = "cannot write " + tmp.string();
      return false;
    }
    out << text;
    out.flush();
    if (!out) {
      error = "cannot write " + tmp.string();
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = "cannot rename " + tmp.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

// What the runner keeps per robot: the services its diagram sees, and what its diagram's
// root outputs last said.
struct ScenarioRunner::RobotState : public OperatorService, public RadioService {
  ScenarioRunner* runner = nullptr;
  int index = 0;
  InstanceId instance = 0;
  RobotServices services;
  std::map<std::string, double> axes;
  std::map<std::string, bool> buttons;
  std::string formation;
  double target_x = NAN;
  double target_z = NAN;
  double error = NAN;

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
};

ScenarioRunner::ScenarioRunner(const ScenarioSpec& spec, const BlockRegistry& registry,
                               Diagnostics& diags)
    : spec_(spec),
      world_(std::make_unique<World>(spec.world)),
      runtime_(std::make_unique<Runtime>()) {
  for (const auto& o : spec_.obstacles) obstacles_.push_back(world_->add_obstacle(o.def));
  // Diagrams are compiled once per (file, parameters): four followers share one schedule.
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const Schedule>> cache;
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
    state->services.laser = from_world.laser;
    state->services.bumpers = from_world.bumpers;
    state->services.radio = state.get();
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
        cached = compile_file(rs.diagram, registry, local, options);
        if (local.has_errors()) {
          diags.add("E109", rs.diagram_loc,
                    "the diagram of robot '" + rs.def.name + "' has errors (below)", {},
                    rs.def.name);
        }
        diags.append(local);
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

  std::map<InstanceId, int> robot_of;
  for (const auto& r : robots_) robot_of[r->instance] = r->index;
  runtime_->on_output(
      [this, robot_of](InstanceId id, const std::string& output, Instant at, const Value& v) {
        auto it = robot_of.find(id);
        if (it == robot_of.end()) return;
        RobotState& r = *robots_[static_cast<size_t>(it->second)];
        if (output == "formation" && v.is_string()) {
          if (v.as_string() != r.formation) {
            log(at.t, json{{"kind", "formation"},
                           {"robot", spec_.robots[static_cast<size_t>(r.index)].def.name},
                           {"formation", v.as_string()},
                           {"from", r.formation}});
          }
          r.formation = v.as_string();
        } else if (output == "target" && v.is_record() && v.as_record().fields.size() >= 2) {
          r.target_x = v.field(0).as_number();
          r.target_z = v.field(1).as_number();
        } else if (output == "error" && v.is_numeric()) {
          r.error = v.as_number();
        } else if (output == "event" && v.is_string()) {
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
  killed_at_.assign(robots_.size(), -1);
  ok_ = ok && !diags.has_errors();
}

ScenarioRunner::~ScenarioRunner() = default;

void ScenarioRunner::log(Time t, json event) {
  json line = json::object();
  line["t"] = round6(seconds(t));
  for (auto& [k, v] : event.items()) line[k] = v;
  events_.push_back({t, std::move(line)});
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
    runtime_->notify(r->instance, channel, runtime_->now().t, v);
  }
}

void ScenarioRunner::apply_due(Time t) {
  while (next_event_ < spec_.events.size() && spec_.events[next_event_].at <= t) {
    const ScenarioEvent& e = spec_.events[next_event_++];
    json j{{"kind", "world"}, {"event", to_string(e.kind)}, {"target", e.target}};
    int robot = -1;
    for (size_t i = 0; i < spec_.robots.size(); ++i) {
      if (spec_.robots[i].def.name == e.target) robot = static_cast<int>(i);
    }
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
    }
    log(t, std::move(j));
  }
  while (next_operator_ < spec_.operator_timeline.size() &&
         spec_.operator_timeline[next_operator_].at <= t) {
    const OperatorStep& step = spec_.operator_timeline[next_operator_++];
    if (operator_robot_ < 0) continue;
    RobotState& r = *robots_[static_cast<size_t>(operator_robot_)];
    for (const auto& [k, v] : step.axes) r.axes[k] = v;
    for (const auto& [k, v] : step.buttons) r.buttons[k] = v;
    if (r.instance != UINT32_MAX) runtime_->notify(r.instance, channel_operator_, t, Value());
  }
}

void ScenarioRunner::drain_world() {
  updates_.clear();
  world_->drain_sensor_updates(updates_);
  for (const SensorUpdate& u : updates_) {
    const RobotState& r = *robots_[static_cast<size_t>(u.robot)];
    if (r.instance == UINT32_MAX) continue;
    switch (u.sensor) {
      case SensorKind::Gps:
        runtime_->notify(r.instance, channel_gps_, u.t, Value());
        break;
      case SensorKind::Compass:
        runtime_->notify(r.instance, channel_compass_, u.t, Value());
        break;
      case SensorKind::Laser:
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
          runtime_->notify(
              r.instance, channel_bumper_, e.t,
              Value::record(bumper_event_type(), {Value(int64_t{e.segment}), Value(pressed)}));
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
    }
  }
}

void ScenarioRunner::record(Time t) {
  // The summary keeps only the smallest clearances of the run, so nothing farther than
  // the larger of the two so far can change it: searching only that far gives the same
  // metrics at a fraction of the cost once robots have passed near something.
  const double reach = std::min(10.0, std::max(min_robot_clearance_, min_obstacle_clearance_));
  auto clearance = world_->min_clearance(reach);
  for (const auto& r : robots_) {
    const Robot& robot = world_->robot(r->index);
    rows_.push_back(TrajectoryRow{t, r->index, robot.pose(), robot.wheel_powers(), r->formation,
                                  r->target_x, r->target_z, r->error});
    const Clearance& c = clearance[static_cast<size_t>(r->index)];
    min_robot_clearance_ = std::min(min_robot_clearance_, c.to_robot);
    min_obstacle_clearance_ = std::min(min_obstacle_clearance_, c.to_obstacle);
  }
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
  Time end = until ? std::min(*until, spec_.duration) : spec_.duration;
  auto wall_start = std::chrono::steady_clock::now();
  if (!runtime_->started()) {
    world_->start();
    runtime_->start();
    apply_due(0);
    drain_world();
    runtime_->run_until(0);
    record(0);
    next_row_ = spec_.control_period;
  }
  using clock = std::chrono::steady_clock;
  while (world_->now() < end) {
    auto t0 = clock::now();
    world_->step();
    Time t = world_->now();
    apply_due(t);
    drain_world();
    auto t1 = clock::now();
    runtime_->run_until(t);
    auto t2 = clock::now();
    world_seconds_ += std::chrono::duration<double>(t1 - t0).count();
    diagram_seconds_ += std::chrono::duration<double>(t2 - t1).count();
    if (t >= next_row_) {
      record(t);
      next_row_ += spec_.control_period;
    }
  }
  wall_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

nlohmann::ordered_json ScenarioRunner::summary() const {
  json s = json::object();
  s["scenario"] = spec_.name;
  s["seed"] = spec_.world.seed;
  s["duration"] = seconds(world_->now());
  s["physics_step"] = spec_.world.step;
  s["robots"] = spec_.robots.size();
  s["collisions"] = collisions_;
  json clearance = json::object();
  clearance["robot_robot"] =
      std::isfinite(min_robot_clearance_) ? json(round6(min_robot_clearance_)) : json(nullptr);
  clearance["robot_obstacle"] = std::isfinite(min_obstacle_clearance_)
                                    ? json(round6(min_obstacle_clearance_))
                                    : json(nullptr);
  double overall = std::min(min_robot_clearance_, min_obstacle_clearance_);
  clearance["overall"] = std::isfinite(overall) ? json(round6(overall)) : json(nullptr);
  s["min_clearance"] = clearance;

  // Formation error over the steady state: after `steady_after` and outside the seconds
  // that follow a formation switch (the transition is expected to open the error).
  Time steady = from_seconds(spec_.expect.steady_after);
  double settle = spec_.expect.raw.value("settle_after_switch", 0.0);
  std::vector<Time> switches;
  for (const auto& e : events_) {
    if (e.json.value("kind", "") == "formation") switches.push_back(e.t);
  }
  auto in_transient = [&](Time t) {
    for (Time sw : switches) {
      if (t >= sw && t < sw + from_seconds(settle)) return true;
    }
    return false;
  };
  // One pass over the rows, each robot's sums in row order.
  struct ErrorSums {
    double sum = 0;
    double max = 0;
    size_t n = 0;
  };
  std::vector<ErrorSums> sums(robots_.size());
  for (const auto& row : rows_) {
    const size_t i = static_cast<size_t>(row.robot);
    // A killed robot's own error says nothing about the formation any more.
    if (std::isnan(row.error) || row.t < steady || in_transient(row.t) ||
        (killed_at_[i] >= 0 && row.t >= killed_at_[i])) {
      continue;
    }
    sums[i].sum += row.error * row.error;
    sums[i].max = std::max(sums[i].max, row.error);
    ++sums[i].n;
  }
  json per_robot = json::object();
  double all_sum = 0;
  double all_max = 0;
  size_t all_n = 0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    const auto [sum, max, n] = sums[i];
    if (n == 0) continue;
    per_robot[spec_.robots[i].def.name] =
        json{{"rms", round6(std::sqrt(sum / double(n)))}, {"max", round6(max)}, {"samples", n}};
    all_sum += sum;
    all_max = std::max(all_max, max);
    all_n += n;
  }
  json error = json::object();
  error["steady_after"] = spec_.expect.steady_after;
  error["settle_after_switch"] = settle;
  error["rms"] = all_n ? json(round6(std::sqrt(all_sum / double(all_n)))) : json(nullptr);
  error["max"] = all_n ? json(round6(all_max)) : json(nullptr);
  error["per_robot"] = per_robot;
  s["formation_error"] = error;

  json sw = json::array();
  for (const auto& e : events_) {
    if (e.json.value("kind", "") == "formation") sw.push_back(e.json);
  }
  s["formation_switches"] = sw;
  int faults = 0;
  int bumps = 0;
  for (const auto& e : events_) {
    faults += e.json.value("kind", "") == "fault";
    bumps += e.json.value("kind", "") == "bumper_pressed";
  }
  s["faults"] = faults;
  s["bumper_presses"] = bumps;
  s["waves"] = runtime_->waves();
  s["wall_seconds"] = wall_seconds_;
  s["real_time_factor"] = wall_seconds_ > 0 ? seconds(world_->now()) / wall_seconds_ : 0.0;
  // The exact bits of every trajectory row: equal hashes mean bit-identical runs.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  };
  for (const auto& row : rows_) {
    mix(&row.t, sizeof row.t);
    mix(&row.pose, sizeof row.pose);
    mix(&row.powers, sizeof row.powers);
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  s["trajectory_hash"] = hex;
  s["world_hash"] = [&] {
    char w[32];
    std::snprintf(w, sizeof w, "%016llx", static_cast<unsigned long long>(world_->state_hash()));
    return std::string(w);
  }();
  return s;
}

std::string ScenarioRunner::trajectory_csv() const {
  std::string out = "t,robot,x,z,heading,left,right,formation,target_x,target_z,error\n";
  for (const auto& row : rows_) {
    out += csv_number(seconds(row.t)) + "," +
           spec_.robots[static_cast<size_t>(row.robot)].def.name + "," + csv_number(row.pose.x) +
           "," + csv_number(row.pose.z) + "," + csv_number(row.pose.heading) + "," +
           csv_number(row.powers.left) + "," + csv_number(row.powers.right) + "," + row.formation +
           "," + csv_number(row.target_x) + "," + csv_number(row.target_z) + "," +
           csv_number(row.error) + "\n";
  }
  return out;
}

std::string ScenarioRunner::trajectory_svg(double every) const {
  // World X-Z seen from above with +Z up the page and +X to the left, as a robot facing
  // +Z sees it (headings turn from +Z towards +X, counter-clockwise on the page).
  double min_x = INFINITY, max_x = -INFINITY, min_z = INFINITY, max_z = -INFINITY;
  auto grow = [&](double x, double z, double r) {
    min_x = std::min(min_x, x - r);
    max_x = std::max(max_x, x + r);
    min_z = std::min(min_z, z - r);
    max_z = std::max(max_z, z + r);
  };
  for (const auto& row : rows_) grow(row.pose.x, row.pose.z, 0.5);
  for (const auto& o : spec_.obstacles) {
    double r = o.def.shape == ObstacleShape::Box ? 0.5 * std::hypot(o.def.length, o.def.width)
                                                 : o.def.radius;
    grow(o.def.pose.x, o.def.pose.z, r);
  }
  if (!std::isfinite(min_x)) return "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  const double scale = 40;  // px per m
  double width = (max_x - min_x) * scale;
  double height = (max_z - min_z) * scale;
  auto px = [&](double x) { return (max_x - x) * scale; };
  auto pz = [&](double z) { return (max_z - z) * scale; };
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) +
                    "\" height=\"" + num(height + 24) + "\" viewBox=\"0 0 " + num(width) + " " +
                    num(height + 24) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"#f7f7f2\"/>\n";
  svg += "<text x=\"6\" y=\"" + num(height + 16) + "\">" + spec_.name + ": paths, robots every " +
         num(every) + " s, 1 m = " + num(scale) + " px</text>\n";
  for (const auto& o : spec_.obstacles) {
    const auto& d = o.def;
    if (d.shape == ObstacleShape::Cylinder) {
      svg += "<circle cx=\"" + num(px(d.pose.x)) + "\" cy=\"" + num(pz(d.pose.z)) + "\" r=\"" +
             num(d.radius * scale) + "\" fill=\"#888\"/>\n";
    } else {
      // A box's length runs along its heading: rotate the rectangle by the heading.
      double deg = d.pose.heading * 180 / M_PI;
      svg += "<rect x=\"" + num(px(d.pose.x) - d.width * scale / 2) + "\" y=\"" +
             num(pz(d.pose.z) - d.length * scale / 2) + "\" width=\"" + num(d.width * scale) +
             "\" height=\"" + num(d.length * scale) + "\" fill=\"#888\" transform=\"rotate(" +
             num(-deg) + " " + num(px(d.pose.x)) + " " + num(pz(d.pose.z)) + ")\"/>\n";
    }
  }
  for (size_t i = 0; i < robots_.size(); ++i) {
    const std::string& colour = spec_.robots[i].def.colour;
    std::string points;
    Time next = 0;
    std::string bodies;
    for (const auto& row : rows_) {
      if (row.robot != static_cast<int>(i)) continue;
      points += num(px(row.pose.x)) + "," + num(pz(row.pose.z)) + " ";
      if (row.t >= next) {
        double deg = row.pose.heading * 180 / M_PI;
        bodies += "<rect x=\"" + num(px(row.pose.x) - 0.19 * scale) + "\" y=\"" +
                  num(pz(row.pose.z) - 0.23 * scale) + "\" width=\"" + num(0.38 * scale) +
                  "\" height=\"" + num(0.455 * scale) + "\" fill=\"" + colour +
                  "\" fill-opacity=\"0.5\" stroke=\"" + colour + "\" transform=\"rotate(" +
                  num(-deg) + " " + num(px(row.pose.x)) + " " + num(pz(row.pose.z)) + ")\"/>\n";
        next += from_seconds(every);
      }
    }
    svg += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + colour +
           "\" stroke-width=\"1.5\"/>\n" + bodies;
    svg += "<text x=\"6\" y=\"" + num(16 + 14 * static_cast<double>(i)) + "\" fill=\"" + colour +
           "\">" + spec_.robots[i].def.name + "</text>\n";
  }
  return svg + "</svg>\n";
}

std::string ScenarioRunner::events_jsonl() const {
  std::string out;
  for (const auto& e : events_) out += e.json.dump() + "\n";
  return out;
}

std::string ScenarioRunner::write_outputs(const std::string& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create " + dir + ": " + ec.message();
  std::string error;
  std::filesystem::path d(dir);
  if (!write_atomically(d / "trajectory.csv", trajectory_csv(), error)) return error;
  if (!write_atomically(d / "events.jsonl", events_jsonl(), error)) return error;
  if (!write_atomically(d / "summary.json", summary().dump(2) + "\n", error)) return error;
  if (!write_atomically(d / "trajectory.svg", trajectory_svg(), error)) return error;
  return {};
}

}  // namespace formica::sim
