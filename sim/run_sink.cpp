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
      {"world", {"event", "target"}},
      {"formation", {"robot", "formation", "from"}},
      {"diagram", {"robot", "message"}},
      {"fault", {"robot", "block", "code", "message"}},
      {"bumper_pressed", {"robot", "segment"}},
      {"bumper_released", {"robot", "segment"}},
      {"collision", {"robot", "with", "x", "z"}},
      {"collision_end", {"robot", "with", "x", "z"}},
      {"drive_fault", {"robot", "fault"}},
      {"robot_killed", {"robot"}},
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
void FanOutSink::summary(const RunSummary& sum) {
  for (RunSink* s : sinks_) s->summary(sum);
}
void FanOutSink::end() {
  for (RunSink* s : sinks_) s->end();
}

}  // namespace formica::sim
