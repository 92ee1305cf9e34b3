// `formica schema`: JSON Schema (draft 2020-12) for diagram, scenario and case files, made
// from the code: the block types and their parameters from the block descriptors, the keys
// of every object from the loaders' own key tables (a key a table has and this file does
// not describe, or the reverse, throws: the schema and the loader cannot differ).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <span>
#include <stdexcept>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/load/loader.h"
#include "engine/run/cases.h"
#include "sim/run_sink.h"
#include "sim/scenario.h"

namespace formica::cli {

namespace {

using json = nlohmann::ordered_json;
using Keys = std::span<const std::string_view>;

// An id (engine/core/ids.h): letters, digits and '_', not starting with a digit, at most 128.
constexpr const char* kId = "[A-Za-z_][A-Za-z0-9_]{0,127}";

std::string anchored(const std::string& pattern) {
  return "^" + pattern + "$";
}

json ref_to(const std::string& def) {
  return {{"$ref", "#/$defs/" + def}};
}

json text(const std::string& doc) {
  return {{"type", "string"}, {"description", doc}};
}

json flag(const std::string& doc) {
  return {{"type", "boolean"}, {"description", doc}};
}

json list_of(json items, const std::string& doc) {
  return {{"type", "array"}, {"description", doc}, {"items", std::move(items)}};
}

json name_schema(const std::string& doc) {
  return {{"type", "string"}, {"pattern", anchored(kId)}, {"description", doc}};
}

json not_null(const std::string& doc) {
  return {{"not", {{"type", "null"}}}, {"description", doc}};
}

// What a number must be, as the scenario loader checks it (E104).
enum class Bound { Any, Positive, NonNegative };

// A number with its unit (in the description, which editors show), bound and default.
json quantity(const std::string& doc, const std::string& unit, Bound bound,
              std::optional<double> def = std::nullopt, const char* type = "number") {
  json s = {{"type", type}, {"description", unit.empty() ? doc : doc + " (" + unit + ")"}};
  if (bound == Bound::Positive) s["exclusiveMinimum"] = 0;
  if (bound == Bound::NonNegative) s["minimum"] = 0;
  if (def) s["default"] = *def;
  return s;
}

// A time of a scenario or case file: at most kMaxFileSeconds, as the loaders check it.
json seconds(const std::string& doc, Bound bound, std::optional<double> def = std::nullopt) {
  json s = quantity(doc, "s", bound, def);
  s["maximum"] = kMaxFileSeconds;
  return s;
}

// An object with exactly the keys of a loader's table, in its order, each described in
// `described`: any other key is E009 for the loader, so it is refused here too.
json closed(Keys keys, const json& described, const std::string& what, const std::string& doc) {
  json properties = json::object();
  for (std::string_view key : keys) {
    auto it = described.find(std::string(key));
    if (it == described.end()) {
      throw std::logic_error("formica schema: the loader accepts '" + std::string(key) + "' in " +
                             what + ", and cli/schema.cpp does not describe it");
    }
    properties[std::string(key)] = *it;
  }
  for (const auto& [key, value] : described.items()) {
    if (!properties.contains(key)) {
      throw std::logic_error("formica schema: cli/schema.cpp describes '" + key + "' in " + what +
                             ", which the loader does not accept");
    }
  }
  return {{"type", "object"},
          {"description", doc},
          {"properties", std::move(properties)},
          {"additionalProperties", false}};
}

json with_required(json schema, std::vector<std::string> required) {
  schema["required"] = std::move(required);
  return schema;
}

json head(const std::string& format, const std::string& file) {
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"$id", kSchemaIdBase + file},
          {"title", format}};
}

// Diagrams ---------------------------------------------------------------------------------

// A JSON literal of a Formica type, as the loader reads it (value_from_json) and the
// compiler checks it (assignable: an int widens to a number; records by their fields).
json literal_schema(const Type& t) {
  switch (t.kind()) {
    case Kind::Bool:
      return {{"type", "boolean"}};
    case Kind::Int:
      return {{"type", "integer"}};
    case Kind::Number:
      return {{"type", "number"}};
    case Kind::String:
      return {{"type", "string"}};
    case Kind::List:
      return {{"type", "array"}, {"items", literal_schema(t.element())}};
    case Kind::Record: {
      json properties = json::object();
      std::vector<std::string> names;
      for (const auto& f : t.fields()) {
        properties[f.name] = literal_schema(*f.type);
        names.push_back(f.name);
      }
      return {{"type", "object"},
              {"properties", std::move(properties)},
              {"required", std::move(names)},
              {"additionalProperties", false}};
    }
    case Kind::Any:
      break;
  }
  return {{"not", {{"type", "null"}}}};  // null has no value (E031)
}

bool all_finite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& e : j) {
      if (!all_finite(e)) return false;
    }
  }
  return true;
}

// A block parameter: a literal of its type within its range, or "$name", a parameter of the
// diagram (which the compiler checks once it is resolved).
json param_schema(const ParamInfo& p) {
  json literal = literal_schema(p.type);
  if (p.has_range() && p.type.is_numeric()) {
    if (std::isfinite(p.min)) literal[p.min_exclusive ? "exclusiveMinimum" : "minimum"] = p.min;
    if (std::isfinite(p.max)) literal[p.max_exclusive ? "exclusiveMaximum" : "maximum"] = p.max;
  }
  std::string doc = p.doc;
  if (!p.unit.empty()) doc += " (" + p.unit + ")";
  if (p.has_range()) doc += "; in " + p.range_str();
  if (p.expression) doc += "; an expression (docs/expressions.md)";
  doc += p.required() ? "; required" : "; default " + p.default_value.str();
  json s = {{"description", doc}};
  if (!p.required()) {
    json def = value_to_json(p.default_value);
    if (all_finite(def)) s["default"] = def;
  }
  if (p.type.kind() == Kind::String || p.type.is_any()) {
    s.update(literal);  // a reference is a string already
  } else {
    s["anyOf"] = json::array({literal, ref_to("parameter_reference")});
  }
  return s;
}

json block_params_schema(const BlockInfo& b) {
  json properties = json::object();
  std::vector<std::string> required;
  for (const auto& p : b.params) {
    properties[p.name] = param_schema(p);
    if (p.required()) required.push_back(p.name);
  }
  json s = {{"type", "object"},
            {"description", "the parameters of " + b.type + " (docs/blocks.md)"},
            {"properties", std::move(properties)},
            {"additionalProperties", false}};                  // E030
  if (!required.empty()) s["required"] = std::move(required);  // E033
  return s;
}

// "If the type is flow.clock, params are flow.clock's": an editor then names the block's own
// parameters when one is misspelt or of the wrong type.
json block_rule(const BlockInfo& b) {
  json then = {{"description", b.type + ": " + b.doc},
               {"properties", {{"params", ref_to("params." + b.type)}}}};
  if (std::any_of(b.params.begin(), b.params.end(),
                  [](const ParamInfo& p) { return p.required(); })) {
    then["required"] = json::array({"params"});
  }
  return {{"if",
           {{"properties", {{"type", {{"const", b.type}}}}}, {"required", json::array({"type"})}}},
          {"then", std::move(then)}};
}

json sub_diagram_rule() {
  return {{"if",
           {{"properties", {{"type", ref_to("sub_diagram_type")}}},
            {"required", json::array({"type"})}}},
          {"then",
           {{"properties",
             {{"params",
               {{"type", "object"},
                {"description",
                 "values for the parameters the sub-diagram declares (checked when it compiles)"},
                {"additionalProperties", not_null("a literal, or \"$name\"")}}}}}}}};
}

json block_schema() {
  json types = json::array();
  json rules = json::array();
  for (const auto& b : standard_library().all()) {
    types.push_back(b.type);
    rules.push_back(block_rule(b));
  }
  rules.push_back(sub_diagram_rule());
  json id = name_schema(
      "unique in the diagram; letters, digits and _, not starting with a digit (E013, E012)");
  id["not"] = {{"enum", {kInputsId, kOutputsId}}};
  const json described = {
      {"id", id},
      {"type",
       {{"description",
         "a library block (docs/blocks.md) or another diagram: \"offset\" is offset.diagram.json "
         "beside this file, \"parts/offset.diagram.json\" a relative path (E010)"},
        {"anyOf", json::array({{{"enum", types}}, ref_to("sub_diagram_type")})}}},
      {"doc", text("what the block is for, for people")},
      {"params", {{"type", "object"}, {"description", "the block's parameters, by name"}}},
  };
  json s = with_required(closed(kBlockKeys, described, "a block", "a block"), {"id", "type"});
  s["allOf"] = std::move(rules);
  return s;
}

json wire_schema() {
  const std::string port = std::string(kId) + "\\." + kId;
  const json described = {
      {"from",
       {{"type", "string"},
        {"pattern", anchored(port + "(\\." + kId + ")*")},
        {"description",
         "\"block.port\", \"inputs.NAME\", or a field of the record it carries: "
         "\"block.port.field\" (E023)"}}},
      {"to",
       {{"type", "string"},
        {"pattern", anchored(port)},
        {"description", "\"block.port\" or \"outputs.NAME\": a whole input (E023)"}}},
      {"doc", text("what the wire carries, for people")},
  };
  return with_required(closed(kWireKeys, described, "a wire", "a wire: from an output to an input"),
                       {"from", "to"});
}

json type_name_schema() {
  return {
      {"type", "string"},
      {"description",
       "bool, int, number, string, any, list<T>, vec2, pose, fault, or a record "
       "{x: number, z: number} (E037)"},
      {"anyOf",
       json::array({{{"enum", {"any", "bool", "int", "number", "string", "vec2", "pose", "fault"}}},
                    {{"pattern", "^\\s*list\\s*<.*>\\s*$"}},
                    {{"pattern", "^\\s*\\{.*\\}\\s*$"}}})}};
}

// A declaration of params, inputs, outputs or variables; value_key is its value's key.
json declaration_schema(Keys keys, const char* value_key, const std::string& value_doc,
                        const std::string& what) {
  json described = {{"type", type_name_schema()},
                    {"doc", text("what it is, for people")},
                    {"unit", text("its unit, for people: m, s, rad")},
                    {"min", {{"type", "number"}, {"description", "the least value, for people"}}},
                    {"max", {{"type", "number"}, {"description", "the greatest, for people"}}}};
  std::vector<std::string> required = {"type"};
  if (value_key) {
    described[value_key] = not_null(value_doc);
    required.emplace_back(value_key);
  }
  return with_required(closed(keys, described, what, what), std::move(required));
}

json declarations(const std::string& decl, const std::string& doc) {
  return {{"type", "object"},
          {"description", doc},
          {"propertyNames", {{"pattern", anchored(kId)}}},  // E013
          {"additionalProperties", ref_to(decl)}};
}

json diagram_defs() {
  json defs = {
      {"parameter_reference",
       {{"type", "string"},
        {"pattern", anchored(std::string("\\$") + kId)},
        {"description",
         "\"$name\": the value of this diagram's declared parameter name (E034); \"$$x\" is the "
         "text \"$x\""}}},
      {"sub_diagram_type",
       {{"type", "string"},
        {"description", "another diagram: a name beside this file, or a path ending .diagram.json"},
        {"anyOf",
         json::array({{{"pattern", anchored(kId)}}, {{"pattern", "^.+\\.diagram\\.json$"}}})}}},
      {"block", block_schema()},
      {"wire", wire_schema()},
      {"param_declaration",
       declaration_schema(kParamDeclKeys, "default", "its value when none is given (E035)",
                          "a parameter declaration")},
      {"port_declaration",
       declaration_schema(kPortDeclKeys, nullptr, "", "an input or output declaration")},
      {"variable_declaration",
       declaration_schema(kVariableDeclKeys, "initial", "its value when the diagram starts (E071)",
                          "a variable declaration")},
  };
  for (const auto& b : standard_library().all()) defs["params." + b.type] = block_params_schema(b);
  return defs;
}

// The diagram object itself, without its definitions (the case schema embeds it).
json diagram_body() {
  const json described = {
      {"format",
       {{"const", kDiagramFormat}, {"description", "the file's format and version (E003)"}}},
      {"name", text("the diagram's name, in messages and as the instance name")},
      {"doc", text("what the diagram does, for people")},
      {"params", declarations("param_declaration", "declared parameters, by name")},
      {"inputs", declarations("port_declaration", "declared inputs: wire sources inputs.NAME")},
      {"outputs", declarations("port_declaration", "declared outputs: wire targets outputs.NAME")},
      {"variables",
       declarations("variable_declaration", "diagram state, read as state.NAME in expressions")},
      {"blocks", list_of(ref_to("block"), "the blocks")},
      {"wires", list_of(ref_to("wire"), "the wires, one per input (E024)")},
      {"view",
       {{"type", "object"},
        {"description", "layout only: block id -> [x, y]"},
        {"additionalProperties",
         {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}}}}},
  };
  return with_required(
      closed(kDiagramKeys, described, "a diagram",
             "A Formica diagram file (*.diagram.json), docs/diagram-format.md. Generated by "
             "`formica schema` from the block catalog and the loader's key tables."),
      {"format"});
}

// Scenarios (sim/scenario.cpp) ------------------------------------------------------------

namespace sk = sim::scenario_keys;

json names_enum(Keys names, const std::string& doc) {
  json list = json::array();
  for (std::string_view n : names) list.push_back(n);
  return {{"type", "string"}, {"enum", std::move(list)}, {"description", doc}};
}

json pose_schema() {
  const json described = {
      {"x", quantity("position along X", "m", Bound::Any, 0)},
      {"z", quantity("position along Z", "m", Bound::Any, 0)},
      {"heading",
       quantity("heading, from +Z towards +X (a left turn is positive)", "rad", Bound::Any, 0)},
      {"heading_deg", quantity("the heading in degrees, instead of heading", "deg", Bound::Any)},
  };
  return closed(sk::kPose, described, "a pose", "a place on the ground (docs/world.md, axes)");
}

json obstacle_schema() {
  auto size = [](const char* doc, const char* unit, double def) {
    return quantity(doc, unit, Bound::Positive, def);  // E108
  };
  const json described = {
      {"name", text("unique among the obstacles (E107); default obstacleN")},
      {"shape", names_enum(sk::kObstacleShapes, "default box (E108)")},
      {"length", size("box: along its heading", "m", 1)},
      {"width", size("box: across", "m", 1)},
      {"height", size("obstacles lower than the laser (0.20 m) are invisible to it", "m", 1)},
      {"radius", size("cylinder", "m", 0.5)},
      {"pose", ref_to("pose")},
      {"movable", flag("pushed by robots, with its mass; default false (static)")},
      {"mass", size("movable obstacles", "kg", 20)},
      {"friction", quantity("Coulomb coefficient, combined with the other side's by sqrt(a b)", "",
                            Bound::NonNegative, 0.6)},
      {"doc", text("what it is for, for people")},
  };
  return closed(sk::kObstacle, described, "an obstacle", "a box or a cylinder");
}

json world_schema() {
  const json described = {
      {"step", seconds("the physics step", Bound::Positive, 0.01)},
      {"ground_friction", quantity("Coulomb coefficient of the ground", "", Bound::NonNegative, 1)},
      {"obstacles", list_of(ref_to("obstacle"), "boxes and cylinders on the ground")},
      {"doc", text("for people")},
  };
  return closed(sk::kWorld, described, "'world'", "the ground and its obstacles (docs/world.md)");
}

json sensor_timing(double period) {
  return {{"fitted", flag("the robot has this sensor; default true")},
          {"period", seconds("time between readings", Bound::Positive, period)},
          {"first", seconds("time of the first reading (a phase offset)", Bound::NonNegative, 0)}};
}

json sensors_schema() {
  json gps = sensor_timing(0.2);
  gps["noise_sigma"] = quantity("white noise per axis; 0 is the paper", "m", Bound::NonNegative, 0);
  gps["drift_sigma"] =
      quantity("stationary sigma of the drift per axis", "m", Bound::NonNegative, 0);
  gps["drift_tau"] = seconds("correlation time of the drift", Bound::Positive, 60);
  gps["dropout"] = flag("starts in a GPS dropout; default false");
  json compass = sensor_timing(0.1);
  compass["noise_sigma"] = quantity("heading noise", "rad", Bound::NonNegative, 0);
  json laser = sensor_timing(0.25);
  laser["noise_sigma"] = quantity("Gaussian, added to hits only", "m", Bound::NonNegative, 0);
  laser["max_range"] = quantity("what a miss reads", "m", Bound::Positive, 8);
  laser["rays"] = quantity("rays over 180 degrees", "", Bound::Positive, 361, "integer");
  const json drive = {
      {"max_wheel_speed",
       quantity("surface speed at power 1 (MRDS: 1.6)", "m/s", Bound::Positive, 1.2)},
      {"max_wheel_accel", quantity("acceleration limit per wheel", "m/s^2", Bound::Positive, 3)},
      {"max_wheel_torque", quantity("per wheel motor", "N m", Bound::Positive, 4)}};
  const json described = {
      {"gps", closed(sk::kGps, gps, "'gps'", "GPS: position of the axle middle")},
      {"compass", closed(sk::kCompass, compass, "'compass'", "compass: heading")},
      {"laser", closed(sk::kLaser, laser, "'laser'", "SICK LMS200-like rangefinder")},
      {"bumpers", closed(sk::kBumpers, {{"fitted", flag("default true")}}, "'bumpers'",
                         "front ring of 5 segments")},
      {"drive", closed(sk::kDrive, drive, "'drive'", "the differential drive")},
  };
  return closed(sk::kSensors, described, "'sensors'",
                "the robot's sensors and drive, over the defaults");
}

json robot_schema() {
  const json described = {
      {"name", name_schema("unique among the robots (E013, E107)")},
      {"model", names_enum(sk::kRobotModels, "default pioneer3dx (E100)")},
      {"start", ref_to("pose")},
      {"colour", text("in pictures: an SVG colour; default grey")},
      {"color", text("the same as colour")},
      {"diagram", text("its behaviour: a diagram file, relative to the scenario file (E103)")},
      {"params",
       {{"type", "object"},
        {"description", "values for parameters the diagram declares"},
        {"additionalProperties", not_null("a literal of the parameter's type")}}},
      {"sensors", ref_to("sensors")},
      {"doc", text("for people")},
  };
  return with_required(closed(sk::kRobot, described, "a robot", "a Pioneer 3-DX and its diagram"),
                       {"name"});
}

json operator_schema() {
  const json step = {
      {"at", seconds("from this time on", Bound::NonNegative, 0)},
      {"axes",
       {{"type", "object"},
        {"description", "axis name -> value (forward, turn, ...)"},
        {"additionalProperties", {{"type", "number"}, {"minimum", -1}, {"maximum", 1}}}}},
      {"buttons",
       {{"type", "object"},
        {"description", "button name -> pressed"},
        {"additionalProperties", {{"type", "boolean"}}}}},
      {"answer", text("the person's answer to a prompt (ui.prompt): the earliest prompt still "
                      "waiting takes it at `at`, or when it is asked if that is later")},
      {"doc", text("for people")},
  };
  const json described = {
      {"robot", text("the robot the operator drives (E106)")},
      {"live", flag("a human drives the robot while the run goes (Formica Studio); the timeline "
                    "holds until a live input replaces a value, and every input is recorded in "
                    "inputs.jsonl (docs/runs.md); default false")},
      {"timeline", list_of(closed(sk::kTimelineStep, step, "a timeline step",
                                  "what the operator holds from `at` on"),
                           "the operator's steps, by time")},
      {"doc", text("for people")},
  };
  return closed(sk::kOperator, described, "'operator'", "the human operator of one robot");
}

// An event names a robot or an obstacle by what it does; move_obstacle needs a pose.
json event_rules() {
  json rules = json::array();
  for (const auto& e : sim::event_targets()) {
    json required = json::array({e.robot ? "robot" : "obstacle"});
    if (e.name == "move_obstacle") required.push_back("pose");
    if (e.name == "wheel_slip") {
      required.push_back("wheel");
      required.push_back("factor");
    }
    rules.push_back(
        {{"if", {{"properties", {{"do", {{"const", e.name}}}}}, {"required", json::array({"do"})}}},
         {"then", {{"required", std::move(required)}}}});
  }
  return rules;
}

json event_schema() {
  json kinds = json::array();
  for (const auto& e : sim::event_targets()) kinds.push_back(e.name);
  const json described = {
      {"at", seconds("when", Bound::NonNegative, 0)},
      {"do",
       {{"type", "string"}, {"enum", std::move(kinds)}, {"description", "what happens (E105)"}}},
      {"robot", text("the robot it happens to (E106)")},
      {"obstacle", text("the obstacle it happens to (E106)")},
      {"pose", ref_to("pose")},
      {"with", text("radio_loss, radio_restore: the link's other robot; none: the whole radio")},
      {"segment",
       {{"type", "integer"},
        {"minimum", 0},
        {"maximum", 4},
        {"description", "bumper_stuck, bumper_release: the segment (default 2, the front)"}}},
      {"wheel", {{"enum", {"left", "right"}}, {"description", "wheel_slip: which wheel"}}},
      {"factor",
       {{"type", "number"},
        {"exclusiveMinimum", 0},
        {"maximum", 1},
        {"description", "wheel_slip: share of the surface speed that grips (1: all)"}}},
      {"doc", text("for people")},
  };
  json s = with_required(closed(sk::kEvent, described, "an event", "a timeline edit of the world"),
                         {"do"});
  s["allOf"] = event_rules();
  return s;
}

// An entry of events_seen or events_never: a kind runs log (run_event_kinds()), a time
// window, and fields the kind has, each to equal (a message contains the text).
json event_expectation_schema() {
  json kinds = json::array();
  json rules = json::array();
  for (const auto& kind : sim::run_event_kinds()) {
    kinds.push_back(kind.kind);
    std::vector<std::string_view> keys(std::begin(sk::kEventMatch), std::end(sk::kEventMatch));
    json described = {
        {"kind", {{"const", kind.kind}, {"description", "what the run logged (E105)"}}},
        {"after", seconds("not before this time", Bound::NonNegative)},
        {"by", seconds("not after this time", Bound::NonNegative)},
        {"doc", text("for people")},
    };
    for (const char* field : kind.fields) {
      keys.emplace_back(field);
      described[field] = {{"type", json::array({"string", "number", "boolean"})},
                          {"description", std::string("the event's ") + field +
                                              " must equal this (a message: contain it)"}};
    }
    std::string what = std::string("an expectation on '") + kind.kind + "' events";
    rules.push_back({{"if",
                      {{"properties", {{"kind", {{"const", kind.kind}}}}},
                       {"required", json::array({"kind"})}}},
                     {"then", closed(keys, described, what, what)}});
  }
  return {{"type", "object"},
          {"description", "an event of events.jsonl, by its kind and fields, in a time window"},
          {"properties",
           {{"kind", {{"type", "string"}, {"enum", std::move(kinds)}, {"description", "E105"}}}}},
          {"required", json::array({"kind"})},
          {"allOf", std::move(rules)}};
}

json end_distance_schema() {
  const json described = {
      {"from", text("the robot distances are measured from, e.g. the leader (E106)")},
      {"within", quantity("no robot further than this at the end", "m", Bound::Positive)},
      {"robots", list_of(text("a robot (E106)"), "whose distance counts (default: every other)")},
      {"doc", text("for people")},
  };
  return with_required(closed(sk::kEndDistance, described, "a max_distance_at_end expectation",
                              "every robot within `within` of `from` at the end of the run"),
                       {"from", "within"});
}

json during_schema() {
  const json described = {
      {"after", seconds("the window's start", Bound::NonNegative, 0)},
      {"by", seconds("the window's end (inclusive)", Bound::NonNegative, 0)},
      {"robots", list_of(text("a robot (E106)"), "whose rows count (default: every robot)")},
      {"max_formation_error",
       quantity("formation error at most in every row", "m", Bound::Positive)},
      {"max_speed", quantity("speed between successive rows at most", "m/s", Bound::NonNegative)},
      {"min_travel", quantity("path length in the window at least", "m", Bound::NonNegative)},
      {"doc", text("for people")},
  };
  return with_required(closed(sk::kDuring, described, "a during expectation",
                              "bounds on the robots' rows in a time window"),
                       {"after", "by"});
}

json max_stopped_schema() {
  const json described = {
      {"while_moving", text("the robot whose motion counts, e.g. the leader (E106)")},
      {"seconds", quantity("no other robot stands still longer than this in a row while it moves",
                           "s", Bound::Positive)},
      {"speed", quantity("below this a robot stands still (default 0.02)", "m/s", Bound::Positive)},
      {"doc", text("for people")},
  };
  return with_required(closed(sk::kMaxStopped, described, "a max_stopped expectation",
                              "nobody stopped for long while `while_moving` moves"),
                       {"while_moving", "seconds"});
}

json recovers_schema() {
  const json described = {
      {"formation", text("the formation, e.g. square")},
      {"within", quantity("every robot's formation_error under this", "m", Bound::Positive)},
      {"by", seconds("at the latest this long after each announcement", Bound::Positive)},
      {"doc", text("for people")},
  };
  return with_required(closed(sk::kRecovers, described, "a formation_recovers expectation",
                              "the formation error back under `within` by `by` s after the "
                              "leader announces `formation`"),
                       {"formation", "within", "by"});
}

json expect_schema() {
  const json reach = {
      {"robot", text("the robot (E106)")},
      {"x", quantity("the place", "m", Bound::Any)},
      {"z", quantity("the place", "m", Bound::Any)},
      {"within", quantity("how near", "m", Bound::Positive)},
      {"by", seconds("from this time on to the end", Bound::NonNegative, 0)},
      {"doc", text("for people")},
  };
  const json obstacle_at = {
      {"obstacle", text("a movable obstacle (E106)")},
      {"x", quantity("its place", "m", Bound::Any)},
      {"z", quantity("its place", "m", Bound::Any)},
      {"within",
       quantity("how near its centre, at its last obstacles.csv row", "m", Bound::Positive)},
      {"doc", text("for people")},
  };
  const json described = {
      {"max_collisions",
       quantity("collision episodes at most", "", Bound::NonNegative, {}, "integer")},
      {"min_clearance", quantity("least distance, robot to anything", "m", Bound::NonNegative)},
      {"max_formation_error",
       quantity("steady-state formation error at most", "m", Bound::Positive)},
      {"max_formation_rms",
       quantity("steady-state RMS formation error at most", "m", Bound::Positive)},
      {"formations_seen", list_of({{"type", "string"}}, "the leader's formations, in order")},
      {"steady_after", seconds("errors before this are the transient", Bound::NonNegative, 0)},
      {"settle_after_switch",
       seconds("errors this long after a formation switch are left out", Bound::NonNegative, 0)},
      {"doc", text("for people")},
      {"filter_improves", text("a twin scenario on raw fixes whose true formation error must be "
                               "larger (tests/sim/paper_scenarios_test.cpp)")},
      {"reach", list_of(with_required(closed(sk::kReach, reach, "a reach expectation",
                                             "a robot within `within` of (x, z) from `by` on"),
                                      {"robot", "x", "z", "within"}),
                        "places robots reach and stay")},
      {"max_distance_at_end",
       {{"oneOf", json::array({end_distance_schema(),
                               list_of(end_distance_schema(), "one bound per entry")})},
        {"description", "nobody further than `within` from `from` at the end"}}},
      {"obstacle_at_end",
       list_of(with_required(closed(sk::kObstacleAt, obstacle_at, "an obstacle_at_end expectation",
                                    "a movable obstacle within `within` of (x, z) at the end"),
                             {"obstacle", "x", "z", "within"}),
               "where movable obstacles must be at the end: put back")},
      {"events_seen",
       list_of(event_expectation_schema(), "events the run must log, each at least once")},
      {"events_never", list_of(event_expectation_schema(), "events the run must never log")},
      {"during",
       list_of(during_schema(), "bounds in time windows: a fault's stop, hold, recovery")},
      {"max_faults", quantity("unhandled block faults at most (default 0)", "", Bound::NonNegative,
                              {}, "integer")},
      {"max_stopped", max_stopped_schema()},
      {"formation_recovers", recovers_schema()},
  };
  return closed(sk::kExpect, described, "'expect'", "what the run must show (docs/runs.md)");
}

json scenario_body() {
  const json described = {
      {"format", {{"const", sim::kScenarioFormat}, {"description", "the file's format (E003)"}}},
      {"name", text("the scenario's name, in summary.json")},
      {"doc", text("what it shows, for people")},
      {"duration", seconds("simulated time the run lasts", Bound::Positive, 10)},
      {"seed",
       {{"type", "integer"}, {"minimum", 0}, {"description", "seeds every random source (E104)"}}},
      {"control_period", seconds("time between trajectory rows", Bound::Positive, 0.1)},
      {"world", ref_to("world")},
      {"robots",
       {{"type", "array"},
        {"description", "the robots, at least one"},
        {"items", ref_to("robot")},
        {"minItems", 1}}},
      {"operator", ref_to("operator")},
      {"events", list_of(ref_to("event"), "timeline edits of the world")},
      {"expect", ref_to("expect")},
  };
  return with_required(
      closed(sk::kScenario, described, "a scenario",
             "A Formica scenario file (*.scenario.json): docs/world.md, docs/runs.md. Generated by "
             "`formica schema` from the scenario loader's key tables."),
      {"format", "robots"});
}

// Case files (engine/run/cases.cpp) --------------------------------------------------------

json cases_body() {
  const json values = {{"type", "object"}, {"additionalProperties", not_null("a value")}};
  json send = values;
  send["description"] = "input name -> the message sent to it at `at`";
  json expect = values;
  expect["description"] = "output name -> the one message it sent during the step";
  json expect_all = {
      {"type", "object"},
      {"description", "output name -> every message it sent during the step, in order"},
      {"additionalProperties", {{"type", "array"}}}};
  const json step = {
      {"at", seconds("runs every event up to this time", Bound::NonNegative, 0)},
      {"send", send},
      {"expect", expect},
      {"expect_all", expect_all},
      {"tolerance", quantity("relative tolerance of numbers", "", Bound::NonNegative, 1e-9)},
      {"doc", text("for people")},
  };
  const json a_case = {
      {"name", text("what the case shows; default case N")},
      {"doc", text("for people")},
      {"steps",
       list_of(closed(kCaseStepKeys, step, "a step", "one step of a case"), "the steps, by time")},
  };
  const json described = {
      {"format", {{"const", "formica-cases/1"}, {"description", "the file's format (E003)"}}},
      {"doc", text("what the cases show, for people")},
      {"diagram",
       {{"description", "the diagram under test: inline, or a file relative to this one"},
        {"anyOf", json::array({ref_to("diagram"), {{"type", "string"}}})}}},
      {"params",
       {{"type", "object"},
        {"description", "values for the diagram's declared parameters"},
        {"additionalProperties", not_null("a literal of the parameter's type")}}},
      {"cases", list_of(closed(kCaseKeys, a_case, "a case", "one case"), "the cases")},
  };
  return with_required(closed(kCaseFileKeys, described, "a case file",
                              "A Formica case file (*.cases.json): table-driven tests of a "
                              "diagram, engine/run/cases.h. Generated by `formica schema`."),
                       {"format", "diagram"});
}

}  // namespace

json diagram_schema() {
  json s = head(kDiagramFormat, "formica-diagram-1.schema.json");
  s.update(diagram_body());
  s["$defs"] = diagram_defs();
  return s;
}

json scenario_schema() {
  json s = head(sim::kScenarioFormat, "formica-scenario-1.schema.json");
  s.update(scenario_body());
  s["$defs"] = {{"pose", pose_schema()},   {"obstacle", obstacle_schema()},
                {"world", world_schema()}, {"sensors", sensors_schema()},
                {"robot", robot_schema()}, {"operator", operator_schema()},
                {"event", event_schema()}, {"expect", expect_schema()}};
  return s;
}

json cases_schema() {
  json s = head("formica-cases/1", "formica-cases-1.schema.json");
  s.update(cases_body());
  // The inline diagram is the diagram schema, its definitions beside the case file's.
  json defs = diagram_defs();
  defs["diagram"] = diagram_body();
  s["$defs"] = std::move(defs);
  return s;
}

std::vector<SchemaFile> schema_files() {
  return {{"diagram", "formica-diagram-1.schema.json", diagram_schema()},
          {"scenario", "formica-scenario-1.schema.json", scenario_schema()},
          {"cases", "formica-cases-1.schema.json", cases_schema()}};
}

std::string schema_text(const json& schema) {
  return schema.dump(2) + "\n";
}

int schema(const SchemaOptions& options, std::ostream& out, std::ostream& err) {
  // KIND picks one; without it, --out writes all three and stdout gets the diagram's.
  auto wanted = [&](const SchemaFile& f) {
    if (!options.kind.empty()) return f.kind == options.kind;
    return !options.out_dir.empty() || f.kind == "diagram";
  };
  std::vector<SchemaFile> files = schema_files();
  std::erase_if(files, [&](const SchemaFile& f) { return !wanted(f); });
  if (files.empty()) return usage_error(err, "schema", "unknown kind '" + options.kind + "'");
  if (options.out_dir.empty()) {
    out << schema_text(files.front().schema);
    return kExitOk;
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  for (const auto& f : files) {
    const auto path = std::filesystem::path(options.out_dir) / f.file;
    std::ofstream file(path, std::ios::binary);
    file << schema_text(f.schema);
    if (!file.flush()) {
      err << "formica schema: cannot write " << path.string() << "\n";
      return kExitFailed;
    }
    out << path.string() << "\n";
  }
  return kExitOk;
}

}  // namespace formica::cli
