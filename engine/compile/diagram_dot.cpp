// `formica graph`: a diagram as DOT for people (diagram_dot.h).
#include "engine/compile/diagram_dot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "engine/compile/compiler.h"
#include "engine/compile/diagram_walk.h"
#include "engine/load/loader.h"

namespace formica {

namespace {

constexpr std::string_view kFont = "DejaVu Sans";
constexpr std::string_view kMuted = "#4a5568";  // types, parameters: quieter than ids
// Editor pixels to points: a block drawn here is wider than the editor's, whose columns
// are 180 px apart.
constexpr double kViewScale = 1.8;

// The legend's order; wire_style hands out these.
constexpr std::array<WireStyle, 10> kStyles = {{
    {"bool", "#e07b00"},
    {"int", "#0f9fb5"},
    {"number", "#1f5fbf"},
    {"string", "#2e8b2e"},
    {"vec2", "#8c564b"},
    {"pose", "#8e44ad"},
    {"fault", "#d62728"},
    {"record", "#c2408f"},
    {"list", "#8a8a00"},
    {"any", "#808080"},
}};

WireStyle style_named(std::string_view name) {
  for (const auto& s : kStyles) {
    if (s.name == name) return s;
  }
  return kStyles.back();
}

// A DOT quoted string ("..."), for ids and plain attributes.
std::string dot_string(std::string_view text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

using walk::find_port;
using walk::Local;
using walk::Scope;

class Drawer {
 public:
  Drawer(const BlockRegistry& registry, const Schedule* schedule, const DiagramDotOptions& options,
         DiagramDot& result)
      : walk_(registry, schedule, options.layout == DiagramLayout::Ranked, result.notes),
        options_(options),
        result_(result) {}

  std::string draw(const DiagramSpec& root);

 private:
  void draw_diagram(Scope& scope, const std::string& indent);
  void draw_cluster(Scope& scope, const Local& l, const std::string& indent);
  void draw_block(const Scope& scope, const Local& l, const std::string& indent);
  void draw_interface(const Scope& scope, const std::string& indent);
  void draw_wire(const Scope& scope, const WireSpec& w);
  std::string from_node(const Scope& scope, const Endpoint& e) const;
  std::string to_node(const Scope& scope, const Endpoint& e, bool& deferred) const;
  std::string block_label(const Local& l);
  std::string params_text(const BlockSpec& b, const BlockInfo* info) const;
  std::string port_cell(const PortInfo& p, bool input);
  std::string legend() const;
  void place_view(const DiagramSpec& root);
  std::string position(const std::string& name) const;

  walk::DiagramWalk walk_;
  const DiagramDotOptions& options_;
  DiagramDot& result_;
  std::string nodes_;
  std::string edges_;
  int clusters_ = 0;
  std::set<std::string_view> styles_used_;
  std::map<std::string, std::pair<double, double>> positions_;  // view layout, points
  std::pair<double, double> legend_at_{0, 0};
};

void Drawer::draw_diagram(Scope& scope, const std::string& indent) {
  walk_.enter(scope);
  draw_interface(scope, indent);
  for (const auto& b : scope.spec.blocks) {
    const Local& l = scope.blocks.at(b.id);
    if (l.expanded) {
      draw_cluster(scope, l, indent);
    } else {
      draw_block(scope, l, indent);
    }
  }
  for (const auto& w : scope.spec.wires) draw_wire(scope, w);
}

void Drawer::draw_cluster(Scope& scope, const Local& l, const std::string& indent) {
  const BlockSpec& b = *l.spec;
  const std::string fill = scope.depth % 2 == 0 ? "#f3f6fb" : "#e6ecf5";
  nodes_ += indent + "subgraph cluster_" + std::to_string(++clusters_) + " {\n";
  nodes_ += indent + "  label=<<B>" + html_escape(b.id) + "</B>  <FONT COLOR=\"" +
            std::string(kMuted) + "\">" + html_escape(l.sub->name) + "</FONT>" +
            params_text(b, nullptr) + ">;\n";
  nodes_ += indent + "  style=\"rounded,filled\"; color=\"#7b8aa3\"; fillcolor=\"" + fill +
            "\"; labeljust=l; tooltip=" + dot_string(b.doc.empty() ? b.type : b.doc) + ";\n";
  Scope inner = walk_.inner(scope, l);
  draw_diagram(inner, indent + "  ");
  walk_.leave();
  nodes_ += indent + "}\n";
}

void Drawer::draw_block(const Scope& scope, const Local& l, const std::string& indent) {
  const std::string name = scope.prefix + l.spec->id;
  nodes_ += indent + dot_string(name) + " [label=<" + block_label(l) +
            ">, tooltip=" + dot_string(l.spec->doc.empty() ? l.spec->type : l.spec->doc) +
            position(name) + "];\n";
}

std::string Drawer::block_label(const Local& l) {
  const BlockSpec& b = *l.spec;
  std::string type = b.type;
  if (l.sub) type = b.type == l.sub->name ? "diagram " + b.type : l.sub->name + " (" + b.type + ")";
  const std::string head = l.info || l.sub ? "#dde5f0" : "#f6d5d5";  // unknown type: red
  std::string s =
      "<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"3\" "
      "COLOR=\"#5b6b82\" BGCOLOR=\"white\">";
  s += "<TR><TD COLSPAN=\"2\" BGCOLOR=\"" + std::string(head) + "\"><B>" + html_escape(b.id) +
       "</B><BR/><FONT POINT-SIZE=\"9\" COLOR=\"" + std::string(kMuted) + "\">" +
       html_escape(type) + "</FONT></TD></TR>";
  if (std::string params = params_text(b, l.info); !params.empty()) {
    s += "<TR><TD COLSPAN=\"2\" ALIGN=\"LEFT\" BALIGN=\"LEFT\">" + params.substr(5) + "</TD></TR>";
  }
  auto column = [&](const std::vector<PortInfo>& ports, bool input) {
    std::string c = "<TD VALIGN=\"TOP\" ALIGN=\"" + std::string(input ? "LEFT" : "RIGHT") +
                    "\"><TABLE BORDER=\"0\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"1\">";
    for (const auto& p : ports) c += "<TR>" + port_cell(p, input) + "</TR>";
    if (ports.empty()) c += "<TR><TD> </TD></TR>";
    return c + "</TABLE></TD>";
  };
  if (!l.ports.inputs.empty() || !l.ports.outputs.empty()) {
    s += "<TR>" + column(l.ports.inputs, true) + column(l.ports.outputs, false) + "</TR>";
  }
  return s + "</TABLE>";
}

// "<BR/>" and one line a parameter, name = value as written, long values cut; "" for none.
std::string Drawer::params_text(const BlockSpec& b, const BlockInfo* info) const {
  std::string s;
  for (const auto& p : b.params) {
    std::string value = p.is_reference() ? "$" + p.reference : p.literal.str();
    const int k = info ? info->param_index(p.name) : -1;
    // An expression reads better without the quotes of a string.
    if (k >= 0 && info->params[static_cast<size_t>(k)].expression && p.literal.is_string()) {
      value = p.literal.as_string();
    }
    s += "<FONT POINT-SIZE=\"9\" COLOR=\"" + std::string(kMuted) + "\">" + html_escape(p.name) +
         " = " + html_escape(shorten(value, options_.max_value_chars)) +
         "</FONT><BR ALIGN=\"LEFT\"/>";
  }
  return s.empty() ? s : "<BR/>" + s;
}

std::string Drawer::port_cell(const PortInfo& p, bool input) {
  const WireStyle st = wire_style(p.type);
  const std::string dot = "<FONT COLOR=\"" + std::string(st.colour) + "\">&#9679;</FONT>";
  const std::string name = html_escape(p.name);
  return "<TD PORT=\"" + std::string(input ? "i_" : "o_") + p.name + "\" ALIGN=\"" +
         (input ? "LEFT\">" + dot + " " + name : "RIGHT\">" + name + " " + dot) + "</TD>";
}

// The diagram's own inputs and outputs: a node each, inputs at the start, outputs at the
// end (for the root: the first and last rank).
void Drawer::draw_interface(const Scope& scope, const std::string& indent) {
  auto side = [&](const std::vector<DeclSpec>& decls, bool input) {
    std::string names;
    for (const auto& d : decls) {
      const std::string name = scope.prefix + (input ? kInputsId : kOutputsId) + "." + d.name;
      const WireStyle st = wire_style(d.type);
      nodes_ += indent + dot_string(name) + " [shape=cds, style=filled, fillcolor=\"" +
                (input ? "#e3f4e1" : "#fdebd3") + "\", color=\"" + std::string(st.colour) +
                "\", margin=\"0.15,0.05\", label=<<B>" + html_escape(d.name) +
                "</B><BR/><FONT POINT-SIZE=\"9\" COLOR=\"" + std::string(kMuted) + "\">" +
                (input ? "input" : "output") + " · " + html_escape(d.type.short_str()) +
                "</FONT>>, tooltip=" + dot_string(d.doc.empty() ? d.name : d.doc) + position(name) +
                "];\n";
      names += " " + dot_string(name) + ";";
    }
    if (scope.depth == 0 && !names.empty() && options_.layout == DiagramLayout::Ranked) {
      nodes_ += indent + "{ rank=" + (input ? "source" : "sink") + ";" + names + " }\n";
    }
  };
  side(scope.spec.inputs, true);
  side(scope.spec.outputs, false);
}

std::string Drawer::from_node(const Scope& scope, const Endpoint& e) const {
  if (e.block == kInputsId) return dot_string(scope.prefix + kInputsId + "." + e.port);
  auto it = scope.blocks.find(e.block);
  if (it != scope.blocks.end() && it->second.expanded) {
    return dot_string(scope.prefix + e.block + "/" + kOutputsId + "." + e.port);
  }
  return dot_string(scope.prefix + e.block) + ":\"o_" + e.port + "\":e";
}

std::string Drawer::to_node(const Scope& scope, const Endpoint& e, bool& deferred) const {
  deferred = false;
  if (e.block == kOutputsId) return dot_string(scope.prefix + kOutputsId + "." + e.port);
  auto it = scope.blocks.find(e.block);
  if (it != scope.blocks.end() && it->second.expanded) {
    return dot_string(scope.prefix + e.block + "/" + kInputsId + "." + e.port);
  }
  if (it != scope.blocks.end()) {
    const PortInfo* p = find_port(it->second.ports.inputs, e.port);
    deferred = p && p->deferred;
  }
  return dot_string(scope.prefix + e.block) + ":\"i_" + e.port + "\":w";
}

void Drawer::draw_wire(const Scope& scope, const WireSpec& w) {
  const Type type = walk_.from_type(scope, w.from);
  const WireStyle st = wire_style(type);
  styles_used_.insert(st.name);
  bool deferred = false;
  const std::string to = to_node(scope, w.to, deferred);
  std::string fields;
  for (const auto& f : w.from.fields) fields += (fields.empty() ? "" : ".") + f;
  edges_ +=
      "  " + from_node(scope, w.from) + " -> " + to + " [color=\"" + std::string(st.colour) + "\"";
  if (!fields.empty()) {
    edges_ += ", label=" + dot_string(fields) + ", fontcolor=\"" + std::string(st.colour) + "\"";
  }
  if (deferred) edges_ += ", style=dashed";
  edges_ += ", tooltip=" +
            dot_string(scope.prefix + endpoint_text(w.from) + " -> " + scope.prefix +
                       endpoint_text(w.to) + " (" + type.short_str() + ")") +
            "];\n";
}

std::string Drawer::legend() const {
  if (styles_used_.empty()) return {};
  std::string rows;
  for (const auto& st : kStyles) {
    if (!styles_used_.count(st.name)) continue;
    rows += "<TR><TD BGCOLOR=\"" + std::string(st.colour) +
            "\" WIDTH=\"28\" HEIGHT=\"4\" FIXEDSIZE=\"TRUE\"></TD><TD ALIGN=\"LEFT\">" +
            std::string(st.name) + "</TD></TR>";
  }
  std::string pos;
  if (options_.layout == DiagramLayout::View) {
    pos = ", pos=\"" + std::to_string(legend_at_.first) + "," + std::to_string(legend_at_.second) +
          "!\"";
  }
  return "  legend [label=<<TABLE BORDER=\"1\" COLOR=\"#aaaaaa\" CELLBORDER=\"0\" "
         "CELLSPACING=\"4\"><TR><TD COLSPAN=\"2\"><FONT POINT-SIZE=\"9\">wire types</FONT></TD>"
         "</TR>" +
         rows + "</TABLE>>, tooltip=\"the colours of the wires by the type they carry\"" + pos +
         "];\n";
}

// View layout: every node of the root at its view position in points (y up), the
// interface in a column before and after the blocks, blocks without one in a row below.
void Drawer::place_view(const DiagramSpec& root) {
  double min_x = 0, max_x = 0, max_y = 0;
  bool any = false;
  for (const auto& [id, xy] : root.view) {
    min_x = any ? std::min(min_x, xy.first) : xy.first;
    max_x = any ? std::max(max_x, xy.first) : xy.first;
    max_y = any ? std::max(max_y, xy.second) : xy.second;
    any = true;
  }
  auto at = [&](double x, double y) { return std::pair{x * kViewScale, (max_y - y) * kViewScale}; };
  std::vector<std::string> unplaced;
  for (const auto& b : root.blocks) {
    auto it = root.view.find(b.id);
    if (it != root.view.end()) {
      positions_[b.id] = at(it->second.first, it->second.second);
    } else {
      positions_[b.id] = at(min_x + 180.0 * static_cast<double>(unplaced.size()), max_y + 160);
      unplaced.push_back(b.id);
    }
  }
  for (size_t k = 0; k < root.inputs.size(); ++k) {
    positions_[std::string(kInputsId) + "." + root.inputs[k].name] =
        at(min_x - 180, 100.0 * static_cast<double>(k));
  }
  for (size_t k = 0; k < root.outputs.size(); ++k) {
    positions_[std::string(kOutputsId) + "." + root.outputs[k].name] =
        at(max_x + 220, 100.0 * static_cast<double>(k));
  }
  legend_at_ = at(min_x - 180, max_y + (unplaced.empty() ? 160 : 320));
  if (!unplaced.empty()) {
    std::string list;
    for (const auto& id : unplaced) list += (list.empty() ? "" : ", ") + id;
    result_.notes.push_back(std::to_string(unplaced.size()) + " block" +
                            (unplaced.size() == 1 ? " has" : "s have") +
                            " no view position, placed in a row below the others: " + list);
  }
}

std::string Drawer::position(const std::string& name) const {
  auto it = positions_.find(name);
  if (it == positions_.end()) return {};
  return ", pos=\"" + std::to_string(it->second.first) + "," + std::to_string(it->second.second) +
         "!\"";
}

std::string Drawer::draw(const DiagramSpec& root) {
  const bool view = options_.layout == DiagramLayout::View;
  if (view) place_view(root);
  Scope scope{root, "", 0, {}};
  walk_.begin(root);
  draw_diagram(scope, "  ");
  std::string title = "<B>" + html_escape(root.name) + "</B>";
  if (!root.file.empty()) {
    title += "  <FONT POINT-SIZE=\"10\" COLOR=\"" + std::string(kMuted) + "\">" +
             html_escape(root.file) + "</FONT>";
  }
  std::string out = "digraph " + dot_string(root.name) + " {\n";
  out += "  graph [fontname=" + dot_string(kFont) +
         ", fontsize=12, labelloc=t, labeljust=l, label=<" + title +
         ">, tooltip=" + dot_string(root.doc.empty() ? root.name : root.doc) +
         ", outputorder=edgesfirst, pad=0.3";
  out += view ? ", splines=true, overlap=true, sep=\"+2\""
              : ", rankdir=LR, newrank=true, nodesep=0.25, ranksep=0.45";
  out += "];\n  node [shape=plain, fontname=" + dot_string(kFont) + ", fontsize=11];\n";
  out += "  edge [fontname=" + dot_string(kFont) + ", fontsize=9, arrowsize=0.6, penwidth=1.5];\n";
  return out + nodes_ + edges_ + legend() + "}\n";
}

}  // namespace

WireStyle wire_style(const Type& type) {
  switch (type.kind()) {
    case Kind::Any:
      return style_named("any");
    case Kind::Bool:
      return style_named("bool");
    case Kind::Int:
      return style_named("int");
    case Kind::Number:
      return style_named("number");
    case Kind::String:
      return style_named("string");
    case Kind::List:
      return style_named("list");
    case Kind::Record:
      break;
  }
  if (type == Type::pose()) return style_named("pose");
  if (type == Type::vec2()) return style_named("vec2");
  if (type == Type::fault()) return style_named("fault");
  return style_named("record");
}

std::string html_escape(std::string_view text) {
  std::string s;
  for (char c : text) {
    switch (c) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      case '\'':
        s += "&#39;";
        break;
      case '\n':
      case '\r':
      case '\t':
        s += ' ';
        break;
      default:
        s += c;
    }
  }
  return s;
}

std::string shorten(std::string_view text, size_t max_chars) {
  size_t chars = 0;
  size_t cut = text.size();  // byte where the last code point that fits ends
  for (size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;  // continuation
    if (chars + 1 == max_chars) cut = i;
    if (++chars > max_chars) return std::string(text.substr(0, cut)) + "\u2026";
  }
  return std::string(text);
}

DiagramDot diagram_to_dot(const DiagramSpec& spec, const BlockRegistry& registry,
                          Diagnostics& diags, const DiagramDotOptions& options) {
  auto schedule = compile(spec, registry, diags);
  DiagramDot result;
  Drawer drawer(registry, schedule.get(), options, result);
  result.dot = drawer.draw(spec);
  return result;
}

DiagramDot diagram_file_to_dot(const std::string& path, const BlockRegistry& registry,
                               Diagnostics& diags, const DiagramDotOptions& options) {
  auto spec = load_diagram_file(path, diags);
  if (!spec) return {};
  return diagram_to_dot(*spec, registry, diags, options);
}

}  // namespace formica
