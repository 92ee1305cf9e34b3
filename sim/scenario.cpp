#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/format_version.h"
#include "engine/json/json_reader.h"
#include "engine/json/json_source.h"
#include "engine/load/loader.h"
#include "sim/run_sink.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

// What a number must be beyond finite (E104 otherwise).
enum class Range { Any, Positive, NonNegative, Seconds, PositiveSeconds };

// Times are kept in whole nanoseconds (engine/core/time.h): a time past kMaxFileSeconds is
// refused (E104) rather than overflowing, and a positive time must be a nanosecond or more.
constexpr double kMaxSeconds = kMaxFileSeconds;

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
    {"radio_loss", EventKind::RadioLoss, true},
    {"radio_restore", EventKind::RadioRestore, true},
    {"bumper_stuck", EventKind::BumperStuck, true},
    {"bumper_release", EventKind::BumperRelease, true},
    {"wheel_slip", EventKind::WheelSlip, true},
    {"drive_hang", EventKind::DriveHang, true},
    {"drive_resume", EventKind::DriveResume, true},
};

// Conservative overlap of two footprints: the distance between them is below zero.
bool overlaps(const Footprint& a, const Footprint& b) {
  return distance(a, b) <= 0.0;
}

std::vector<std::string> names_of(const std::map<std::string, size_t>& names) {
  std::vector<std::string> list;
  for (const auto& [n, i] : names) list.push_back(n);
  return list;
}

// Reads a scenario file into spec, section by section, through the reader the diagram
// loader uses (with its short wording: "'x' must be a number").
struct ScenarioReader {
  const JsonDocument& doc;
  Diagnostics& diags;
  ScenarioSpec& spec;
  JsonReader r{doc, diags, JsonReader::Wording::Short};
  std::map<std::string, size_t> obstacle_names;
  std::map<std::string, size_t> robot_names;

  SourceLoc at(const std::string& p) const { return doc.loc(p); }
  bool object(const JsonNode& j, const std::string& p, const char* what) {
    return r.expect(j, JsonKind::Object, p, what);
  }
  bool list(const JsonNode& j, const std::string& p, const char* what) {
    return r.expect(j, JsonKind::List, p, what);
  }
  // The member `key` of obj, when it is an object (or a list) after reporting it if not.
  std::optional<JsonNode> object_member(const JsonNode& obj, const std::string& p, const char* key,
                                        const char* what) {
    auto m = obj.find(key);
    if (!m || !object(*m, p + "/" + key, what)) return std::nullopt;
    return m;
  }
  std::optional<JsonNode> list_member(const JsonNode& obj, const std::string& p, const char* key,
                                      const char* what) {
    auto m = obj.find(key);
    if (!m || !list(*m, p + "/" + key, what)) return std::nullopt;
    return m;
  }

  // A number member; a range that it is not in gives E104.
  std::optional<double> number(const JsonNode& obj, const std::string& p, const char* key,
                               Range range = Range::Any) {
    auto v = r.number(obj, p, key);
    if (!v) return std::nullopt;
    if (const char* must = out_of(range, *v)) {
      diags.add("E104", at(p + "/" + key),
                std::string("'") + key + "' is " + Value(*v).str() + "; it must be " + must);
      return std::nullopt;
    }
    return v;
  }
  // What `v` must be when it is not in `range`, else null.
  static const char* out_of(Range range, double v) {
    if (!std::isfinite(v)) return "a finite number";
    switch (range) {
      case Range::Positive:
        return v > 0 ? nullptr : "positive";
      case Range::NonNegative:
        return v >= 0 ? nullptr : "zero or more";
      case Range::Seconds:
        return v >= 0 && v <= kMaxSeconds ? nullptr : "zero or more, and at most 1e6 s";
      case Range::PositiveSeconds:
        return v <= kMaxSeconds && from_seconds(v) >= 1 ? nullptr
                                                        : "a nanosecond or more, and at most 1e6 s";
      case Range::Any:
        break;
    }
    return nullptr;
  }
  Time seconds(const JsonNode& obj, const std::string& p, const char* key, Time fallback,
               bool positive) {
    auto v = number(obj, p, key, positive ? Range::PositiveSeconds : Range::Seconds);
    return v ? from_seconds(*v) : fallback;
  }
  // {"x": .., "z": .., "heading": rad} or {"heading_deg": deg}.
  Pose pose(const JsonNode& obj, const std::string& p) {
    Pose out;
    if (!object(obj, p, "a pose")) return out;
    r.check_keys(obj, p, scenario_keys::kPose, "a pose");
    out.x = number(obj, p, "x").value_or(0);
    out.z = number(obj, p, "z").value_or(0);
    if (auto h = number(obj, p, "heading")) out.heading = *h;
    if (auto h = number(obj, p, "heading_deg")) out.heading = *h * M_PI / 180.0;
    return out;
  }

  void header(const JsonNode& root) {
    auto format = root.find("format");
    if (format && format->is_string() && format->string() != kScenarioFormat) {
      FormatProblem why = format_problem(format->string(), kScenarioFormat);
      diags.add("E003", at("/format"), why.message, why.hint);
    } else if (!format || !format->is_string()) {
      diags.add("E003", at(format ? "/format" : ""),
                format ? "unsupported format " + format->to_json().dump()
                       : "the scenario has no \"format\"",
                std::string("start the file with \"format\": \"") + kScenarioFormat + "\"");
    }
    spec.name = r.string(root, "", "name");
    spec.doc = r.string(root, "", "doc");
    spec.duration = seconds(root, "", "duration", spec.duration, true);
    spec.control_period = seconds(root, "", "control_period", spec.control_period, true);
    if (auto seed = root.find("seed")) {
      const json value = seed->to_json();
      if (value.is_number_integer() && value.get<int64_t>() >= 0) {
        spec.world.seed = value.get<uint64_t>();
      } else {
        diags.add("E104", at("/seed"), "'seed' must be a whole number, zero or more");
      }
    }
  }

  void gps(const JsonNode& g, const std::string& q, GpsDef& gps) {
    r.check_keys(g, q, scenario_keys::kGps, "'gps'");
    gps.fitted = r.boolean(g, q, "fitted").value_or(gps.fitted);
    gps.period = seconds(g, q, "period", gps.period, true);
    gps.first = seconds(g, q, "first", gps.first, false);
    gps.noise_sigma = number(g, q, "noise_sigma", Range::NonNegative).value_or(gps.noise_sigma);
    gps.drift_sigma = number(g, q, "drift_sigma", Range::NonNegative).value_or(gps.drift_sigma);
    gps.drift_tau = number(g, q, "drift_tau", Range::Positive).value_or(gps.drift_tau);
    gps.start_in_dropout = r.boolean(g, q, "dropout").value_or(false);
  }
  void compass(const JsonNode& c, const std::string& q, CompassDef& compass) {
    r.check_keys(c, q, scenario_keys::kCompass, "'compass'");
    compass.fitted = r.boolean(c, q, "fitted").value_or(compass.fitted);
    compass.period = seconds(c, q, "period", compass.period, true);
    compass.first = seconds(c, q, "first", compass.first, false);
    compass.noise_sigma =
        number(c, q, "noise_sigma", Range::NonNegative).value_or(compass.noise_sigma);
  }
  void laser(const JsonNode& l, const std::string& q, LaserDef& laser) {
    r.check_keys(l, q, scenario_keys::kLaser, "'laser'");
    laser.fitted = r.boolean(l, q, "fitted").value_or(laser.fitted);
    laser.period = seconds(l, q, "period", laser.period, true);
    laser.first = seconds(l, q, "first", laser.first, false);
    laser.noise_sigma = number(l, q, "noise_sigma", Range::NonNegative).value_or(laser.noise_sigma);
    laser.max_range = number(l, q, "max_range", Range::Positive).value_or(laser.max_range);
    if (auto rays = number(l, q, "rays", Range::Positive)) laser.rays = static_cast<int>(*rays);
  }
  void drive(const JsonNode& d, const std::string& q, DriveDef& drive) {
    r.check_keys(d, q, scenario_keys::kDrive, "'drive'");
    drive.max_wheel_speed =
        number(d, q, "max_wheel_speed", Range::Positive).value_or(drive.max_wheel_speed);
    drive.max_wheel_accel =
        number(d, q, "max_wheel_accel", Range::Positive).value_or(drive.max_wheel_accel);
    drive.max_wheel_torque =
        number(d, q, "max_wheel_torque", Range::Positive).value_or(drive.max_wheel_torque);
  }
  void sensors(const JsonNode& s, const std::string& p, RobotDef& def) {
    if (!object(s, p, "'sensors'")) return;
    r.check_keys(s, p, scenario_keys::kSensors, "'sensors'");
    if (auto g = object_member(s, p, "gps", "'gps'")) gps(*g, p + "/gps", def.gps);
    if (auto c = object_member(s, p, "compass", "'compass'")) {
      compass(*c, p + "/compass", def.compass);
    }
    if (auto l = object_member(s, p, "laser", "'laser'")) laser(*l, p + "/laser", def.laser);
    if (auto b = object_member(s, p, "bumpers", "'bumpers'")) {
      r.check_keys(*b, p + "/bumpers", scenario_keys::kBumpers, "'bumpers'");
      def.bumpers.fitted = r.boolean(*b, p + "/bumpers", "fitted").value_or(def.bumpers.fitted);
    }
    if (auto d = object_member(s, p, "drive", "'drive'")) drive(*d, p + "/drive", def.drive);
  }

  // Obstacle i, or nullopt when it is not kept (reported).
  std::optional<ObstacleSpec> obstacle(const JsonNode& o, size_t i) {
    std::string p = "/world/obstacles/" + std::to_string(i);
    if (!object(o, p, "an obstacle")) return std::nullopt;
    r.check_keys(o, p, scenario_keys::kObstacle, "an obstacle");
    ObstacleSpec os;
    os.loc = at(p);
    os.def.name = r.string(o, p, "name");
    if (os.def.name.empty()) os.def.name = "obstacle" + std::to_string(i + 1);
    std::string shape = r.string(o, p, "shape", "box");
    if (shape == "box") {
      os.def.shape = ObstacleShape::Box;
    } else if (shape == "cylinder") {
      os.def.shape = ObstacleShape::Cylinder;
    } else {
      diags.add("E108", at(p + "/shape"), "unknown obstacle shape '" + shape + "'",
                did_you_mean(shape,
                             {std::begin(scenario_keys::kObstacleShapes),
                              std::end(scenario_keys::kObstacleShapes)},
                             "one of"));
      return std::nullopt;
    }
    bool ok = true;
    for (const char* key : {"length", "width", "height", "radius", "mass"}) {
      auto v = o.find(key);
      if (v && (!v->is_number() || !(v->number() > 0))) {
        diags.add("E108", at(p + "/" + key),
                  "obstacle '" + os.def.name + "': '" + key + "' must be a positive number");
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    const std::pair<const char*, double*> sizes[] = {{"length", &os.def.length},
                                                     {"width", &os.def.width},
                                                     {"height", &os.def.height},
                                                     {"radius", &os.def.radius},
                                                     {"mass", &os.def.mass}};
    for (const auto& [key, field] : sizes) {
      if (auto v = o.find(key)) *field = v->number();
    }
    os.def.friction = number(o, p, "friction", Range::NonNegative).value_or(os.def.friction);
    os.def.movable = r.boolean(o, p, "movable").value_or(false);
    if (auto pose_node = o.find("pose")) os.def.pose = pose(*pose_node, p + "/pose");
    std::string problem = validate(os.def);
    if (!problem.empty()) {
      diags.add("E108", os.loc, "obstacle '" + os.def.name + "': " + problem);
      return std::nullopt;
    }
    if (!obstacle_names.emplace(os.def.name, spec.obstacles.size()).second) {
      diags.add("E107", at(p + "/name"), "two obstacles are named '" + os.def.name + "'");
      return std::nullopt;
    }
    return os;
  }

  void world(const JsonNode& w) {
    r.check_keys(w, "/world", scenario_keys::kWorld, "'world'");
    if (auto step = number(w, "/world", "step", Range::PositiveSeconds)) spec.world.step = *step;
    if (auto f = number(w, "/world", "ground_friction", Range::NonNegative)) {
      spec.world.ground_friction = *f;
    }
    if (auto obs = list_member(w, "/world", "obstacles", "'obstacles'")) {
      for (size_t i = 0; i < obs->size(); ++i) {
        if (auto os = obstacle((*obs)[i], i)) spec.obstacles.push_back(std::move(*os));
      }
    }
  }

  // The robot's diagram, relative to the scenario file (E103 when there is none).
  void robot_diagram(const JsonNode& j, const std::string& p, RobotSpec& rs) {
    rs.diagram_loc = at(p + "/diagram");
    std::string diagram = r.string(j, p, "diagram");
    if (diagram.empty()) return;
    auto full = (std::filesystem::path(spec.file).parent_path() / diagram).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(full, ec)) {
      diags.add("E103", rs.diagram_loc,
                "robot '" + rs.def.name + "': diagram '" + diagram + "' does not exist",
                "paths are relative to the scenario file (" + full.string() + ")", rs.def.name);
    }
    rs.diagram = full.string();
  }

  // Robot i, or nullopt when it is not kept (reported).
  std::optional<RobotSpec> robot(const JsonNode& j, size_t i) {
    std::string p = "/robots/" + std::to_string(i);
    if (!object(j, p, "a robot")) return std::nullopt;
    r.check_keys(j, p, scenario_keys::kRobot, "a robot");
    RobotSpec rs;
    rs.loc = at(p);
    rs.def.name = r.string(j, p, "name");
    if (rs.def.name.empty() || !is_valid_id(rs.def.name)) {
      diags.add("E013", at(j.find("name") ? p + "/name" : p),
                "robot " + std::to_string(i + 1) + " needs a name made of letters, digits and _");
      return std::nullopt;
    }
    rs.model = r.string(j, p, "model", "pioneer3dx");
    if (rs.model != "pioneer3dx") {
      diags.add("E100", at(p + "/model"), "unknown robot model '" + rs.model + "'",
                did_you_mean(rs.model,
                             {std::begin(scenario_keys::kRobotModels),
                              std::end(scenario_keys::kRobotModels)},
                             "one of"),
                rs.def.name);
      return std::nullopt;
    }
    if (auto start = j.find("start")) rs.def.start = pose(*start, p + "/start");
    rs.def.colour = r.string(j, p, "colour", r.string(j, p, "color", rs.def.colour));
    if (auto s = j.find("sensors")) sensors(*s, p + "/sensors", rs.def);
    robot_diagram(j, p, rs);
    if (auto params = object_member(j, p, "params", "'params'")) {
      rs.params_loc = at(p + "/params");
      for (size_t k = 0; k < params->size(); ++k) {
        const JsonNode v = (*params)[k];
        if (auto value = value_from_json(v.to_json())) rs.params[std::string(v.key())] = *value;
      }
    }
    std::string problem = validate(rs.def);
    if (!problem.empty()) {
      diags.add("E104", rs.loc, "robot '" + rs.def.name + "': " + problem, {}, rs.def.name);
      return std::nullopt;
    }
    if (!robot_names.emplace(rs.def.name, spec.robots.size()).second) {
      diags.add("E107", at(p + "/name"), "two robots are named '" + rs.def.name + "'");
      return std::nullopt;
    }
    return rs;
  }

  // Placement: build the world once to compare real footprints.
  void placement() {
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

  std::optional<OperatorStep> timeline_step(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a timeline step")) return std::nullopt;
    r.check_keys(e, p, scenario_keys::kTimelineStep, "a timeline step");
    OperatorStep step;
    step.at = seconds(e, p, "at", 0, false);
    if (auto axes = object_member(e, p, "axes", "'axes'")) {
      for (size_t k = 0; k < axes->size(); ++k) {
        const JsonNode v = (*axes)[k];
        const std::string name(v.key());
        if (!v.is_number() || std::fabs(v.number()) > 1.0) {
          diags.add("E104", at(p + "/axes/" + json_pointer_escape(name)),
                    "axis '" + name + "' must be a number in [-1, 1]");
          continue;
        }
        step.axes[name] = v.number();
      }
    }
    if (auto buttons = object_member(e, p, "buttons", "'buttons'")) {
      for (size_t k = 0; k < buttons->size(); ++k) {
        const JsonNode v = (*buttons)[k];
        const std::string name(v.key());
        if (!JsonReader::is(v, JsonKind::Boolean)) {
          diags.add("E008", at(p + "/buttons/" + json_pointer_escape(name)),
                    "button '" + name + "' must be true or false");
          continue;
        }
        step.buttons[name] = v.boolean();
      }
    }
    if (auto answer = e.find("answer")) {
      if (JsonReader::is(*answer, JsonKind::String)) {
        step.answer = std::string(answer->string());
      } else {
        diags.add("E008", at(p + "/answer"), "a timeline step's 'answer' must be a string",
                  "the text the person types into the prompt: \"answer\": \"3\"");
      }
    }
    return step;
  }

  void operator_timeline(const JsonNode& op) {
    r.check_keys(op, "/operator", scenario_keys::kOperator, "'operator'");
    spec.operator_robot = r.string(op, "/operator", "robot");
    spec.operator_live = r.boolean(op, "/operator", "live").value_or(false);
    if (spec.operator_live && spec.operator_robot.empty()) {
      diags.add("E008", at("/operator/live"), "a live operator needs the robot it drives",
                "name it: \"operator\": {\"robot\": \"leader\", \"live\": true}");
    }
    if (!spec.operator_robot.empty() && !robot_names.count(spec.operator_robot)) {
      diags.add(
          "E106", at("/operator/robot"),
          "the operator drives '" + spec.operator_robot + "', which is not a robot of the scenario",
          [&] { return did_you_mean(spec.operator_robot, names_of(robot_names), "one of"); });
    }
    auto tl = list_member(op, "/operator", "timeline", "'timeline'");
    if (!tl) return;
    for (size_t i = 0; i < tl->size(); ++i) {
      auto step = timeline_step((*tl)[i], "/operator/timeline/" + std::to_string(i));
      if (step) spec.operator_timeline.push_back(std::move(*step));
    }
    std::stable_sort(spec.operator_timeline.begin(), spec.operator_timeline.end(),
                     [](const OperatorStep& a, const OperatorStep& b) { return a.at < b.at; });
  }

  // Event i, or nullopt when it is not kept (reported).
  std::optional<ScenarioEvent> event(const JsonNode& e, size_t i) {
    std::string p = "/events/" + std::to_string(i);
    if (!object(e, p, "an event")) return std::nullopt;
    r.check_keys(e, p, scenario_keys::kEvent, "an event");
    ScenarioEvent ev;
    ev.loc = at(p);
    ev.at = seconds(e, p, "at", 0, false);
    std::string what = r.string(e, p, "do");
    const EventName* found = nullptr;
    for (const auto& k : kEvents) {
      if (what == k.name) found = &k;
    }
    if (!found) {
      std::vector<std::string> kinds;
      for (const auto& k : kEvents) kinds.emplace_back(k.name);
      diags.add("E105", at(e.find("do") ? p + "/do" : p), "unknown event '" + what + "'",
                [&] { return did_you_mean(what, kinds, "one of"); });
      return std::nullopt;
    }
    ev.kind = found->kind;
    const char* key = found->robot ? "robot" : "obstacle";
    ev.target = r.string(e, p, key);
    const auto& names = found->robot ? robot_names : obstacle_names;
    if (!names.count(ev.target)) {
      diags.add("E106", at(e.find(key) ? p + "/" + key : p),
                std::string("event '") + what + "' names " + key + " '" + ev.target +
                    "', which the scenario does not have",
                [&] { return did_you_mean(ev.target, names_of(names), "one of"); });
      return std::nullopt;
    }
    if (ev.kind == EventKind::MoveObstacle) {
      auto pose_node = e.find("pose");
      if (!pose_node) {
        diags.add("E008", ev.loc, "move_obstacle needs a \"pose\"");
        return std::nullopt;
      }
      ev.pose = pose(*pose_node, p + "/pose");
    }
    if (!fault_details(e, p, ev)) return std::nullopt;
    return ev;
  }

  // The keys a fault event may have beyond its robot: the radio link's other end, the
  // bumper segment, the slipping wheel and its factor. Each only where it means something.
  bool fault_details(const JsonNode& e, const std::string& p, ScenarioEvent& ev) {
    const bool radio = ev.kind == EventKind::RadioLoss || ev.kind == EventKind::RadioRestore;
    const bool bumper = ev.kind == EventKind::BumperStuck || ev.kind == EventKind::BumperRelease;
    const bool slip = ev.kind == EventKind::WheelSlip;
    const std::pair<const char*, bool> keys[] = {
        {"with", radio}, {"segment", bumper}, {"wheel", slip}, {"factor", slip}};
    bool ok = true;
    for (const auto& [key, allowed] : keys) {
      if (allowed || !e.find(key)) continue;
      diags.add("E008", at(p + "/" + key),
                std::string("event '") + to_string(ev.kind) + "' takes no \"" + key + "\"");
      ok = false;
    }
    if (!ok) return false;
    if (radio && e.find("with")) return radio_link(e, p, ev);
    if (bumper && e.find("segment")) return bumper_segment(e, p, ev);
    if (slip) return wheel_slip(e, p, ev);
    return true;
  }

  bool radio_link(const JsonNode& e, const std::string& p, ScenarioEvent& ev) {
    ev.with = r.string(e, p, "with");
    if (!robot_names.count(ev.with)) {
      diags.add("E106", at(p + "/with"),
                std::string("event '") + to_string(ev.kind) + "' names robot '" + ev.with +
                    "' as the link's other end, which the scenario does not have",
                did_you_mean(ev.with, names_of(robot_names), "one of"));
      return false;
    }
    if (ev.with == ev.target) {
      diags.add("E104", at(p + "/with"),
                "a radio link joins two robots, not '" + ev.with + "' to itself",
                "leave \"with\" out for the robot's whole radio");
      return false;
    }
    return true;
  }

  bool bumper_segment(const JsonNode& e, const std::string& p, ScenarioEvent& ev) {
    const json v = e.find("segment")->to_json();
    const int count = static_cast<int>(BumperDef{}.segment_angles.size());
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() >= count) {
      diags.add("E104", at(p + "/segment"),
                "'segment' must be a whole number from 0 to " + std::to_string(count - 1),
                "0 is the leftmost segment (+54 degrees), 2 the front, 4 the rightmost");
      return false;
    }
    ev.segment = v.get<int>();
    return true;
  }

  bool wheel_slip(const JsonNode& e, const std::string& p, ScenarioEvent& ev) {
    for (const char* key : {"wheel", "factor"}) {
      if (e.find(key)) continue;
      diags.add("E008", at(p), std::string("wheel_slip needs \"") + key + "\"",
                "write {\"do\": \"wheel_slip\", \"robot\": \"f1\", \"wheel\": \"left\", "
                "\"factor\": 0.5}");
      return false;
    }
    const std::string wheel = r.string(e, p, "wheel");
    if (wheel != "left" && wheel != "right") {
      diags.add("E104", at(p + "/wheel"),
                "'wheel' is '" + wheel + "'; it must be \"left\" or \"right\"");
      return false;
    }
    ev.wheel = wheel == "left" ? 0 : 1;
    auto factor = number(e, p, "factor", Range::Positive);
    if (!factor) return false;  // reported
    if (*factor > 1) {
      diags.add("E104", at(p + "/factor"),
                "'factor' is " + Value(*factor).str() + "; it must lie in (0, 1]",
                "the share of the wheel's surface speed that moves the robot; 1 grips again");
      return false;
    }
    ev.factor = *factor;
    return true;
  }

  // {"robot": "r1", "x": 3, "z": 2, "within": 0.1, "by": 20}
  void reach(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a reach expectation")) return;
    r.check_keys(e, p, scenario_keys::kReach, "a reach expectation");
    ReachExpectation reach;
    reach.robot = r.string(e, p, "robot");
    if (!known_robot(reach.robot, e, p, "robot", "reach")) return;
    for (const char* key : {"x", "z", "within"}) {
      if (!e.find(key)) {
        diags.add("E008", at(p), std::string("a reach expectation needs \"") + key + "\"",
                  "write {\"robot\": \"r1\", \"x\": 3, \"z\": 2, \"within\": 0.1, \"by\": 20}");
        return;
      }
    }
    auto x = number(e, p, "x");
    auto z = number(e, p, "z");
    auto within = number(e, p, "within", Range::Positive);
    if (!x || !z || !within) return;  // reported
    reach.x = *x;
    reach.z = *z;
    reach.within = *within;
    reach.by = number(e, p, "by", Range::Seconds).value_or(0);
    spec.expect.reach.push_back(std::move(reach));
  }

  // A robot named by an expectation, or E106 (with the closest names) when there is none.
  bool known_robot(const std::string& name, const JsonNode& e, const std::string& p,
                   const char* key, const char* what) {
    if (robot_names.count(name)) return true;
    diags.add(
        "E106", at(e.find(key) ? p + "/" + key : p),
        std::string("'") + what + "' names robot '" + name + "', which the scenario does not have",
        [&] { return did_you_mean(name, names_of(robot_names), "one of"); });
    return false;
  }

  // {"from": "leader", "within": 2.5, "robots": ["f1", "f2"]}
  void end_distance(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a max_distance_at_end expectation")) return;
    r.check_keys(e, p, scenario_keys::kEndDistance, "a max_distance_at_end expectation");
    EndDistanceExpectation d;
    d.from = r.string(e, p, "from");
    if (!known_robot(d.from, e, p, "from", "max_distance_at_end")) return;
    if (!e.find("within")) {
      diags.add("E008", at(p), "a max_distance_at_end expectation needs \"within\"",
                "write {\"from\": \"leader\", \"within\": 2.5}");
      return;
    }
    auto within = number(e, p, "within", Range::Positive);
    if (!within) return;  // reported
    d.within = *within;
    if (auto list = list_member(e, p, "robots", "'robots'")) {
      for (size_t i = 0; i < list->size(); ++i) {
        const JsonNode name = (*list)[i];
        const std::string q = p + "/robots/" + std::to_string(i);
        if (!r.expect(name, JsonKind::String, q, "a robot name")) return;
        if (!robot_names.count(std::string(name.string()))) {
          diags.add("E106", at(q),
                    "'max_distance_at_end' names robot '" + std::string(name.string()) +
                        "', which the scenario does not have",
                    [&] {
                      return did_you_mean(std::string(name.string()), names_of(robot_names),
                                          "one of");
                    });
          return;
        }
        d.robots.emplace_back(name.string());
      }
    }
    spec.expect.max_distance_at_end.push_back(std::move(d));
  }

  // {"obstacle": "crate", "x": 1.2, "z": 14, "within": 0.3}
  void obstacle_end(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "an obstacle_at_end expectation")) return;
    r.check_keys(e, p, scenario_keys::kObstacleAt, "an obstacle_at_end expectation");
    ObstacleEndExpectation o;
    o.obstacle = r.string(e, p, "obstacle");
    if (!obstacle_names.count(o.obstacle)) {
      diags.add(
          "E106", at(e.find("obstacle") ? p + "/obstacle" : p),
          "'obstacle_at_end' names obstacle '" + o.obstacle + "', which the scenario does not have",
          [&] { return did_you_mean(o.obstacle, names_of(obstacle_names), "one of"); });
      return;
    }
    if (!spec.obstacles[obstacle_names.at(o.obstacle)].def.movable) {
      // A static obstacle never moves and has no obstacles.csv row: the check could only fail.
      diags.add("E106", at(p + "/obstacle"),
                "'obstacle_at_end' names obstacle '" + o.obstacle +
                    "', which is static: only a movable obstacle can be moved and put back",
                "give it \"movable\": true and a \"mass\", or name a movable one");
      return;
    }
    for (const char* key : {"x", "z", "within"}) {
      if (e.find(key)) continue;
      diags.add("E008", at(p), std::string("an obstacle_at_end expectation needs \"") + key + "\"",
                "write {\"obstacle\": \"crate\", \"x\": 1.2, \"z\": 14, \"within\": 0.3}");
      return;
    }
    auto x = number(e, p, "x");
    auto z = number(e, p, "z");
    auto within = number(e, p, "within", Range::Positive);
    if (!x || !z || !within) return;  // reported
    o.x = *x;
    o.z = *z;
    o.within = *within;
    spec.expect.obstacle_at_end.push_back(std::move(o));
  }

  // {"after": 10, "by": 15, "robots": ["f1"], "max_speed": 0.05}
  void window(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a during expectation")) return;
    r.check_keys(e, p, scenario_keys::kDuring, "a during expectation");
    for (const char* key : {"after", "by"}) {
      if (e.find(key)) continue;
      diags.add("E008", at(p), std::string("a during expectation needs \"") + key + "\"",
                "write {\"after\": 10, \"by\": 15, \"robots\": [\"f1\"], \"max_speed\": 0.05}");
      return;
    }
    WindowExpectation w;
    auto after = number(e, p, "after", Range::Seconds);
    auto by = number(e, p, "by", Range::Seconds);
    if (!after || !by) return;  // reported
    if (*by < *after) {
      diags.add("E104", at(p + "/by"), "'by' is before 'after'", "a window runs from after to by");
      return;
    }
    w.after = *after;
    w.by = *by;
    w.max_formation_error = number(e, p, "max_formation_error", Range::Positive);
    w.max_speed = number(e, p, "max_speed", Range::NonNegative);
    w.min_travel = number(e, p, "min_travel", Range::NonNegative);
    if (auto list = list_member(e, p, "robots", "'robots'")) {
      for (size_t i = 0; i < list->size(); ++i) {
        const JsonNode name = (*list)[i];
        const std::string q = p + "/robots/" + std::to_string(i);
        if (!r.expect(name, JsonKind::String, q, "a robot name")) return;
        if (!known_robot(std::string(name.string()), e, q, "robots", "during")) return;
        w.robots.emplace_back(name.string());
      }
    }
    spec.expect.during.push_back(std::move(w));
  }

  // {"while_moving": "leader", "seconds": 10, "speed": 0.02}
  void max_stopped(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a max_stopped expectation")) return;
    r.check_keys(e, p, scenario_keys::kMaxStopped, "a max_stopped expectation");
    StoppedExpectation x;
    x.while_moving = r.string(e, p, "while_moving");
    if (!known_robot(x.while_moving, e, p, "while_moving", "max_stopped")) return;
    if (!e.find("seconds")) {
      diags.add("E008", at(p), "a max_stopped expectation needs \"seconds\"",
                "write {\"while_moving\": \"leader\", \"seconds\": 10}");
      return;
    }
    auto seconds = number(e, p, "seconds", Range::PositiveSeconds);
    auto speed = number(e, p, "speed", Range::Positive);
    if (!seconds || (e.find("speed") && !speed)) return;  // reported
    x.seconds = *seconds;
    x.speed = speed.value_or(x.speed);
    spec.expect.max_stopped = std::move(x);
  }

  // {"formation": "square", "within": 0.35, "by": 10}
  void formation_recovers(const JsonNode& e, const std::string& p) {
    if (!object(e, p, "a formation_recovers expectation")) return;
    r.check_keys(e, p, scenario_keys::kRecovers, "a formation_recovers expectation");
    RecoveryExpectation x;
    x.formation = r.string(e, p, "formation");
    for (const char* key : {"formation", "within", "by"}) {
      if (!e.find(key)) {
        diags.add("E008", at(p),
                  std::string("a formation_recovers expectation needs \"") + key + "\"",
                  "write {\"formation\": \"square\", \"within\": 0.35, \"by\": 10}");
        return;
      }
    }
    auto within = number(e, p, "within", Range::Positive);
    auto by = number(e, p, "by", Range::PositiveSeconds);
    if (!within || !by) return;  // reported
    x.within = *within;
    x.by = *by;
    spec.expect.formation_recovers = std::move(x);
  }

  // What an event field's value may name: the robots, or for "with" and "target" the
  // obstacles too; nothing for the other fields.
  std::vector<std::string> nameable(const std::string& field) const {
    std::vector<std::string> names;
    if (field == "robot" || field == "with" || field == "target") names = names_of(robot_names);
    if (field == "with" || field == "target") {
      for (const auto& n : names_of(obstacle_names)) names.push_back(n);
    }
    return names;
  }

  // The fields of an event expectation other than kind, after and by: each one the kind
  // has, a string, number or boolean, and a robot or obstacle the scenario has.
  bool event_fields(const JsonNode& e, const std::string& p, const RunEventKind& kind,
                    EventExpectation& ev) {
    std::vector<std::string> allowed(std::begin(scenario_keys::kEventMatch),
                                     std::end(scenario_keys::kEventMatch));
    for (const char* f : kind.fields) allowed.emplace_back(f);
    bool ok = true;
    for (size_t i = 0; i < e.size(); ++i) {
      const JsonNode v = e[i];
      const std::string key(v.key());
      const std::string q = p + "/" + json_pointer_escape(key);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        diags.add("E009", r.key_at(q),
                  "unknown key '" + key + "' in an expectation on '" + kind.kind + "' events",
                  [&] { return did_you_mean(key, allowed, "one of"); });
        ok = false;
      } else if (key == "kind" || key == "after" || key == "by" || key == "doc") {
        continue;
      } else if (!v.is_string() && !v.is_number() && !JsonReader::is(v, JsonKind::Boolean)) {
        diags.add("E008", at(q), "'" + key + "' must be a string, a number or a boolean");
        ok = false;
      } else if (auto names = nameable(key);
                 !names.empty() && v.is_string() &&
                 std::find(names.begin(), names.end(), v.string()) == names.end()) {
        diags.add(
            "E106", at(q),
            "'" + key + "' is '" + std::string(v.string()) + "', which the scenario does not have",
            [&] { return did_you_mean(std::string(v.string()), names, "one of"); });
        ok = false;
      } else {
        ev.fields[key] = v.to_json();
      }
    }
    return ok;
  }

  // {"kind": "formation", "robot": "leader", "formation": "line", "after": 10, "by": 30}
  void event_expectation(const JsonNode& e, const std::string& p, const char* section,
                         std::vector<EventExpectation>& into) {
    if (!object(e, p, "an event expectation")) return;
    EventExpectation ev;
    ev.kind = r.string(e, p, "kind");
    const RunEventKind* kind = find_run_event_kind(ev.kind);
    if (!kind) {
      std::vector<std::string> kinds;
      for (const auto& k : run_event_kinds()) kinds.emplace_back(k.kind);
      diags.add("E105", at(e.find("kind") ? p + "/kind" : p),
                std::string("'") + section + "' names event kind '" + ev.kind +
                    "', which runs do not log",
                [&] { return did_you_mean(ev.kind, kinds, "one of"); });
      return;
    }
    if (!event_fields(e, p, *kind, ev)) return;
    ev.after = number(e, p, "after", Range::Seconds);
    ev.by = number(e, p, "by", Range::Seconds);
    into.push_back(std::move(ev));
  }

  // Each entry of the list at `key`, read by `entry`.
  template <class Entry>
  void each(const JsonNode& ex, const char* key, Entry entry) {
    auto list = list_member(ex, "/expect", key, (std::string("'") + key + "'").c_str());
    if (!list) return;
    for (size_t i = 0; i < list->size(); ++i) {
      entry((*list)[i], "/expect/" + std::string(key) + "/" + std::to_string(i));
    }
  }

  void formations_seen(const JsonNode& ex) {
    each(ex, "formations_seen", [&](const JsonNode& name, const std::string& q) {
      if (r.expect(name, JsonKind::String, q, "a formation name")) {
        spec.expect.formations_seen.emplace_back(name.string());
      }
    });
  }

  void whole_number(const JsonNode& ex, const char* key, std::optional<int>& into) {
    auto m = ex.find(key);
    if (!m) return;
    const json v = m->to_json();
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > INT32_MAX) {
      diags.add("E104", at(std::string("/expect/") + key),
                std::string("'") + key + "' must be a whole number, zero or more");
      return;
    }
    into = v.get<int>();
  }

  void expectations(const JsonNode& ex) {
    r.check_keys(ex, "/expect", scenario_keys::kExpect, "'expect'");
    Expectations& x = spec.expect;
    x.declared = true;
    x.raw = ex.to_json();
    whole_number(ex, "max_collisions", x.max_collisions);
    std::optional<int> faults;
    whole_number(ex, "max_faults", faults);
    x.max_faults = faults.value_or(0);
    x.min_clearance = number(ex, "/expect", "min_clearance", Range::NonNegative);
    x.max_formation_error = number(ex, "/expect", "max_formation_error", Range::Positive);
    x.max_formation_rms = number(ex, "/expect", "max_formation_rms", Range::Positive);
    x.steady_after = number(ex, "/expect", "steady_after", Range::Seconds).value_or(0);
    x.settle_after_switch =
        number(ex, "/expect", "settle_after_switch", Range::Seconds).value_or(0);
    if (ex.find("filter_improves")) x.filter_improves = r.string(ex, "/expect", "filter_improves");
    formations_seen(ex);
    each(ex, "reach", [&](const JsonNode& e, const std::string& q) { reach(e, q); });
    if (auto m = ex.find("max_distance_at_end"); m && m->is_object()) {
      end_distance(*m, "/expect/max_distance_at_end");
    } else {
      each(ex, "max_distance_at_end",
           [&](const JsonNode& e, const std::string& q) { end_distance(e, q); });
    }
    each(ex, "obstacle_at_end",
         [&](const JsonNode& e, const std::string& q) { obstacle_end(e, q); });
    each(ex, "during", [&](const JsonNode& e, const std::string& q) { window(e, q); });
    if (auto m = ex.find("max_stopped")) max_stopped(*m, "/expect/max_stopped");
    if (auto m = ex.find("formation_recovers")) {
      formation_recovers(*m, "/expect/formation_recovers");
    }
    each(ex, "events_seen", [&](const JsonNode& e, const std::string& q) {
      event_expectation(e, q, "events_seen", x.events_seen);
    });
    each(ex, "events_never", [&](const JsonNode& e, const std::string& q) {
      event_expectation(e, q, "events_never", x.events_never);
    });
  }

  void read(const JsonNode& root) {
    r.check_keys(root, "", scenario_keys::kScenario, "a scenario");
    header(root);
    if (auto w = object_member(root, "", "world", "'world'")) world(*w);
    if (auto robots = list_member(root, "", "robots", "'robots'")) {
      for (size_t i = 0; i < robots->size(); ++i) {
        if (auto rs = robot((*robots)[i], i)) spec.robots.push_back(std::move(*rs));
      }
    }
    if (spec.robots.empty() && !diags.has_errors()) {
      diags.add("E008", at(""), "a scenario needs at least one robot in \"robots\"");
    }
    if (const std::string problem = validate(spec.world); !problem.empty()) {
      diags.add("E104", at("/world"), problem);
    }
    if (!diags.has_errors()) placement();
    if (auto op = object_member(root, "", "operator", "'operator'")) operator_timeline(*op);
    if (auto events = list_member(root, "", "events", "'events'")) {
      for (size_t i = 0; i < events->size(); ++i) {
        if (auto ev = event((*events)[i], i)) spec.events.push_back(std::move(*ev));
      }
      std::stable_sort(spec.events.begin(), spec.events.end(),
                       [](const ScenarioEvent& a, const ScenarioEvent& b) { return a.at < b.at; });
    }
    if (auto ex = object_member(root, "", "expect", "'expect'")) expectations(*ex);
  }
};

}  // namespace

std::vector<EventTarget> event_targets() {
  std::vector<EventTarget> list;
  for (const auto& e : kEvents) list.push_back({e.name, e.robot});
  return list;
}

const char* to_string(EventKind kind) {
  for (const auto& e : kEvents) {
    if (e.kind == kind) return e.name;
  }
  return "?";
}

std::optional<ScenarioSpec> load_scenario_file(const std::string& path, Diagnostics& diags) {
  auto text = read_json_text(path, diags);
  if (!text) return std::nullopt;
  return load_scenario_text(*text, path, diags);
}

std::optional<ScenarioSpec> load_scenario_text(std::string_view text, const std::string& path,
                                               Diagnostics& diags) {
  // Read through the position index, as diagrams are: no nlohmann tree is needed.
  auto doc = parse_json(text, path, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  const JsonNode root = doc->node();
  ScenarioSpec spec;
  ScenarioReader reader{*doc, diags, spec};
  if (!reader.object(root, "", "a scenario")) return std::nullopt;
  spec.file = path;
  reader.read(root);
  return spec;
}

}  // namespace formica::sim
