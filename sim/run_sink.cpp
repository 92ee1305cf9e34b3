#include "sim/run_sink.h"

#include <cstdio>

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

// Rounded for files people read; the trajectory hash uses the exact bits.
double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

json rounded_or_null(double v) {
  return std::isfinite(v) ? json(round6(v)) : json(nullptr);
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

}  // namespace

json RunSummary::to_json() const {
  json s = json::object();
  s["scenario"] = scenario;
  s["seed"] = seed;
  s["duration"] = duration;
  s["stopped_early"] = stopped_early;
  s["physics_step"] = physics_step;
  s["robots"] = robots;
  s["collisions"] = collisions;
  json clearance = json::object();
  clearance["robot_robot"] = rounded_or_null(min_robot_clearance);
  clearance["robot_obstacle"] = rounded_or_null(min_obstacle_clearance);
  clearance["overall"] = rounded_or_null(std::min(min_robot_clearance, min_obstacle_clearance));
  s["min_clearance"] = clearance;

  json per = json::object();
  for (const auto& r : per_robot) {
    per[r.robot] = json{{"rms", round6(r.rms)}, {"max", round6(r.max)}, {"samples", r.samples}};
  }
  json error = json::object();
  error["steady_after"] = steady_after;
  error["settle_after_switch"] = settle_after_switch;
  error["rms"] = error_rms ? json(round6(*error_rms)) : json(nullptr);
  error["max"] = error_max ? json(round6(*error_max)) : json(nullptr);
  error["per_robot"] = per;
  s["formation_error"] = error;

  json switches = json::array();
  for (const auto& e : formation_switches) switches.push_back(e.json);
  s["formation_switches"] = switches;
  s["faults"] = faults;
  s["bumper_presses"] = bumper_presses;
  s["waves"] = waves;
  s["wall_seconds"] = wall_seconds;
  s["real_time_factor"] = real_time_factor;
  s["trajectory_hash"] = trajectory_hash;
  s["world_hash"] = world_hash;
  return s;
}

const std::vector<RunEventKind>& run_event_kinds() {
  static const std::vector<RunEventKind> kinds = {
      {"world", {"event", "target", "with", "segment", "wheel", "factor"}},
      {"formation", {"robot", "formation", "from"}},
      {"diagram", {"robot", "message"}},
      {"fault", {"robot", "block", "code", "message"}},
      {"bumper_pressed", {"robot", "segment"}},
      {"bumper_released", {"robot", "segment"}},
      {"collision", {"robot", "with", "x", "z"}},
      {"collision_end", {"robot", "with", "x", "z"}},
      {"drive_fault", {"robot", "fault"}},
      {"robot_killed", {"robot"}},
      {"edit", {"robot", "edit"}},
      {"dialog", {"robot", "dialog", "message"}},
      {"speech", {"robot", "message"}},
  };
  return kinds;
}

const RunEventKind* find_run_event_kind(std::string_view kind) {
  for (const auto& k : run_event_kinds()) {
    if (kind == k.kind) return &k;
  }
  return nullptr;
}

std::string trajectory_csv_header() {
  return "t,robot,x,z,heading,left,right,formation,target_x,target_z,error\n";
}

std::string trajectory_csv_line(const RunHeader& header, const TrajectoryRow& row) {
  std::string line = csv_number(to_seconds(row.t));
  line += ',';
  line += header.robots[static_cast<size_t>(row.robot)].name;
  for (double v : {row.pose.x, row.pose.z, row.pose.heading, row.powers.left, row.powers.right}) {
    line += ',';
    line += csv_number(v);
  }
  line += ',';
  line += row.formation;
  for (double v : {row.target_x, row.target_z, row.formation_error}) {
    line += ',';
    line += csv_number(v);
  }
  line += '\n';
  return line;
}

std::string events_jsonl_line(const RunEvent& event) {
  return event.json.dump() + "\n";
}

const char* formica_version() {
  return FORMICA_VERSION;
}

std::string obstacles_csv_header() {
  return "t,obstacle,x,z,heading\n";
}

std::string obstacles_csv_line(const RunHeader& header, const ObstacleRow& row) {
  std::string line = csv_number(to_seconds(row.t));
  line += ',';
  line += header.obstacles[static_cast<size_t>(row.obstacle)].name;
  for (double v : {row.pose.x, row.pose.z, row.pose.heading}) {
    line += ',';
    line += csv_number(v);
  }
  line += '\n';
  return line;
}

std::string inputs_jsonl_line(const RunInput& input) {
  return input.json.dump() + "\n";
}

RunInput operator_input_line(Time t, const std::string& robot,
                             const std::map<std::string, double>& axes,
                             const std::map<std::string, bool>& buttons) {
  RunInput in;
  in.t = t;
  in.json = json::object();
  in.json["t"] = to_seconds(t);
  in.json["t_ns"] = t;
  in.json["kind"] = "operator";
  in.json["robot"] = robot;
  in.json["axes"] = json::object();
  for (const auto& [k, v] : axes) in.json["axes"][k] = v;
  in.json["buttons"] = json::object();
  for (const auto& [k, v] : buttons) in.json["buttons"][k] = v;
  return in;
}

std::string laser_jsonl_line(const RunHeader& header, const RobotScan& scan) {
  const LaserScan& s = *scan.scan;
  const size_t n = s.ranges.size();
  json line = json::object();
  line["t"] = round6(to_seconds(scan.t));
  line["robot"] = header.robots[static_cast<size_t>(scan.robot)].name;
  line["angle_min"] = round6(s.first_angle);
  line["angle_max"] = round6(s.first_angle + s.angle_step * double(n == 0 ? 0 : n - 1));
  line["max_range"] = s.max_range;
  json ranges = json::array();
  for (double r : s.ranges) ranges.push_back(static_cast<int64_t>(std::llround(r * 1000.0)));
  line["ranges"] = std::move(ranges);
  return line.dump() + "\n";
}

namespace {

json pose_json(const Pose& p) {
  return json{{"x", p.x}, {"z", p.z}, {"heading", p.heading}};
}

json obstacle_json(const ObstacleDef& o) {
  json j = json::object();
  j["name"] = o.name;
  const bool box = o.shape == ObstacleShape::Box;
  j["shape"] = box ? "box" : "cylinder";
  if (box) {
    j["length"] = o.length;
    j["width"] = o.width;
  } else {
    j["radius"] = o.radius;
  }
  j["height"] = o.height;
  j["elevation"] = o.elevation;
  j["pose"] = pose_json(o.pose);
  j["movable"] = o.movable;
  if (o.movable) j["mass"] = o.mass;
  j["friction"] = o.friction;
  return j;
}

json overrides_json(const RunOverrides& o) {
  json j = json::object();
  j["params"] = o.params;
  j["seed"] = o.seed ? json(*o.seed) : json(nullptr);
  j["duration"] = o.duration ? json(*o.duration) : json(nullptr);
  return j;
}

}  // namespace

json run_json(const RunHeader& h) {
  json j = json::object();
  j["format"] = kRunFormat;
  j["formica"] = formica_version();
  j["scenario"] = h.scenario;
  j["file"] = h.file;
  j["file_absolute"] = h.file_absolute;
  j["seed"] = h.seed;
  j["duration"] = to_seconds(h.duration);
  j["duration_ns"] = h.duration;
  j["control_period"] = to_seconds(h.control_period);
  j["physics_step"] = h.physics_step;
  j["physics_step_ns"] = h.physics_step_ns;
  j["overrides"] = overrides_json(h.overrides);
  j["operator"] = h.operator_robot.empty()
                      ? json(nullptr)
                      : json{{"robot", h.operator_robot}, {"live", h.operator_live}};
  json robots = json::array();
  for (const auto& r : h.robots) {
    robots.push_back(json{{"name", r.name},
                          {"colour", r.colour},
                          {"diagram", r.diagram},
                          {"start", pose_json(r.start)},
                          {"params", r.params}});
  }
  j["robots"] = std::move(robots);
  json obstacles = json::array();
  for (const auto& o : h.obstacles) obstacles.push_back(obstacle_json(o));
  j["obstacles"] = std::move(obstacles);
  return j;
}

std::string MemorySink::obstacles_csv() const {
  std::string out = obstacles_csv_header();
  for (const auto& r : obstacle_rows) out += obstacles_csv_line(header, r);
  return out;
}

std::string MemorySink::inputs_jsonl() const {
  std::string out;
  for (const auto& i : inputs) out += inputs_jsonl_line(i);
  return out;
}

std::string MemorySink::trajectory_csv() const {
  std::string out = trajectory_csv_header();
  for (const auto& r : rows) out += trajectory_csv_line(header, r);
  return out;
}

std::string MemorySink::events_jsonl() const {
  std::string out;
  for (const auto& e : events) out += events_jsonl_line(e);
  return out;
}

void FanOutSink::begin(const RunHeader& h) {
  for (RunSink* s : sinks_) s->begin(h);
}
void FanOutSink::row(const TrajectoryRow& r) {
  for (RunSink* s : sinks_) s->row(r);
}
void FanOutSink::event(const RunEvent& e) {
  for (RunSink* s : sinks_) s->event(e);
}
void FanOutSink::obstacle(const ObstacleRow& r) {
  for (RunSink* s : sinks_) s->obstacle(r);
}
void FanOutSink::input(const RunInput& i) {
  for (RunSink* s : sinks_) s->input(i);
}
bool FanOutSink::wants_scans() const {
  for (const RunSink* s : sinks_) {
    if (s->wants_scans()) return true;
  }
  return false;
}
void FanOutSink::scan(const RobotScan& scan) {
  for (RunSink* s : sinks_) {
    if (s->wants_scans()) s->scan(scan);
  }
}
void FanOutSink::summary(const RunSummary& sum) {
  for (RunSink* s : sinks_) s->summary(sum);
}
void FanOutSink::end() {
  for (RunSink* s : sinks_) s->end();
}

}  // namespace formica::sim
