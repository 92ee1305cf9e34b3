// The diagrams a new file of the studio's editor starts from (docs/studio-api.md, "Editor"):
// each one's canonical text passes `formica check` as it is.
//
//   for (const auto& t : diagram_templates()) std::cout << template_text(t, "mine");
#pragma once

#include <string>
#include <vector>

namespace formica::studio {

struct DiagramTemplate {
  std::string name;   // "empty", "subdiagram", "robot"
  std::string title;  // for a menu
  std::string doc;    // what it holds
};

/// empty, subdiagram and robot, in that order.
const std::vector<DiagramTemplate>& diagram_templates();
/// The template by name, or nullptr.
const DiagramTemplate* find_diagram_template(const std::string& name);
/// The canonical text (formica-diagram/1) of a new diagram made from the template, with
/// "name": diagram_name.
std::string template_text(const DiagramTemplate& t, const std::string& diagram_name);

}  // namespace formica::studio
