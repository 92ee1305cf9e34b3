#include "studio/server/templates.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/json/canonical.h"

namespace formica::studio {

namespace {

using json = nlohmann::ordered_json;

json empty_diagram() {
  return {{"doc", "A new diagram."}, {"blocks", json::array()}, {"wires", json::array()}};
}

// A part to use in another diagram: one input, one output and a parameter between them.
json subdiagram() {
  return {
      {"doc",
       "A part for other diagrams: its inputs and outputs are the ports of the block "
       "that uses it."},
      {"params",
       {{"gain", {{"type", "number"}, {"default", 1.0}, {"doc", "what the input is scaled by"}}}}},
      {"inputs", {{"in", {{"type", "number"}, {"doc", "the value to scale"}}}}},
      {"outputs", {{"out", {{"type", "number"}, {"doc", "in times gain"}}}}},
      {"blocks", json::array({{{"id", "scale"},
                               {"type", "flow.calculate"},
                               {"params", {{"expression", "value * param.gain"}}},
                               {"doc", "the part's work"}}})},
      {"wires", json::array({{{"from", "inputs.in"}, {"to", "scale.in"}},
                             {{"from", "scale.out"}, {"to", "outputs.out"}}})},
      {"view", {{"scale", {200, 100}}}}};
}

json robot_blocks() {
  return json::array(
      {{{"id", "laser"}, {"type", "sensor.laser"}, {"doc", "a scan on every sweep"}},
       {{"id", "ahead"},
        {"type", "sensor.laser_sector"},
        {"params", {{"from", -0.5}, {"to", 0.5}}},
        {"doc", "the closest reading straight ahead"}},
       {{"id", "gps"},
        {"type", "sensor.gps"},
        {"params", {{"notify", false}}},
        {"doc", "where the robot is, read at each scan"}},
       {{"id", "seen"},
        {"type", "flow.join"},
        {"params", {{"inputs", {"ahead", "position"}}}},
        {"doc", "the way ahead and the position, together"}},
       {{"id", "powers"},
        {"type", "flow.calculate"},
        {"params",
         {{"expression",
           "ahead < param.clearance || sqrt(position.x * position.x + position.z * "
           "position.z) > param.radius ? {left: -param.turn, right: param.turn} : {left: "
           "param.cruise, right: param.cruise}"}}},
        {"doc", "straight on; on the spot to the left when blocked or too far from the origin"}},
       {{"id", "drive"}, {"type", "actuator.set_power"}, {"doc", "the wheels"}}});
}

// A robot: the laser and the GPS decide the wheel powers.
json robot() {
  auto param = [](double value, const char* unit, const char* doc) {
    json p = {{"type", "number"}, {"default", value}};
    if (*unit) p["unit"] = unit;
    p["doc"] = doc;
    return p;
  };
  return {{"doc",
           "A robot that drives straight on and turns on the spot when the laser sees "
           "something ahead or the GPS says it is too far from the origin."},
          {"params",
           {{"clearance", param(1.0, "m", "turn when something is this close ahead")},
            {"radius", param(5.0, "m", "turn when farther than this from the origin")},
            {"cruise", param(0.4, "", "wheel power straight on")},
            {"turn", param(0.3, "", "wheel power turning on the spot")}}},
          {"blocks", robot_blocks()},
          {"wires", json::array({{{"from", "laser.scan"}, {"to", "ahead.scan"}},
                                 {{"from", "laser.scan"}, {"to", "gps.read"}},
                                 {{"from", "ahead.range"}, {"to", "seen.ahead"}},
                                 {{"from", "gps.position"}, {"to", "seen.position"}},
                                 {{"from", "seen.out"}, {"to", "powers.in"}},
                                 {{"from", "powers.out.left"}, {"to", "drive.left"}},
                                 {{"from", "powers.out.right"}, {"to", "drive.right"}}})},
          {"view",
           {{"laser", {40, 200}},
            {"ahead", {200, 140}},
            {"gps", {200, 260}},
            {"seen", {360, 200}},
            {"powers", {520, 200}},
            {"drive", {680, 200}}}}};
}

}  // namespace

const std::vector<DiagramTemplate>& diagram_templates() {
  static const std::vector<DiagramTemplate> templates = {
      {"empty", "Empty diagram", "A diagram with no blocks."},
      {"subdiagram", "Sub-diagram",
       "A part for other diagrams: declared inputs, outputs and a parameter, wired through "
       "one block."},
      {"robot", "Robot",
       "A robot's diagram: laser, GPS and drive blocks wired so that it wanders near the "
       "origin."},
  };
  return templates;
}

const DiagramTemplate* find_diagram_template(const std::string& name) {
  for (const auto& t : diagram_templates()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::string template_text(const DiagramTemplate& t, const std::string& diagram_name) {
  json body = t.name == "robot" ? robot() : t.name == "subdiagram" ? subdiagram() : empty_diagram();
  json doc = {{"format", "formica-diagram/1"}, {"name", diagram_name}};
  for (auto& [key, value] : body.items()) doc[key] = value;
  std::string error;
  auto text = canonical_text(doc.dump(), error);
  if (!text) throw std::logic_error("template " + t.name + ": " + error);
  return *text;
}

}  // namespace formica::studio
