#include "vpl/model.h"

#include <cstdlib>
#include <initializer_list>

namespace formica::vpl {
namespace {

// The children elements of a node with a local name.
template <class F>
void each(const pugi::xml_node& node, std::string_view name, F&& f) {
  for (auto c = node.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element && (name.empty() || local_name(c) == name)) f(c);
  }
}

// The first descendant element of a local name, depth first.
pugi::xml_node descendant(const pugi::xml_node& node, std::string_view name) {
  for (auto c = node.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    if (local_name(c) == name) return c;
    if (auto d = descendant(c, name)) return d;
  }
  return {};
}

std::string trimmed(std::string_view t) {
  size_t b = t.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  size_t e = t.find_last_not_of(" \t\r\n");
  return std::string(t.substr(b, e - b + 1));
}

std::vector<Field> read_fields(const pugi::xml_node& fields) {
  std::vector<Field> out;
  each(fields, "Field", [&](const pugi::xml_node& f) {
    auto clr = descendant(child(f, "Type"), "ClrType");
    out.push_back({child_text(f, "Name"), child_text(clr, "Name")});
  });
  return out;
}

// An Invoke's operation and contract (Hint/DssType), its action (custom activities) and
// its response pins (ResponseTypeChoice/Sources/ResponseSource/Name).
void read_invoke(const pugi::xml_node& x, Node& n) {
  n.peer = child_text(x, "Peer");
  auto dss = child(child(x, "Hint"), "DssType");
  std::string type = child_text(dss, "Name");
  size_t dot = type.rfind('.');
  n.operation = dot == std::string::npos ? type : type.substr(dot + 1);
  n.contract = child_text(dss, "Contract");
  n.action = child_text(x, "Action");
  auto choice = child(x, "ResponseTypeChoice");
  each(child(choice, "Sources"), "", [&](const pugi::xml_node& s) {
    n.responses.push_back(child_text(s, "Name"));
    std::string type = child_text(child(child(s, "Hint"), "DssType"), "Name");
    n.response_types.push_back(type.substr(type.rfind('.') + 1));
  });
  n.response_choice = child_text(choice, "Name");
}

// The text of the first of these children that has one: a name written as <Type><Name>
// (a CLR type) or as the child's own text.
std::string first_text(const pugi::xml_node& x, std::initializer_list<std::string_view> names) {
  for (auto name : names) {
    auto c = child(x, name);
    if (!c) continue;
    if (std::string t = trimmed(child_text(c, "Name")); !t.empty()) return t;
    if (std::string t = trimmed(child_text(child(c, "Type"), "Name")); !t.empty()) return t;
    if (std::string t = trimmed(c.child_value()); !t.empty()) return t;
  }
  return {};
}

// A List or List Functions node: the function and the item type, wherever they are.
void read_list(const pugi::xml_node& x, Node& n) {
  n.function = first_text(x, {"Function", "Operation", "FunctionName", "ListFunction", "Kind"});
  n.item_type = first_text(x, {"ItemType", "ElementType", "Type", "CreateKind", "DataType"});
}

Node read_node(const pugi::xml_node& x, const std::string& scope) {
  Node n;
  n.kind = std::string(local_name(x));
  n.name = child_text(x, "Name");
  n.path = scope + "." + n.name;
  n.xml = x;
  n.skip = !child(child(x, "Markers"), "Skip").empty();
  if (n.kind == "Calculate" || n.kind == "NoOp") n.expression = child_text(x, "Expression");
  if (n.kind == "Set" || n.kind == "Get") n.field = child_text(x, "Field");
  if (n.kind == "Choice") {
    each(child(x, "Conditions"), "", [&](const pugi::xml_node& c) {
      n.conditions.push_back(
          {child_text(c, "Name"), child_text(c, "Test"), local_name(c) == "Else"});
    });
  }
  if (n.kind == "Join") {
    each(child(x, "Messages"), "",
         [&](const pugi::xml_node& m) { n.inputs.push_back(child_text(m, "Name")); });
  }
  if (n.kind == "Merge") {
    each(child(x, "Sinks"), "",
         [&](const pugi::xml_node& m) { n.inputs.push_back(child_text(m, "Name")); });
  }
  if (n.kind == "Reply") n.target = child_text(x, "Response");
  if (n.kind == "Notify") n.target = child_text(x, "Notification");
  if (n.kind == "Invoke") read_invoke(x, n);
  if (is_list_kind(n.kind) || is_list_functions_kind(n.kind)) read_list(x, n);
  return n;
}

// Nodes, connections and subscriptions of a snippet (an action is one) and of every snippet
// inside it, without recursion.
void read_body(const pugi::xml_node& root, const std::string& root_scope, Body& body) {
  std::vector<std::pair<pugi::xml_node, std::string>> todo{{root, root_scope}};
  while (!todo.empty()) {
    // Not a structured binding: clang (the fuzz build) cannot capture one in the lambdas.
    pugi::xml_node x = todo.back().first;
    std::string scope = std::move(todo.back().second);
    todo.pop_back();
    each(child(x, "Nodes"), "",
         [&](const pugi::xml_node& n) { body.nodes.push_back(read_node(n, scope)); });
    each(child(x, "Connections"), "Connection", [&](const pugi::xml_node& c) {
      body.connections.push_back({child_text(c, "From"), child_text(c, "To"), c});
    });
    each(child(x, "Subscriptions"), "Subscription", [&](const pugi::xml_node& s) {
      auto dss = child(child(s, "Hint"), "DssType");
      std::string type = child_text(dss, "Name");
      size_t dot = type.rfind('.');
      body.subscriptions.push_back({scope + "." + child_text(s, "Name"), child_text(s, "Peer"),
                                    dot == std::string::npos ? type : type.substr(dot + 1),
                                    child_text(dss, "Contract"), s});
    });
    std::vector<std::pair<pugi::xml_node, std::string>> inner;
    each(child(x, "Snippets"), "Snippet", [&](const pugi::xml_node& s) {
      if (child_text(s, "IsEnabled") == "false") return;
      inner.emplace_back(s, scope + "." + child_text(s, "Name"));
    });
    todo.insert(todo.end(), inner.rbegin(), inner.rend());
  }
}

Action read_action(const pugi::xml_node& x, const std::string& activity_path) {
  Action a;
  a.name = child_text(x, "Name");
  a.path = activity_path + "." + a.name;
  a.is_start = child_text(x, "IsStartHandler") == "true";
  a.xml = x;
  a.request = read_fields(child(child(x, "RequestTypeDefinition"), "Fields"));
  each(child(x, "Responses"), "Response", [&](const pugi::xml_node& r) {
    a.responses.push_back(
        {child_text(r, "Name"), read_fields(child(child(r, "OutputTypeDefinition"), "Fields"))});
  });
  read_body(x, a.path, a.body);
  return a;
}

Activity read_activity(const pugi::xml_node& x, const std::string& program) {
  Activity a;
  a.name = child_text(x, "Name");
  a.is_root = child_text(x, "IsRoot") == "true";
  a.xml = x;
  a.state = read_fields(child(child(x, "State"), "Fields"));
  each(child(x, "Notifications"), "Notification", [&](const pugi::xml_node& n) {
    a.notifications.push_back(
        {child_text(n, "Name"), read_fields(child(child(n, "OutputTypeDefinition"), "Fields"))});
  });
  each(child(x, "Actions"), "Action", [&](const pugi::xml_node& ac) {
    a.actions.push_back(read_action(ac, program + "." + a.name));
  });
  each(child(x, "Instances"), "",
       [&](const pugi::xml_node& i) { a.instances.push_back(child_text(i, "Name")); });
  return a;
}

Service read_service(const pugi::xml_node& x) {
  Service s;
  s.name = child_text(x, "Name");
  s.friendly_name = child_text(x, "FriendlyName");
  s.contract = child_text(x, "Contract");
  s.xml = x;
  each(child(x, "Instances"), "",
       [&](const pugi::xml_node& i) { s.instances.push_back(child_text(i, "Name")); });
  return s;
}

double number(const pugi::xml_node& x, std::string_view name) {
  return std::strtod(child_text(x, name).c_str(), nullptr);
}

// The boxes of one action's view: a node's position by its model path, comments apart.
void read_boxes(const pugi::xml_node& action_view, Program& program) {
  std::string action = child_text(action_view, "Model");
  each(child(action_view, "Boxes"), "Box", [&](const pugi::xml_node& b) {
    Box box{number(b, "Left"), number(b, "Top")};
    each(b, "", [&](const pugi::xml_node& k) {
      std::string_view kind = local_name(k);
      if (kind == "Top" || kind == "Left" || kind == "IsSelected" || kind == "IsMirrored") return;
      box.kind = std::string(kind);
      box.view_kind = child_text(k, "Kind");
      box.create_type = child_text(child(child(k, "CreateKind"), "Type"), "Name");
      if (box.create_type.empty()) box.create_type = first_text(k, {"ItemType", "Type"});
      box.function = first_text(k, {"Function", "Operation", "FunctionName"});
      if (kind == "Comment") {
        box.text = trimmed(child(k, "Text").child_value());
        program.comments.push_back({action, box});
      } else if (auto model = child_text(k, "Model"); !model.empty()) {
        program.boxes[model] = box;
      }
    });
  });
}

}  // namespace

bool is_list_kind(std::string_view kind) {
  return kind == "List" || kind == "CreateList";
}

bool is_list_functions_kind(std::string_view kind) {
  return kind == "ListFunctions" || kind == "ListFunction";
}

const Activity* Program::activity(std::string_view name) const {
  for (const auto& a : activities) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const Service* Program::service(std::string_view name) const {
  for (const auto& s : services) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::optional<Program> read_program(const XmlFile& xml, Diagnostics& diags) {
  auto root = xml.doc->document_element();
  auto program_xml = child(root, "Program");
  if (!program_xml) {
    diags.add("E307", SourceRef::fixed(xml_loc(xml, root)),
              "'" + xml.file + "' has no <Program> in its <ViewModel>");
    return std::nullopt;
  }
  std::string name = child_text(program_xml, "Name");
  if (name.empty()) name = "program";
  Program program;
  each(child(program_xml, "Activities"), "", [&](const pugi::xml_node& x) {
    if (local_name(x) == "Activity") program.activities.push_back(read_activity(x, name));
    if (local_name(x) == "Service") program.services.push_back(read_service(x));
  });
  each(child(child(root, "ProgramView"), "Activities"), "Activity", [&](const pugi::xml_node& a) {
    each(child(a, "Actions"), "Action", [&](const pugi::xml_node& v) { read_boxes(v, program); });
  });
  if (program.activities.empty()) {
    diags.add("E307", SourceRef::fixed(xml_loc(xml, program_xml)),
              "'" + xml.file + "' holds no activity: there is nothing to import");
    return std::nullopt;
  }
  return program;
}

}  // namespace formica::vpl
