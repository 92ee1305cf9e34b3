#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/json/json_source.h"
#include "engine/load/loader.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

struct Reader {
  const JsonDocument& doc;
  Diagnostics& diags;

  SourceLoc at(const std::string& p) const { return doc.loc(p); }

  void keys(const json& obj, const std::string& p, const std::vector<std::string>& allowed,
            const char* what) {
    if (!obj.is_object()) return;
    for (const auto& [k, v] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      diags.add("E009", doc.key_loc(p + "/" + json_pointer_escape(k)),
                "unknown key '" + k + "' in " + what, did_you_mean(k, allowed));
    }
  }
  bool object(const json& j, const std::string& p, const char* what) {
    if (j.is_object()) return true;
    diags.add("E008", at(p), std::string(what) + " must be an object");
    return false;
  }
  bool array(const json& j, const std::string& p, const char* what) {
    if (j.is_array()) return true;
    diags.add("E008", at(p), std::string(what) + " must be a list");
    return false;
  }
  // A number field; `positive` and `non_negative` give E104 when violated.
  std::optional<double> number(const json& obj, const std::string& p, const char* key,
                               bool positive = false, bool non_negative = false) {
    auto it = obj.find(key);
    if (it == obj.end()) return std::nullopt;
    std::string kp = p + "/" + key;
    if (!it->is_number()) {
      diags.add("E008", at(kp), std::string("'") + key + "' must be a number");
      return std::nullopt;
    }
    double v = it->get<double>();
    if ((positive && !(v > 0)) || (non_negative && !(v >= 0)) || !std::isfinite(v)) {
      diags.add("E104", at(kp),
                std::string("'") + key + "' is " + Value(v).str() + "; it must be " +
                    (positive ? "positive" : "zero or more"));
      return std::nullopt;
    }
    return v;
  }
  std::string string(const json& obj, const std::string& p, const char* key) {
    auto it = obj.find(key);
    if (it == obj.end()) return {};
    if (!it->is_string()) {
      diags.add("E008", at(p + "/" + key), std::string("'") + key + "' must be a string");
      return {};
    }
    return it->get<std::string>();
  }
  std::optional<bool> boolean(const json& obj, const std::string& p, const char* key) {
    auto it = obj.find(key);
    if (it == obj.end()) return std::nullopt;
    if (!it->is_boolean()) {
      diags.add("E008", at(p + "/" + key), std::string("'") + key + "' must be true or false");
      return std::nullopt;
    }
    return it->get<bool>();
  }
  // {"x": .., "z": .., "heading": rad} or {"heading_deg": deg}.
  Pose pose(const json& obj, const std::string& p) {
    Pose out;
    if (!object(obj, p, "a pose")) return out;
    keys(obj, p, {"x", "z", "heading", "heading_deg"}, "a pose");
    out.x = number(obj, p, "x").value_or(0);
    out.z = number(obj, p, "z").value_or(0);
    if (auto h = number(obj, p, "heading")) out.heading = *h;
    if (auto h = number(obj, p, "heading_deg")) out.heading = *h * M_PI / 180.0;
    return out;
  }
  Time seconds(const json& obj, const std::string& p, const char* key, Time fallback,
               bool positive) {
    auto v = number(obj, p, key, positive, !positive);
    return v ? from_seconds(*v) : fallback;
  }
};

void read_sensors(Reader& r, const json& s, const std::string& p, RobotDef& def) {
  if (!r.object(s, p, "'sensors'")) return;
  r.keys(s, p, {"gps", "compass", "laser", "bumpers", "drive"}, "'sensors'");
  if (auto it = s.find("gps"); it != s.end() && r.object(*it, p + "/gps", "'gps'")) {
    std::string q = p + "/gps";
    r.keys(*it, q,
           {"fitted", "period", "first", "noise_sigma", "drift_sigma", "drift_tau", "dropout"},
           "'gps'");
    def.gps.fitted = r.boolean(*it, q, "fitted").value_or(def.gps.fitted);
    def.gps.period = r.seconds(*it, q, "period", def.gps.period, true);
    def.gps.first = r.seconds(*it, q, "first", def.gps.first, false);
    def.gps.noise_sigma =
        r.number(*it, q, "noise_sigma", false, true).value_or(def.gps.noise_sigma);
    def.gps.drift_sigma =
        r.number(*it, q, "drift_sigma", false, true).value_or(def.gps.drift_sigma);
    def.gps.drift_tau = r.number(*it, q, "drift_tau", true).value_or(def.gps.drift_tau);
    def.gps.start_in_dropout = r.boolean(*it, q, "dropout").value_or(false);
  }
  if (auto it = s.find("compass"); it != s.end() && r.object(*it, p + "/compass", "'compass'")) {
    std::string q = p + "/compass";
    r.keys(*it, q, {"fitted", "period", "first", "noise_sigma"}, "'compass'");
    def.compass.fitted = r.boolean(*it, q, "fitted").value_or(def.compass.fitted);
    def.compass.period = r.seconds(*it, q, "period", def.compass.period, true);
    def.compass.first = r.seconds(*it, q, "first", def.compass.first, false);
    def.compass.noise_sigma =
        r.number(*it, q, "noise_sigma", false, true).value_or(def.compass.noise_sigma);
  }
  if (auto it = s.find("laser"); it != s.end() && r.object(*it, p + "/laser", "'laser'")) {
    std::string q = p + "/laser";
    r.keys(*it, q, {"fitted", "period", "first", "noise_sigma", "max_range", "rays"}, "'laser'");
    def.laser.fitted = r.boolean(*it, q, "fitted").value_or(def.laser.fitted);
    def.laser.period = r.seconds(*it, q, "period", def.laser.period, true);
    def.laser.first = r.seconds(*it, q, "first", def.laser.first, false);
    def.laser.noise_sigma =
        r.number(*it, q, "noise_sigma", false, true).value_or(def.laser.noise_sigma);
    def.laser.max_range = r.number(*it, q, "max_range", true).value_or(def.laser.max_range);
    if (auto rays = r.number(*it, q, "rays", true)) def.laser.rays = static_cast<int>(*rays);
  }
  if (auto it = s.find("bumpers"); it != s.end() && r.object(*it, p + "/bumpers", "'bumpers'")) {
    r.keys(*it, p + "/bumpers", {"fitted"}, "'bumpers'");
    def.bumpers.fitted = r.boolean(*it, p + "/bumpers", "fitted").value_or(def.bumpers.fitted);
  }
  if (auto it = s.find("drive"); it != s.end() && r.object(*it, p + "/drive", "'drive'")) {
    std::string q = p + "/drive";
    r.keys(*it, q, {"max_wheel_speed", "max_wheel_accel", "max_wheel_torque"}, "'drive'");
    def.drive.max_wheel_speed =
        r.number(*it, q, "max_wheel_speed", true).value_or(def.drive.max_wheel_speed);
    def.drive.max_wheel_accel =
        r.number(*it, q, "max_wheel_accel", true).value_or(def.drive.max_wheel_accel);
    def.drive.max_wheel_torque =
        r.number(*it, q, "max_wheel_torque", true).value_or(def.drive.max_wheel_torque);
  }
}

struct EventName {
  const char* name;
  EventKind kind;
  bool robot;  // targets a robot (else an obstacle)
};
constexpr EventName kEvents[] = {
    {"remove_obstacle", EventKind::RemoveObstacle, false},
    {"move_obstacle", EventKind::MoveObstacle, false},
    {"kill_robot", EventKind::KillRobot, true},
    {"gps_dropout_start", EventKind::GpsDropoutStart, true},
    {"gps_dropout_end", EventKind::GpsDropoutEnd, true},
    {"laser_fail", EventKind::LaserFail, true},
    {"laser_restore", EventKind::LaserRestore, true},
};

// Conservative overlap of two footprints: the distance between them is below zero.
bool overlaps(const Footprint& a, const Footprint& b) {
  return distance(a, b) <= 0.0;
}

}  // namespace

const char* to_string(EventKind kind) {
  for (const auto& e : kEvents) {
    if (e.kind == kind) return e.name;
  }
  return "?";
}

std::optional<ScenarioSpec> load_scenario_file(const std::string& path, Diagnostics& diags) {
  auto doc = read_json_file(path, diags);
  if (!doc) return std::nullopt;
  const json& root = doc->root;
  Reader r{*doc, diags};
  if (!r.object(root, "", "a scenario")) return std::nullopt;
  ScenarioSpec spec;
  spec.file = path;
  r.keys(root, "",
         {"format", "name", "doc", "duration", "seed", "control_period", "world", "robots",
          "operator", "events", "expect"},
         "a scenario");
  if (root.value("format", json()) != kScenarioFormat) {
    diags.add("E003", doc->loc(root.contains("format") ? "/format" : ""),
              root.contains("format") ? "unsupported format " + root["format"].dump()
                                      : "the scenario has no \"format\"",
              std::string("start the file with \"format\": \"") + kScenarioFormat + "\"");
  }
  spec.name = r.string(root, "", "name");
  spec.doc = r.string(root, "", "doc");
  spec.duration = r.seconds(root, "", "duration", spec.duration, true);
  spec.control_period = r.seconds(root, "", "control_period", spec.control_period, true);
  if (auto seed = root.find("seed"); seed != root.end()) {
    if (seed->is_number_unsigned() || (seed->is_number_integer() && seed->get<int64_t>() >= 0)) {
      spec.world.seed = seed->get<uint64_t>();
    } else {
      diags.add("E104", doc->loc("/seed"), "'seed' must be a whole number, zero or more");
    }
  }
  std::filesystem::path dir = std::filesystem::path(path).parent_path();

  std::map<std::string, size_t> obstacle_names;
  if (auto w = root.find("world"); w != root.end() && r.object(*w, "/world", "'world'")) {
    r.keys(*w, "/world", {"step", "ground_friction", "obstacles", "doc"}, "'world'");
    if (auto step = r.number(*w, "/world", "step", true)) spec.world.step = *step;
    if (auto f = r.number(*w, "/world", "ground_friction", false, true))
      spec.world.ground_friction = *f;
    if (auto obs = w->find("obstacles");
        obs != w->end() && r.array(*obs, "/world/obstacles", "'obstacles'")) {
      for (size_t i = 0; i < obs->size(); ++i) {
        const json& o = (*obs)[i];
        std::string p = "/world/obstacles/" + std::to_string(i);
        if (!r.object(o, p, "an obstacle")) continue;
        r.keys(o, p,
               {"name", "shape", "length", "width", "height", "radius", "pose", "movable", "mass",
                "friction", "doc"},
               "an obstacle");
        ObstacleSpec os;
        os.loc = doc->loc(p);
        os.def.name = r.string(o, p, "name");
        if (os.def.name.empty()) os.def.name = "obstacle" + std::to_string(i + 1);
        std::string shape = o.value("shape", "box");
        if (shape == "box") {
          os.def.shape = ObstacleShape::Box;
        } else if (shape == "cylinder") {
          os.def.shape = ObstacleShape::Cylinder;
        } else {
          diags.add("E108", doc->loc(p + "/shape"), "unknown obstacle shape '" + shape + "'",
                    did_you_mean(shape, {"box", "cylinder"}, "one of"));
          continue;
        }
        bool ok = true;
        for (const char* key : {"length", "width", "height", "radius", "mass"}) {
          if (o.contains(key) && (!o[key].is_number() || !(o[key].get<double>() > 0))) {
            diags.add("E108", doc->loc(p + "/" + key),
                      "obstacle '" + os.def.name + "': '" + key + "' must be a positive number");
            ok = false;
          }
        }
        if (!ok) continue;
        os.def.length = o.value("length", os.def.length);
        os.def.width = o.value("width", os.def.width);
        os.def.height = o.value("height", os.def.height);
        os.def.radius = o.value("radius", os.def.radius);
        os.def.mass = o.value("mass", os.def.mass);
        os.def.friction = r.number(o, p, "friction", false, true).value_or(os.def.friction);
        os.def.movable = r.boolean(o, p, "movable").value_or(false);
        if (o.contains("pose")) os.def.pose = r.pose(o["pose"], p + "/pose");
        std::string problem = validate(os.def);
        if (!problem.empty()) {
          diags.add("E108", os.loc, "obstacle '" + os.def.name + "': " + problem);
          continue;
        }
        if (!obstacle_names.emplace(os.def.name, spec.obstacles.size()).second) {
          diags.add("E107", doc->loc(p + "/name"), "two obstacles are named '" + os.def.name + "'");
          continue;
        }
        spec.obstacles.push_back(std::move(os));
      }
    }
  }

  std::map<std::string, size_t> robot_names;
  if (auto robots = root.find("robots");
      robots != root.end() && r.array(*robots, "/robots", "'robots'")) {
    for (size_t i = 0; i < robots->size(); ++i) {
      const json& j = (*robots)[i];
      std::string p = "/robots/" + std::to_string(i);
      if (!r.object(j, p, "a robot")) continue;
      r.keys(j, p,
             {"name", "model", "start", "colour", "color", "diagram", "params", "sensors", "doc"},
             "a robot");
      RobotSpec rs;
      rs.loc = doc->loc(p);
      rs.def.name = r.string(j, p, "name");
      if (rs.def.name.empty() || !is_valid_id(rs.def.name)) {
        diags.add("E013", doc->loc(j.contains("name") ? p + "/name" : p),
                  "robot " + std::to_string(i + 1) + " needs a name made of letters, digits and _");
        continue;
      }
      rs.model = j.value("model", "pioneer3dx");
      if (rs.model != "pioneer3dx") {
        diags.add("E100", doc->loc(p + "/model"), "unknown robot model '" + rs.model + "'",
                  did_you_mean(rs.model, {"pioneer3dx"}, "one of"), rs.def.name);
        continue;
      }
      if (j.contains("start")) rs.def.start = r.pose(j["start"], p + "/start");
      rs.def.colour = j.value("colour", j.value("color", rs.def.colour));
      if (j.contains("sensors")) read_sensors(r, j["sensors"], p + "/sensors", rs.def);
      rs.diagram_loc = doc->loc(p + "/diagram");
      std::string diagram = r.string(j, p, "diagram");
      if (!diagram.empty()) {
        auto full = (dir / diagram).lexically_normal();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(full, ec)) {
          diags.add("E103", rs.diagram_loc,
                    "robot '" + rs.def.name + "': diagram '" + diagram + "' does not exist",
                    "paths are relative to the scenario file (" + full.string() + ")", rs.def.name);
        }
        rs.diagram = full.string();
      }
      if (auto params = j.find("params");
          params != j.end() && r.object(*params, p + "/params", "'params'")) {
        rs.params_loc = doc->loc(p + "/params");
        for (const auto& [k, v] : params->items()) {
          if (auto value = value_from_json(v)) rs.params[k] = *value;
        }
      }
      std::string problem = validate(rs.def);
      if (!problem.empty()) {
        diags.add("E104", rs.loc, "robot '" + rs.def.name + "': " + problem, {}, rs.def.name);
        continue;
      }
      if (!robot_names.emplace(rs.def.name, spec.robots.size()).second) {
        diags.add("E107", doc->loc(p + "/name"), "two robots are named '" + rs.def.name + "'");
        continue;
      }
      spec.robots.push_back(std::move(rs));
    }
  }
  if (spec.robots.empty() && !diags.has_errors()) {
    diags.add("E008", doc->loc(""), "a scenario needs at least one robot in \"robots\"");
  }

  // Placement: build the world once to compare real footprints.
  if (!diags.has_errors()) {
    World world(spec.world);
    std::vector<ObstacleId> ids;
    for (const auto& o : spec.obstacles) ids.push_back(world.add_obstacle(o.def));
    for (const auto& rs : spec.robots) world.add_robot(rs.def);
    for (size_t a = 0; a < spec.robots.size(); ++a) {
      Footprint fa = world.robot(static_cast<int>(a)).footprint();
      for (size_t b = a + 1; b < spec.robots.size(); ++b) {
        if (overlaps(fa, world.robot(static_cast<int>(b)).footprint())) {
          diags.add("E102", spec.robots[b].loc,
                    "robots '" + spec.robots[a].def.name + "' and '" + spec.robots[b].def.name +
                        "' overlap at the start",
                    "a Pioneer 3-DX is 0.455 m long and 0.381 m wide", spec.robots[b].def.name);
        }
      }
      for (size_t o = 0; o < spec.obstacles.size(); ++o) {
        const Obstacle* ob = world.obstacle(ids[o]);
        if (ob && overlaps(fa, ob->footprint())) {
          diags.add("E101", spec.robots[a].loc,
                    "robot '" + spec.robots[a].def.name + "' starts inside obstacle '" +
                        spec.obstacles[o].def.name + "'",
                    "move the robot's start or the obstacle", spec.robots[a].def.name);
        }
      }
    }
  }

  if (auto op = root.find("operator");
      op != root.end() && r.object(*op, "/operator", "'operator'")) {
    r.keys(*op, "/operator", {"robot", "timeline", "doc"}, "'operator'");
    spec.operator_robot = r.string(*op, "/operator", "robot");
    if (!spec.operator_robot.empty() && !robot_names.count(spec.operator_robot)) {
      std::vector<std::string> names;
      for (const auto& [n, i] : robot_names) names.push_back(n);
      diags.add(
          "E106", doc->loc("/operator/robot"),
          "the operator drives '" + spec.operator_robot + "', which is not a robot of the scenario",
          did_you_mean(spec.operator_robot, names, "one of"));
    }
    if (auto tl = op->find("timeline");
        tl != op->end() && r.array(*tl, "/operator/timeline", "'timeline'")) {
      for (size_t i = 0; i < tl->size(); ++i) {
        const json& e = (*tl)[i];
        std::string p = "/operator/timeline/" + std::to_string(i);
        if (!r.object(e, p, "a timeline step")) continue;
        r.keys(e, p, {"at", "axes", "buttons", "doc"}, "a timeline step");
        OperatorStep step;
        step.at = r.seconds(e, p, "at", 0, false);
        if (auto axes = e.find("axes"); axes != e.end() && r.object(*axes, p + "/axes", "'axes'")) {
          for (const auto& [k, v] : axes->items()) {
            if (!v.is_number() || std::fabs(v.get<double>()) > 1.0) {
              diags.add("E104", doc->loc(p + "/axes/" + json_pointer_escape(k)),
                        "axis '" + k + "' must be a number in [-1, 1]");
              continue;
            }
            step.axes[k] = v.get<double>();
          }
        }
        if (auto buttons = e.find("buttons");
            buttons != e.end() && r.object(*buttons, p + "/buttons", "'buttons'")) {
          for (const auto& [k, v] : buttons->items()) {
            if (!v.is_boolean()) {
              diags.add("E008", doc->loc(p + "/buttons/" + json_pointer_escape(k)),
                        "button '" + k + "' must be true or false");
              continue;
            }
            step.buttons[k] = v.get<bool>();
          }
        }
        spec.operator_timeline.push_back(std::move(step));
      }
      std::stable_sort(spec.operator_timeline.begin(), spec.operator_timeline.end(),
                       [](const OperatorStep& a, const OperatorStep& b) { return a.at < b.at; });
    }
  }

  if (auto events = root.find("events");
      events != root.end() && r.array(*events, "/events", "'events'")) {
    std::vector<std::string> kinds;
    for (const auto& e : kEvents) kinds.emplace_back(e.name);
    for (size_t i = 0; i < events->size(); ++i) {
      const json& e = (*events)[i];
      std::string p = "/events/" + std::to_string(i);
      if (!r.object(e, p, "an event")) continue;
      r.keys(e, p, {"at", "do", "robot", "obstacle", "pose", "doc"}, "an event");
      ScenarioEvent ev;
      ev.loc = doc->loc(p);
      ev.at = r.seconds(e, p, "at", 0, false);
      std::string what = r.string(e, p, "do");
      const EventName* found = nullptr;
      for (const auto& k : kEvents) {
        if (what == k.name) found = &k;
      }
      if (!found) {
        diags.add("E105", doc->loc(e.contains("do") ? p + "/do" : p),
                  "unknown event '" + what + "'", did_you_mean(what, kinds, "one of"));
        continue;
      }
      ev.kind = found->kind;
      const char* key = found->robot ? "robot" : "obstacle";
      ev.target = r.string(e, p, key);
      const auto& names = found->robot ? robot_names : obstacle_names;
      if (!names.count(ev.target)) {
        std::vector<std::string> list;
        for (const auto& [n, k] : names) list.push_back(n);
        diags.add("E106", doc->loc(e.contains(key) ? p + "/" + key : p),
                  std::string("event '") + what + "' names " + key + " '" + ev.target +
                      "', which the scenario does not have",
                  did_you_mean(ev.target, list, "one of"));
        continue;
      }
      if (ev.kind == EventKind::MoveObstacle) {
        if (!e.contains("pose")) {
          diags.add("E008", ev.loc, "move_obstacle needs a \"pose\"");
          continue;
        }
        ev.pose = r.pose(e["pose"], p + "/pose");
      }
      spec.events.push_back(std::move(ev));
    }
    std::stable_sort(spec.events.begin(), spec.events.end(),
                     [](const ScenarioEvent& a, const ScenarioEvent& b) { return a.at < b.at; });
  }

  if (auto ex = root.find("expect"); ex != root.end() && r.object(*ex, "/expect", "'expect'")) {
    r.keys(*ex, "/expect",
           {"max_collisions", "min_clearance", "max_formation_error", "max_formation_rms",
            "formations_seen", "steady_after", "settle_after_switch", "doc", "filter_improves",
            "switches"},
           "'expect'");
    spec.expect.raw = *ex;
    if (ex->contains("max_collisions") && (*ex)["max_collisions"].is_number_integer()) {
      spec.expect.max_collisions = (*ex)["max_collisions"].get<int>();
    }
    spec.expect.min_clearance = r.number(*ex, "/expect", "min_clearance", false, true);
    spec.expect.max_formation_error = r.number(*ex, "/expect", "max_formation_error", true);
    spec.expect.max_formation_rms = r.number(*ex, "/expect", "max_formation_rms", true);
    spec.expect.steady_after = r.number(*ex, "/expect", "steady_after", false, true).value_or(0);
    if (auto f = ex->find("formations_seen"); f != ex->end() && f->is_array()) {
      for (const auto& name : *f) {
        if (name.is_string()) spec.expect.formations_seen.push_back(name.get<std::string>());
      }
    }
  }
  return spec;
}

}  // namespace formica::sim
