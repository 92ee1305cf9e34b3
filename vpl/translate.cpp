#include "vpl/translate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "vpl/adapters.h"
#include "vpl/layout.h"
#include "vpl/services.h"

namespace formica::vpl {
namespace {

using json = nlohmann::ordered_json;

std::string last_part(std::string_view path) {
  size_t dot = path.rfind('.');
  return std::string(dot == std::string_view::npos ? path : path.substr(dot + 1));
}

std::string parent(std::string_view path) {
  size_t dot = path.rfind('.');
  return std::string(dot == std::string_view::npos ? std::string_view{} : path.substr(0, dot));
}

// "SetDrivePower" -> "set_drive_power", "TurningRadiusToWheelPowers" -> "turning_radius_...".
std::string snake(std::string_view name) {
  std::string s;
  for (size_t i = 0; i < name.size(); ++i) {
    unsigned char ch = static_cast<unsigned char>(name[i]);
    if (std::isupper(ch) && i > 0 &&
        (std::islower(static_cast<unsigned char>(name[i - 1])) ||
         (i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]))))) {
      if (!s.empty() && s.back() != '_') s += '_';
    }
    s += std::isalnum(ch) ? static_cast<char>(std::tolower(ch)) : '_';
  }
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "b_" + s;
  return s;
}

bool is_ident_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool is_ident(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// The literal a Data block's expression holds, as a JSON value of its type; nullopt when the
// expression is not a plain literal.
std::optional<json> data_literal(std::string_view expr, std::string_view type) {
  std::string e(expr);
  std::string t = formica_type(type);
  if (t == "string" || (!e.empty() && (e[0] == '"' || e[0] == '@'))) {
    bool verbatim = !e.empty() && e[0] == '@';
    std::string body = verbatim ? e.substr(1) : e;
    if (body.size() < 2 || body.front() != '"' || body.back() != '"') return std::nullopt;
    body = body.substr(1, body.size() - 2);
    std::string out;
    for (size_t i = 0; i < body.size(); ++i) {
      if (verbatim && body[i] == '"' && i + 1 < body.size() && body[i + 1] == '"') {
        out += '"';
        ++i;
      } else if (!verbatim && body[i] == '\\' && i + 1 < body.size()) {
        char n = body[++i];
        out += n == 'n' ? '\n' : n == 't' ? '\t' : n;
      } else if (body[i] == '"') {
        return std::nullopt;
      } else {
        out += body[i];
      }
    }
    return json(out);
  }
  if (e == "true" || e == "false") return json(e == "true");
  if (!e.empty() && (e.back() == 'f' || e.back() == 'd' || e.back() == 'm')) e.pop_back();
  char* end = nullptr;
  double d = std::strtod(e.c_str(), &end);
  if (e.empty() || end != e.c_str() + e.size() || !std::isfinite(d)) return std::nullopt;
  bool integral = e.find_first_of(".eE") == std::string::npos;
  if (t == "int" || (t.empty() && integral)) return json(static_cast<int64_t>(d));
  return json(d);
}

// The Formica value of a field left unset ("null" in VPL): the zero of its type.
std::string zero_of(const std::string& type) {
  if (type == "number") return "0.0";
  if (type == "int") return "0";
  if (type == "bool") return "false";
  if (type == "string") return "\"\"";
  return "0.0";
}

std::string record_type(const std::vector<Field>& fields) {
  std::string t = "{";
  for (const auto& f : fields) {
    std::string ft = formica_type(f.clr_type);
    t += (t.size() > 1 ? ", " : "") + f.name + ": " + (ft.empty() ? "number" : ft);
  }
  return t + "}";
}

// ---------------------------------------------------------------------------------------
// VPL's List and List Functions activities (docs/vpl-import.md, "Lists").

// A function of List Functions: its VPL names (compared without case), the roles of its
// inputs in VPL's order (L the list, M a second list, I an index, X an item), and the
// Formica expression of those roles.
struct ListFunctionMap {
  std::vector<std::string_view> names;
  std::string_view roles;
  std::string_view expression;
};

const std::vector<ListFunctionMap>& list_function_maps() {
  static const std::vector<ListFunctionMap> table = {
      {{"Append", "Add", "AppendItem", "AddItem"}, "LX", "append(L, X)"},
      {{"Insert", "InsertItem", "InsertAt"}, "LIX", "insert(L, I, X)"},
      {{"Remove", "RemoveItem", "RemoveAt", "RemoveItemAt"}, "LI", "remove_at(L, I)"},
      {{"Concatenate", "Concat", "AppendList"}, "LM", "concat(L, M)"},
      {{"Reverse"}, "L", "reverse(L)"},
      {{"Sort"}, "L", "sort(L)"},
      {{"Clear", "RemoveAll"}, "L", "clear(L)"},
      {{"Count", "Length", "GetCount"}, "L", "L.Count"},
      {{"GetItem", "Item", "GetItemAt", "ElementAt"}, "LI", "L[I]"},
  };
  return table;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

const ListFunctionMap* find_list_function(std::string_view vpl_name) {
  std::string name = lower(vpl_name);
  for (const auto& m : list_function_maps()) {
    for (auto n : m.names) {
      if (lower(n) == name) return &m;
    }
  }
  return nullptr;
}

// The role an input plays by its name: an index, a (second) list, else an item.
char role_of_name(const std::string& name, bool have_list) {
  std::string n = lower(name);
  if (n.find("index") != std::string::npos || n.find("position") != std::string::npos) return 'I';
  if (n.find("list") != std::string::npos) return have_list ? 'M' : 'L';
  return 'X';
}

// What a role reads when nothing names it: the message itself for a function of one list,
// else the message's field of VPL's name.
std::string default_input(char role, size_t roles) {
  if (roles == 1) return "value";
  return role == 'L'   ? "value.List"
         : role == 'M' ? "value.List2"
         : role == 'I' ? "value.Index"
                       : "value.Item";
}

// The expression of a function over its inputs (VPL's name, expression), each given its
// role by its name first, then in VPL's order.
std::string list_expression(const ListFunctionMap& m,
                            const std::vector<std::pair<std::string, std::string>>& inputs) {
  std::map<char, std::string> role;
  std::vector<bool> used(inputs.size(), false);
  for (size_t k = 0; k < inputs.size(); ++k) {
    char r = role_of_name(inputs[k].first, role.count('L') > 0);
    if (m.roles.find(r) == std::string_view::npos || role.count(r) || inputs[k].second.empty())
      continue;
    role[r] = inputs[k].second;
    used[k] = true;
  }
  size_t next = 0;
  for (char r : m.roles) {
    if (role.count(r)) continue;
    while (next < inputs.size() && (used[next] || inputs[next].second.empty())) ++next;
    role[r] = next < inputs.size() ? inputs[next].second : default_input(r, m.roles.size());
    if (next < inputs.size()) used[next] = true;
  }
  std::string out;
  for (char c : m.expression) {
    auto it = role.find(c);
    if (it == role.end()) {
      out += c;
      continue;
    }
    bool simple = std::all_of(it->second.begin(), it->second.end(),
                              [](char ch) { return is_ident(ch) || ch == '.'; });
    out += simple ? it->second : "(" + it->second + ")";
  }
  return out;
}

// A List's type from its items' CLR type: "System.Double" (or List`1[[System.Double]]) is
// list<number>; "" when Formica has no such type.
std::string list_type_of(std::string_view clr) {
  std::string t = formica_type(clr);
  if (t.empty()) return "";
  return t.rfind("list<", 0) == 0 ? t : "list<" + t + ">";
}

// ---------------------------------------------------------------------------------------
// One diagram being built.
struct Builder {
  std::string diagram;
  json blocks = json::array();
  json view = json::object();
  std::set<std::string> ids;
  std::map<std::string, int> counters;
  // VPL pins -> Formica ends.
  std::map<std::string, std::vector<std::string>> sources;  // VPL source pin -> "blk.port"
  std::map<std::string, std::vector<std::string>> sinks;    // VPL sink pin -> "blk.port"
  std::map<std::string, std::vector<std::string>> feeds;    // Formica input -> its sources
  std::vector<std::string> feed_order;
  std::vector<std::pair<std::string, std::string>> direct;  // wires made as they are
  std::map<std::string, std::string> type_of;               // block id -> type

  std::string new_id(const std::string& prefix) {
    std::string base = prefix.empty() ? "block" : prefix;
    for (;;) {
      std::string id = base + "_" + std::to_string(++counters[base]);
      if (ids.insert(id).second) return id;
    }
  }
  std::string add(const std::string& prefix, const std::string& type, json params,
                  const std::string& doc, std::optional<std::pair<double, double>> at) {
    std::string id = new_id(prefix);
    json b = {{"id", id}, {"type", type}};
    if (!doc.empty()) b["doc"] = doc;
    if (!params.empty()) b["params"] = std::move(params);
    blocks.push_back(std::move(b));
    type_of[id] = type;
    if (at) view[id] = json::array({std::lround(at->first), std::lround(at->second)});
    return id;
  }
  // A block the importer adds beside another (a request's calculate left of its service):
  // placed at the offset from it, in VPL's units, wherever the layout puts it (layout.h).
  std::string add_near(const std::string& anchor, double dx, double dy, const std::string& prefix,
                       const std::string& type, json params, const std::string& doc) {
    std::optional<std::pair<double, double>> at;
    if (view.contains(anchor)) {
      at = std::make_pair(view[anchor][0].get<double>() + dx, view[anchor][1].get<double>() + dy);
    }
    std::string id = add(prefix, type, std::move(params), doc, at);
    anchors[id] = {anchor, dx, dy};
    return id;
  }
  std::map<std::string, Anchor> anchors;
  void feed(const std::string& input, const std::string& source) {
    auto& f = feeds[input];
    if (f.empty()) feed_order.push_back(input);
    if (std::find(f.begin(), f.end(), source) == f.end()) f.push_back(source);
  }
};

struct Position {
  double x = 0, y = 0;
};

class DiagramTranslator {
 public:
  DiagramTranslator(const Program& program, const Activity& activity, const XmlFile& xml,
                    Translation& out, Diagnostics& diags,
                    const std::map<std::string, std::string>& activity_files)
      : program_(program),
        activity_(activity),
        xml_(xml),
        out_(out),
        diags_(diags),
        activity_files_(activity_files) {
    for (const auto& f : activity.state) state_names_.push_back(f.name);
  }

  TranslatedDiagram run(const std::string& name, const std::string& file) {
    b_.diagram = name;
    json d = {{"format", "formica-diagram/1"}, {"name", name}};
    d["doc"] = activity_.is_root ? "Imported from the VPL program '" + name + "'."
                                 : "Imported from the VPL custom activity '" + name +
                                       "' (activity " + activity_.name + ").";
    declare_interface(d);
    for (const auto& action : activity_.actions) translate_action(action);
    if (activity_.is_root) start_services();
    for (const auto& c : program_.comments) {
      if (c.action.rfind(program_prefix() + "." + activity_.name + ".", 0) == 0) {
        b_.add("comment", "flow.comment", {{"text", c.box.text}}, "", at(c.box));
      }
    }
    finish_subscriptions();
    for (const auto& action : activity_.actions) {
      action_ = &action;
      connect(body_of(action));
    }
    json wires = make_wires();
    d["blocks"] = b_.blocks;
    d["wires"] = wires;
    d["view"] = b_.view;
    tidy_view(d, b_.anchors, [this](const std::string& type) { return sub_ports(type); });
    return {file, d, b_.blocks.size(), wires.size()};
  }

 private:
  const Program& program_;
  const Activity& activity_;
  const XmlFile& xml_;
  Translation& out_;
  Diagnostics& diags_;
  const std::map<std::string, std::string>& activity_files_;
  std::vector<std::string> state_names_;
  Builder b_;
  const Action* action_ = nullptr;
  std::set<std::string> consumed_;  // node paths folded into another node
  // Subscriptions fed by every block of a type (drive completion, timers), made at the end.
  struct PendingFeed {
    std::string input;
    FedBy fed_by;
  };
  std::vector<PendingFeed> pending_;
  // Custom activity blocks, by the box they sit in and the instance.
  std::map<std::string, std::string> activity_blocks_;
  std::map<std::string, std::vector<std::string>> instance_blocks_;
  std::map<std::string, std::string> request_merge_;  // this activity's action -> its entry

  // An action's body, with what VPL left implicit made explicit: a Data or Calculate that
  // nothing feeds and whose value goes into a Join runs in that Join's handler (VPL inlined
  // it there), so it gets the connections that feed the Join's other inputs.
  mutable std::map<const Action*, Body> bodies_;
  const Body& body_of(const Action& a) const {
    auto [it, fresh] = bodies_.try_emplace(&a, a.body);
    if (fresh) inline_constants(it->second);
    return it->second;
  }
  static void inline_constants(Body& body) {
    std::unordered_map<std::string, std::vector<const Connection*>> into, out_of;
    std::unordered_map<std::string, const Node*> node;
    for (const auto& c : body.connections) {
      into[c.to].push_back(&c);
      out_of[c.from].push_back(&c);
    }
    for (const auto& n : body.nodes) node.try_emplace(n.path, &n);
    auto feeds = [&](const std::string& sink) -> const std::vector<const Connection*>& {
      static const std::vector<const Connection*> none;
      auto it = into.find(sink);
      return it == into.end() ? none : it->second;
    };
    std::vector<Connection> added;
    for (const auto& d : body.nodes) {
      if ((d.kind != "Calculate" && !is_list_kind(d.kind)) || !feeds(d.path + ".sink").empty())
        continue;
      auto out = out_of.find(d.path + ".source");
      if (out == out_of.end()) continue;
      for (const Connection* c : out->second) {
        auto j = node.find(parent(parent(c->to)));
        if (j == node.end() || j->second->kind != "Join") continue;
        for (const auto& other : j->second->inputs) {
          for (const auto* f : feeds(j->second->path + "." + other + ".sink")) {
            if (f->from == c->from) continue;
            for (const auto* g : feeds(parent(f->from) + ".sink")) {
              added.push_back({g->from, d.path + ".sink", g->xml});
            }
          }
        }
      }
    }
    std::set<std::pair<std::string, std::string>> have;
    for (const auto& e : body.connections) have.emplace(e.from, e.to);
    for (auto& c : added) {
      if (have.emplace(c.from, c.to).second) body.connections.push_back(std::move(c));
    }
  }

  std::string program_prefix() const {
    size_t dot = action_path_prefix().find('.');
    return dot == std::string::npos ? "program" : action_path_prefix().substr(0, dot);
  }
  std::string action_path_prefix() const {
    return activity_.actions.empty() ? std::string("program") : activity_.actions.front().path;
  }

  // The ports of a sub-diagram type the import writes: a custom activity (an input per
  // action; an output per action and per notification) or an adapter.
  std::pair<int, int> sub_ports(const std::string& type) const {
    for (const auto& [activity, file] : activity_files_) {
      if (file != type) continue;
      const Activity* a = program_.activity(activity);
      if (!a) break;
      int n = static_cast<int>(a->actions.size());
      return {n, n + static_cast<int>(a->notifications.size())};
    }
    if (const Adapter* a = find_adapter(type)) {
      json d = json::parse(a->text);
      return {static_cast<int>(d.value("inputs", json::object()).size()),
              static_cast<int>(d.value("outputs", json::object()).size())};
    }
    return {-1, -1};
  }

  void note(const std::string& kind, const std::string& block, const std::string& message) {
    out_.notes.push_back({kind, b_.diagram, block, message});
  }

  std::optional<std::pair<double, double>> at(const Box& box) const {
    return std::make_pair(box.left, box.top);
  }
  // The box a model path lies in: its own, or the nearest enclosing one.
  const Box* box_of(std::string path) const {
    while (!path.empty()) {
      if (auto it = program_.boxes.find(path); it != program_.boxes.end()) return &it->second;
      path = parent(path);
    }
    return nullptr;
  }
  std::optional<std::pair<double, double>> at_path(const std::string& path, double dx = 0,
                                                   double dy = 0) const {
    const Box* box = box_of(path);
    if (!box) return std::nullopt;
    return std::make_pair(box->left + dx, box->top + dy);
  }

  // An expression of the node at `path` in Formica's syntax; the variables a Set just
  // stored reach it in the message (`value.X`), since state is read as of the wave's start.
  std::string rewrite(std::string_view e, const std::string& path = {}) const {
    auto it = fresh_.find(path);
    return rewrite_expression(e, state_names_, it == fresh_.end() ? kNone : it->second);
  }
  static inline const std::vector<std::string> kNone;
  std::map<std::string, std::vector<std::string>> fresh_;  // node path -> variables just set

  // The node a pin belongs to: "a.b.join.Left.sink" is the Join "a.b.join".
  const Node* node_of_pin(const Body& body, std::string pin) const {
    while (!pin.empty()) {
      pin = parent(pin);
      if (const Node* n = node_at(body, pin)) return n;
    }
    return nullptr;
  }

  // Where the record a Set passes on ({X: value}) goes, through the nodes that pass a
  // message on unchanged (If, NoOp, Merge): each node reached reads X from its message.
  void find_fresh(const Body& body) {
    fresh_.clear();
    for (const auto& n : body.nodes) {
      if (n.kind != "Set") continue;
      std::string var = last_part(n.field);
      std::vector<std::string> todo{n.path + ".source"};
      std::set<std::string> seen;
      while (!todo.empty()) {
        std::string pin = todo.back();
        todo.pop_back();
        auto out = index_of(body).out_of.find(pin);
        if (out == index_of(body).out_of.end()) continue;
        for (const Connection* c : out->second) {
          const Node* t = node_of_pin(body, c->to);
          if (!t || !seen.insert(t->path).second) continue;
          fresh_[t->path].push_back(var);
          if (t->kind == "Choice") {
            for (const auto& k : t->conditions) todo.push_back(t->path + "." + k.name + ".source");
          }
          if (t->kind == "NoOp" || t->kind == "Merge") todo.push_back(t->path + ".source");
        }
      }
    }
  }

  // The services that act on their own once started (ServiceContract::runs): one block per
  // instance declared, whether the program sends them messages or not.
  void start_services() {
    for (const auto& svc : program_.services) {
      const auto* c = find_contract(svc.contract);
      if (!c || c->runs.empty()) continue;
      if (std::find(out_.contracts.begin(), out_.contracts.end(), svc.contract) ==
          out_.contracts.end())
        out_.contracts.push_back(svc.contract);
      if (c->robot) out_.drives_robot = true;
      std::string friendly = svc.friendly_name.empty() ? svc.name : svc.friendly_name;
      for (const auto& instance : svc.instances) {
        std::string id = b_.add(snake(instance), std::string(c->runs), json::object(),
                                "VPL " + friendly + " (" + instance + "): runs by itself", {});
        note("semantics", id,
             friendly + " " + instance +
                 " acts on its own, as started by the program: " + std::string(c->runs));
      }
      if (!svc.instances.empty()) use_adapter(c->runs);
    }
  }

  // Inputs, outputs and variables -----------------------------------------------------
  void declare_interface(json& d) {
    json inputs = json::object(), outputs = json::object(), variables = json::object();
    for (const auto& a : activity_.actions) {
      if (a.is_start) continue;
      if (activity_.is_root && !has_content(a)) continue;
      inputs[a.name] = {{"type", a.request.empty() ? "any" : record_type(a.request)},
                        {"doc", "VPL action " + a.name}};
      for (const auto& r : a.responses) {
        outputs[a.name] = {{"type", r.fields.empty() ? "any" : record_type(r.fields)},
                           {"doc", "the response of " + a.name}};
      }
    }
    for (const auto& n : activity_.notifications) {
      outputs[n.name] = {{"type", n.fields.empty() ? "any" : record_type(n.fields)},
                         {"doc", "VPL notification " + n.name}};
    }
    for (const auto& f : activity_.state) {
      std::string t = formica_type(f.clr_type);
      if (t.empty()) t = "number";
      variables[f.name] = {{"type", t}, {"initial", json::parse(zero_of(t))}};
    }
    if (!inputs.empty()) d["inputs"] = inputs;
    if (!outputs.empty()) d["outputs"] = outputs;
    if (!variables.empty()) d["variables"] = variables;
  }

  static bool has_content(const Action& a) {
    for (const auto& n : a.body.nodes) {
      if (n.kind != "Reply") return true;
    }
    return !a.body.subscriptions.empty();
  }

  // One action -------------------------------------------------------------------------
  void translate_action(const Action& action) {
    action_ = &action;
    std::string request = action.path + ".request";
    if (action.is_start) {
      if (connected_from(request)) {
        std::string id =
            b_.add("start", "flow.start", json::object(), "VPL: the start of the program", {});
        b_.sources[request].push_back(id + ".out");
      }
    } else if (activity_.is_root && !has_content(action)) {
      return;
    } else {
      b_.sources[request].push_back("inputs." + action.name);
    }
    fold_transformations(body_of(action));
    find_fresh(body_of(action));
    for (const auto& n : body_of(action).nodes) {
      if (!consumed_.count(n.path)) translate_node(n);
    }
    for (const auto& s : body_of(action).subscriptions) translate_subscription(s);
  }

  // A body's nodes by path and its connections by their ends, made once per body (a body
  // does not change once body_of made it), so that no look-up scans the body.
  struct BodyIndex {
    std::unordered_map<std::string, const Node*> node;
    std::unordered_map<std::string, std::vector<const Connection*>> into, out_of;
  };
  mutable std::map<const Body*, BodyIndex> indexes_;
  const BodyIndex& index_of(const Body& body) const {
    auto [it, fresh] = indexes_.try_emplace(&body);
    if (fresh) {
      for (const auto& n : body.nodes) it->second.node.try_emplace(n.path, &n);
      for (const auto& c : body.connections) {
        it->second.into[c.to].push_back(&c);
        it->second.out_of[c.from].push_back(&c);
      }
    }
    return it->second;
  }
  static inline const std::vector<const Connection*> kNoConnections;
  const std::vector<const Connection*>& connections_into(const std::string& pin) const {
    const auto& into = index_of(body_of(*action_)).into;
    auto it = into.find(pin);
    return it == into.end() ? kNoConnections : it->second;
  }
  const std::vector<const Connection*>& connections_from(const std::string& pin) const {
    const auto& out_of = index_of(body_of(*action_)).out_of;
    auto it = out_of.find(pin);
    return it == out_of.end() ? kNoConnections : it->second;
  }

  bool connected_to(const std::string& pin) const { return !connections_into(pin).empty(); }
  bool connected_from(const std::string& pin) const { return !connections_from(pin).empty(); }

  const Node* node_at(const Body& body, const std::string& path) const {
    const auto& nodes = index_of(body).node;
    auto it = nodes.find(path);
    return it == nodes.end() ? nullptr : it->second;
  }
  const Connection* connection_to(const Body& body, const std::string& to) const {
    const auto& into = index_of(body).into;
    auto it = into.find(to);
    return it == into.end() ? nullptr : it->second.front();
  }

  // A request's transformation: a NoOp feeding one Calculate per field into a Join whose
  // record goes to an Invoke, Reply or Notify. Folded into the target: its entry (the
  // NoOp's sink) and the field expressions.
  struct Request {
    std::string entry;
    std::vector<std::pair<std::string, std::string>> fields;
    bool folded = false;
    std::string noop;  // the transformation's NoOp, whose message the fields read
  };
  std::map<std::string, Request> requests_;  // by target node path

  void fold_transformations(const Body& body) {
    for (const auto& t : body.nodes) {
      if (t.kind != "Invoke" && t.kind != "Reply" && t.kind != "Notify" &&
          !is_list_functions_kind(t.kind))
        continue;
      std::string in = t.path + (t.kind == "Invoke" ? ".in" : ".sink");
      Request r{in, {}, false};
      const Connection* c = connection_to(body, in);
      const Node* join = c ? node_at(body, parent(c->from)) : nullptr;
      // The request's own snippet holds its transformation (Markers/Skip marks most of them).
      bool own = join && join->path.rfind(parent(parent(t.path)) + ".", 0) == 0;
      if (join && join->kind == "Join" && (join->skip || own)) try_fold(body, *join, r);
      requests_[t.path] = r;
    }
  }

  void try_fold(const Body& body, const Node& join, Request& r) {
    std::string noop;
    std::vector<std::pair<std::string, std::string>> fields;
    std::vector<std::string> parts{join.path};
    for (const auto& field : join.inputs) {
      const Connection* c = connection_to(body, join.path + "." + field + ".sink");
      const Node* calc = c ? node_at(body, parent(c->from)) : nullptr;
      if (!calc || calc->kind != "Calculate") return;
      const Connection* in = connection_to(body, calc->path + ".sink");
      const Node* n = in ? node_at(body, parent(in->from)) : nullptr;
      if (!n || n->kind != "NoOp" || (!noop.empty() && n->path != noop)) return;
      noop = n->path;
      fields.emplace_back(field, calc->expression);
      parts.push_back(calc->path);
    }
    if (noop.empty()) return;
    parts.push_back(noop);
    for (const auto& p : parts) consumed_.insert(p);
    r = {noop + ".sink", std::move(fields), true, noop};
  }

  // Nodes ------------------------------------------------------------------------------
  void translate_node(const Node& n) {
    const Box* box = box_of(n.path);
    auto pos = box ? at(*box) : std::nullopt;
    std::string origin = "VPL " + n.kind + " '" + n.name + "'";
    if (ListNode list = list_node(n, box); list != ListNode::None) {
      return list == ListNode::Create ? translate_list(n, box, pos)
                                      : translate_list_function(n, box, pos);
    }
    if (n.kind == "Calculate") {
      bool data = box && box->view_kind == "Create" && program_.boxes.count(n.path);
      auto literal = data ? data_literal(n.expression, box->create_type) : std::nullopt;
      if (literal) {
        std::string id = b_.add("data", "flow.data", {{"value", *literal}},
                                "VPL Data '" + n.expression + "'", pos);
        b_.sinks[n.path + ".sink"].push_back(id + ".trigger");
        b_.sources[n.path + ".source"].push_back(id + ".out");
        return;
      }
      std::string id =
          b_.add("calculate", "flow.calculate", {{"expression", rewrite(n.expression, n.path)}},
                 "VPL Calculate '" + n.expression + "'", pos);
      pins(n, id, "in", "out");
    } else if (n.kind == "NoOp") {
      std::string id = b_.add("noop", "flow.noop", json::object(), origin, pos);
      pins(n, id, "in", "out");
    } else if (n.kind == "Choice") {
      translate_choice(n, pos);
    } else if (n.kind == "Join") {
      translate_join(n, origin, pos);
    } else if (n.kind == "Merge") {
      translate_merge(n, pos);
    } else if (n.kind == "Set" || n.kind == "Get") {
      translate_variable(n, pos);
    } else if (n.kind == "Reply" || n.kind == "Notify") {
      translate_answer(n, pos);
    } else if (n.kind == "Invoke") {
      translate_invoke(n);
    } else {
      diags_.add("W310", SourceRef::fixed(xml_loc(xml_, n.xml)),
                 "VPL node '" + n.name + "' of kind " + n.kind + " is not imported");
      note("dropped", n.name, "node of kind " + n.kind + " not imported");
    }
  }

  // List and List Functions ---------------------------------------------------------------
  enum class ListNode { None, Create, Function };

  // Which of VPL's list activities a node is, in any form the editor may have saved it: a
  // node of its own kind, a Calculate in a List box (as Data is a Calculate in a Create
  // box), a Data of a list type, or a call of a list service's operation.
  ListNode list_node(const Node& n, const Box* box) const {
    if (is_list_kind(n.kind)) return ListNode::Create;
    if (is_list_functions_kind(n.kind)) return ListNode::Function;
    if (n.kind == "Invoke") {
      std::string where = lower(n.contract + " " + n.peer + " " + n.name);
      bool list = n.action.empty() && where.find("list") != std::string::npos;
      return list && find_list_function(n.operation) ? ListNode::Function : ListNode::None;
    }
    if (n.kind != "Calculate" || !box || !program_.boxes.count(n.path)) return ListNode::None;
    if (is_list_kind(box->kind) || is_list_kind(box->view_kind)) return ListNode::Create;
    if (is_list_functions_kind(box->kind) || is_list_functions_kind(box->view_kind))
      return ListNode::Function;
    bool data = box->view_kind == "Create";
    if (data && formica_type(box->create_type).rfind("list<", 0) == 0) return ListNode::Create;
    return ListNode::None;
  }

  // List: a flow.calculate making an empty list of the item type, list<number>().
  void translate_list(const Node& n, const Box* box, std::optional<std::pair<double, double>> pos) {
    std::string clr = !n.item_type.empty() ? n.item_type : box ? box->create_type : "";
    std::string type = list_type_of(clr);
    if (type.empty()) {
      type = "list<any>";
      note("semantics", n.name,
           "the List's item type '" + clr + "' is no Formica type: its items are of any type");
    }
    std::string id = b_.add("list", "flow.calculate", {{"expression", type + "()"}},
                            "VPL List of " + (clr.empty() ? std::string("items") : clr), pos);
    pins(n, id, "in", "out");
    if (connected_to(n.path + ".sink")) return;
    // Like a Data, a List with no connection in makes its list once, at start.
    std::string start = b_.add("list_start", "flow.start", json::object(),
                               "VPL: the List " + n.name + " makes its list at start", {});
    b_.direct.emplace_back(start + ".out", id + ".in");
  }

  // List Functions: a flow.calculate of the function, its inputs the request's fields as
  // VPL named them (append(List, Item)), or the fields of the Join that feeds it.
  void translate_list_function(const Node& n, const Box* box,
                               std::optional<std::pair<double, double>> pos) {
    bool invoke = n.kind == "Invoke";
    std::string fn = invoke ? n.operation : n.function;
    if (fn.empty() && box) fn = !box->function.empty() ? box->function : box->view_kind;
    const ListFunctionMap* m = find_list_function(fn);
    if (!m) {
      diags_.add("W310", SourceRef::fixed(xml_loc(xml_, n.xml)),
                 "VPL List Functions '" + n.name + "' uses the function '" + fn +
                     "', which is not imported",
                 "the functions are Append, Insert, Remove, Concatenate, Reverse, Sort, Clear, "
                 "Count and GetItem");
      note("dropped", n.name, "List Functions of the function '" + fn + "' not imported");
      return;
    }
    const Request& r = requests_[n.path];
    std::string entry = !r.entry.empty() ? r.entry : n.path + (invoke ? ".in" : ".sink");
    std::vector<std::pair<std::string, std::string>> inputs;
    if (r.folded) {
      for (const auto& [f, x] : r.fields)
        inputs.emplace_back(f, x == "null" ? "" : rewrite(x, r.noop));
    } else if (const Connection* c = connection_to(body_of(*action_), entry)) {
      const Node* join = node_of_pin(body_of(*action_), c->from);
      if (join && join->kind == "Join") {
        for (const auto& name : join->inputs) inputs.emplace_back(name, "value." + name);
      }
    }
    std::string id =
        b_.add("list_" + snake(m->names.front()), "flow.calculate",
               {{"expression", list_expression(*m, inputs)}}, "VPL List Functions: " + fn, pos);
    b_.sinks[entry].push_back(id + ".in");
    if (!invoke) return b_.sources[n.path + ".source"].push_back(id + ".out");
    for (size_t i = 0; i < n.responses.size(); ++i) {
      bool fault = i < n.response_types.size() && n.response_types[i] == "Fault";
      b_.sources[n.path + "." + n.response_choice + "." + n.responses[i]].push_back(
          id + (fault ? ".error" : ".out"));
    }
  }

  void pins(const Node& n, const std::string& id, const std::string& in, const std::string& out) {
    b_.sinks[n.path + ".sink"].push_back(id + "." + in);
    b_.sources[n.path + ".source"].push_back(id + "." + out);
  }

  void translate_choice(const Node& n, std::optional<std::pair<double, double>> pos) {
    std::vector<const Node::Condition*> tests;
    const Node::Condition* otherwise = nullptr;
    for (const auto& c : n.conditions) {
      if (c.is_else) {
        otherwise = &c;
      } else {
        tests.push_back(&c);
      }
    }
    json condition;
    if (tests.size() == 1) {
      condition = rewrite(tests[0]->test, n.path);
    } else {
      condition = json::array();
      for (const auto* t : tests) condition.push_back(rewrite(t->test, n.path));
    }
    std::string id =
        b_.add("if", "flow.if", {{"condition", condition}}, "VPL If '" + n.name + "'", pos);
    b_.sinks[n.path + ".sink"].push_back(id + ".in");
    for (size_t i = 0; i < tests.size(); ++i) {
      std::string port = tests.size() == 1 ? "then" : "case" + std::to_string(i + 1);
      b_.sources[n.path + "." + tests[i]->name + ".source"].push_back(id + "." + port);
    }
    if (otherwise) b_.sources[n.path + "." + otherwise->name + ".source"].push_back(id + ".else");
  }

  // A VPL handler goes on across a call's response, so a Join may wait for a message that
  // comes back from a call (a later wave in Formica) and one sent before it. flow.join
  // completes within one wave only; then a flow.latest keeps the early message and sends
  // the record when the call's answer arrives (its trigger).
  void translate_join(const Node& n, const std::string& origin,
                      std::optional<std::pair<double, double>> pos) {
    json inputs = json::array();
    for (const auto& i : n.inputs) inputs.push_back(i);
    std::vector<std::string> late;
    for (const auto& i : n.inputs) {
      for (const Connection* c : connections_into(n.path + "." + i + ".sink")) {
        const Node* p = node_of_pin(body_of(*action_), c->from);
        if (p && p->kind == "Invoke" && c->from.find(".iftype.") != std::string::npos)
          late.push_back(i);
      }
    }
    bool across = !late.empty() && late.size() < n.inputs.size();
    std::string id = b_.add("join", across ? "flow.latest" : "flow.join", {{"inputs", inputs}},
                            across ? origin + ", completed by the answer of a call" : origin, pos);
    for (const auto& i : n.inputs) {
      b_.sinks[n.path + "." + i + ".sink"].push_back(id + "." + i);
      bool is_late = std::find(late.begin(), late.end(), i) != late.end();
      if (across && is_late) b_.sinks[n.path + "." + i + ".sink"].push_back(id + ".trigger");
    }
    b_.sources[n.path + ".source"].push_back(id + ".out");
    if (across) {
      note("semantics", id,
           "the Join waits for the answer of a call and a message sent before it: in VPL one "
           "handler, in Formica two waves; imported as flow.latest, sent when the answer comes");
    }
  }

  void translate_merge(const Node& n, std::optional<std::pair<double, double>> pos) {
    int count = std::max<int>(2, static_cast<int>(n.inputs.size()));
    // A Merge whose messages only make services read (a Get) may merge messages of
    // different types, as VPL let it; flow.latest takes any types where flow.merge cannot.
    bool reads = only_reads(n);
    json params = {{"inputs", count}};
    if (reads) {
      params["inputs"] = json::array();
      for (int i = 0; i < count; ++i) params["inputs"].push_back("in" + std::to_string(i + 1));
    }
    std::string id =
        b_.add("merge", reads ? "flow.latest" : "flow.merge", params,
               reads ? "VPL Merge of messages that only make a service read" : "VPL Merge", pos);
    for (size_t i = 0; i < n.inputs.size(); ++i) {
      b_.sinks[n.path + "." + n.inputs[i]].push_back(id + ".in" + std::to_string(i + 1));
    }
    b_.sources[n.path + ".source"].push_back(id + ".out");
  }

  bool only_reads(const Node& merge) const {
    const auto& out = connections_from(merge.path + ".source");
    for (const Connection* c : out) {
      const Node* t = node_of_pin(body_of(*action_), c->to);
      const ServiceOperation* op = t && t->kind == "Invoke" ? operation_of(*t) : nullptr;
      if (!op || op->trigger != "read" || !c->to.ends_with(".in")) return false;
    }
    return !out.empty();
  }

  const ServiceOperation* operation_of(const Node& n) const {
    const Service* s = program_.service(first_part_after_program(n.peer));
    return find_operation(s ? s->contract : n.contract, n.operation, false);
  }

  // Set stores and passes its value on; what follows it reads the new value (VPL runs it
  // after the store), so the value goes on in the next microstep, once the store landed.
  void translate_variable(const Node& n, std::optional<std::pair<double, double>> pos) {
    std::string var = last_part(n.field);
    std::string prefix = (n.kind == "Set" ? "set_" : "get_") + snake(var);
    if (n.kind == "Get") {
      // VPL's Get answers with a record holding the variable: `center.Center`.
      std::string id = b_.add(prefix, "flow.calculate",
                              {{"expression", rewrite("{" + var + ": state." + var + "}", n.path)}},
                              "VPL Variable Get " + var, pos);
      return pins(n, id, "in", "out");
    }
    std::string id =
        b_.add(prefix, "flow.variable", {{"name", var}}, "VPL Variable " + n.kind + " " + var, pos);
    b_.sinks[n.path + ".sink"].push_back(id + ".set");
    if (!connected_from(n.path + ".source")) return;
    // VPL's Set passes on, like Get answers, a record holding the variable (`center.Center`);
    // what reads the variable downstream reads it from that record (find_fresh).
    std::string record = b_.add_near(id, 40, 50, prefix + "_value", "flow.calculate",
                                     {{"expression", "{" + var + ": value}"}},
                                     "VPL's Set passes on {" + var + ": the value}");
    b_.sinks[n.path + ".sink"].push_back(record + ".in");
    b_.sources[n.path + ".source"].push_back(record + ".out");
  }

  // Reply and Notify: the response or notification record, built from its fields.
  void translate_answer(const Node& n, std::optional<std::pair<double, double>> pos) {
    std::string name = last_part(n.target);
    bool reply = n.kind == "Reply";
    // The start handler's Reply answers nobody; an answer nothing reaches never runs.
    if ((reply && action_->is_start) || !connected_to(requests_[n.path].entry)) return;
    if (reply) name = action_->name;
    std::string id =
        b_.add(reply ? "reply" : "notify", reply ? "flow.reply" : "flow.notify", {{"output", name}},
               reply ? "VPL Reply of " + name : "VPL Notify " + name, pos);
    const Request& r = requests_[n.path];
    if (!r.folded || r.fields.empty()) return b_.sinks[r.entry].push_back(id + ".in");
    std::string calc = request_calculate(r, id);
    b_.sinks[r.entry].push_back(calc + ".in");
    b_.direct.emplace_back(calc + ".out", id + ".in");
  }

  // A Calculate building a record of the request's fields; returns its id.
  std::string request_calculate(const Request& r, const std::string& for_id) {
    std::string e = "{";
    for (const auto& [f, x] : r.fields) {
      e += (e.size() > 1 ? ", " : "") + f + ": " + (x == "null" ? "0.0" : rewrite(x, r.noop));
    }
    e += "}";
    return b_.add_near(for_id, -120, 0, for_id + "_request", "flow.calculate", {{"expression", e}},
                       "the request of " + for_id + " (VPL's data connection)");
  }

  // Invoke: a service operation or a custom activity's action.
  void translate_invoke(const Node& n) {
    if (!n.action.empty()) return translate_activity_call(n);
    std::string service = first_part_after_program(n.peer);
    const Service* s = program_.service(service);
    std::string contract = s ? s->contract : n.contract;
    if (std::find(out_.contracts.begin(), out_.contracts.end(), contract) == out_.contracts.end())
      out_.contracts.push_back(contract);
    if (auto* c = find_contract(contract); c && c->robot) out_.drives_robot = true;
    const ServiceOperation* op = find_operation(contract, n.operation, false);
    std::string use = parent(parent(n.path));
    auto pos = at_path(n.path, 0, offset_in_box(use, n.path));
    std::string friendly = s && !s->friendly_name.empty() ? s->friendly_name : service;
    if (!op) return unsupported(n, friendly, contract, pos, contract_note(contract));
    auto declared = declared_params(*op, s, n.peer);
    if (!declared) {
      return unsupported(n, friendly, contract, pos,
                         "the declaration of " + last_part(n.peer) +
                             " does not say which wheel the motor drives (its port, MotorB the "
                             "right or MotorC the left, or a name with Left or Right)");
    }
    std::string origin = "VPL " + friendly + " (" + last_part(n.peer) + "): " + n.operation +
                         (op->doc.empty() ? "" : "; " + std::string(op->doc));
    const Request& r = requests_[n.path];
    std::string id = b_.add(snake(n.operation), std::string(op->block),
                            operation_params(*op, *declared, r), origin, pos);
    wire_request(*op, r, id);
    answer(n, *op, id);
    if (op->block.rfind("vpl/", 0) == 0) use_adapter(op->block);
  }

  // Several calls in one service box (one __use__ snippet) go one below the other, in the
  // order they first appear.
  std::map<std::string, int> box_slots_, box_calls_;
  double offset_in_box(const std::string& use, const std::string& path) {
    auto [it, fresh] = box_slots_.try_emplace(use + "|" + path, 0);
    if (fresh) it->second = box_calls_[use]++;
    return 70.0 * it->second;
  }

  std::string first_part_after_program(const std::string& peer) const {
    size_t a = peer.find('.');
    if (a == std::string::npos) return peer;
    size_t b = peer.find('.', a + 1);
    return peer.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  }

  static std::string contract_note(const std::string& contract) {
    const auto* c = find_contract(contract);
    return c ? std::string(c->note) : std::string();
  }

  // The operation's params with each "${@key}" replaced by what the service's declaration
  // says (services.h, declared_setting); nullopt when it says nothing.
  static std::optional<std::string> declared_params(const ServiceOperation& op, const Service* s,
                                                    const std::string& peer) {
    std::string text(op.params);
    std::ostringstream declaration;
    declaration << last_part(peer) << "\n";
    if (s) s->xml.print(declaration);
    for (size_t p = text.find("${@"); p != std::string::npos; p = text.find("${@")) {
      size_t end = text.find('}', p);
      std::string value = declared_setting(text.substr(p + 3, end - p - 3), declaration.str());
      if (value.empty()) return std::nullopt;
      text.replace(p, end - p + 1, value);
    }
    return text;
  }

  json operation_params(const ServiceOperation& op, std::string text, const Request& r) {
    for (size_t p = text.find("${"); p != std::string::npos; p = text.find("${")) {
      size_t end = text.find('}', p);
      std::string spec = text.substr(p + 2, end - p - 2);
      std::string field = spec.substr(0, spec.find('/'));
      double scale = spec.find('/') == std::string::npos
                         ? 1.0
                         : std::strtod(spec.substr(spec.find('/') + 1).c_str(), nullptr);
      std::string value = "1.0";
      for (const auto& [f, x] : r.fields) {
        if (f != field) continue;
        if (auto lit = data_literal(x, "System.Double"); lit && lit->is_number()) {
          value = json(lit->get<double>() / scale).dump();
        } else {
          note("semantics", std::string(op.operation),
               field + " '" + x + "' is computed at run time; Formica's " + std::string(op.block) +
                   " takes a fixed value (1 s)");
        }
      }
      text.replace(p, end - p + 1, value);
    }
    return json::parse(text);
  }

  void wire_request(const ServiceOperation& op, const Request& r, const std::string& id) {
    if (!op.trigger.empty()) return b_.sinks[r.entry].push_back(id + "." + std::string(op.trigger));
    std::vector<std::pair<std::string, std::string>> ports;  // port, expression
    for (const auto& fp : op.fields) {
      std::string x = r.folded ? "" : "value." + std::string(fp.field);
      for (const auto& [f, e] : r.fields) {
        if (f == fp.field) x = e;
      }
      if (x.empty() || x == "null") x = std::string(fp.fallback);
      if (x.empty()) continue;
      x = rewrite(x, r.noop);
      if (!fp.scale.empty()) {
        x = std::string(fp.scale).replace(fp.scale.find('x'), 1, "(" + x + ")");
        // ${F}: another field's expression (1.0 when it is unset).
        for (size_t at = x.find("${"); at != std::string::npos; at = x.find("${")) {
          size_t end = x.find('}', at);
          std::string other = x.substr(at + 2, end - at - 2), e = "1.0";
          for (const auto& [f, fx] : r.fields) {
            if (f == other && fx != "null") e = rewrite(fx, r.noop);
          }
          if (!r.folded) e = "value." + other;
          x.replace(at, end - at + 1, "(" + e + ")");
        }
      }
      ports.emplace_back(std::string(fp.port), x);
    }
    if (ports.size() == 1 && ports[0].second == "value") {
      return b_.sinks[r.entry].push_back(id + "." + ports[0].first);
    }
    std::string e;
    if (ports.size() == 1) {
      e = ports[0].second;
    } else {
      for (const auto& [p, x] : ports) e += (e.empty() ? "{" : ", ") + p + ": " + x;
      e += "}";
    }
    std::string calc =
        b_.add_near(id, -130, 0, id + "_request", "flow.calculate", {{"expression", e}},
                    "the request of " + id + " (VPL's data connection)");
    b_.sinks[r.entry].push_back(calc + ".in");
    for (const auto& [port, x] : ports) {
      b_.direct.emplace_back(calc + ".out" + (ports.size() == 1 ? "" : "." + port),
                             id + "." + port);
    }
  }

  // The response pins of an Invoke: its block's output, in VPL's shape when it has one.
  void answer(const Node& n, const ServiceOperation& op, const std::string& id) {
    for (size_t i = 0; i < n.responses.size(); ++i) {
      std::string pin = n.path + "." + n.response_choice + "." + n.responses[i];
      if (!connected_from(pin)) continue;
      // A Fault pin is the block's error output: {block, code, message} as VPL's Detail.
      bool fault = i < n.response_types.size() && n.response_types[i] == "Fault";
      std::string from = id + "." + (fault ? std::string("error") : std::string(op.output));
      std::string shape_text = fault ? "{Detail: message, Code: code}" : std::string(op.shape);
      if (!shape_text.empty()) {
        std::string shape = b_.add_near(
            id, 130, 60.0 * static_cast<double>(i), id + (fault ? "_fault" : "_response"),
            "flow.calculate", {{"expression", shape_text}},
            (fault ? "the fault of " : "the response of ") + id + " as VPL saw it");
        b_.direct.emplace_back(from, shape + ".in");
        from = shape + ".out";
      }
      b_.sources[pin].push_back(from);
    }
  }

  void unsupported(const Node& n, const std::string& service, const std::string& contract,
                   std::optional<std::pair<double, double>> pos, const std::string& why = "") {
    json params = {{"service", service}, {"contract", contract}, {"operation", n.operation}};
    if (!why.empty()) params["note"] = why;
    std::string id =
        b_.add(snake(n.operation.empty() ? "unsupported" : n.operation), "vpl.unsupported", params,
               "VPL " + service + ": " + n.operation + " (no Formica equivalent)", pos);
    b_.sinks[requests_[n.path].entry].push_back(id + ".in");
    for (const auto& resp : n.responses) {
      b_.sources[n.path + "." + n.response_choice + "." + resp].push_back(id + ".out");
    }
    note("unsupported", id,
         service + " (" + contract + "): " + n.operation + (why.empty() ? "" : ": " + why));
  }

  void use_adapter(std::string_view name) {
    std::string file(name);
    for (const auto& d : out_.diagrams) {
      if (d.file == file) return;
    }
    if (const auto* a = find_adapter(name)) {
      TranslatedDiagram t{file, json::parse(a->text)};
      t.blocks = t.json["blocks"].size();
      t.wires = t.json["wires"].size();
      out_.diagrams.push_back(std::move(t));
    }
  }

  // A custom activity's action: a sub-diagram block, one per box and instance.
  void translate_activity_call(const Node& n) {
    std::string activity = first_part_after_program(n.action);
    std::string action = last_part(n.action);
    const Activity* callee = program_.activity(activity);
    if (!callee) {
      diags_.add(
          "E308", SourceRef::fixed(xml_loc(xml_, n.xml)),
          "'" + n.name + "' calls action '" + n.action + "' of an activity that does not exist",
          "the program's activities are its <Activity> elements");
      return;
    }
    const Request& r = requests_[n.path];
    if (callee == &activity_) return self_call(n, action, r);
    if (!activity_files_.count(activity)) {
      diags_.add("E308", SourceRef::fixed(xml_loc(xml_, n.xml)),
                 "'" + n.name + "' calls action '" + n.action +
                     "' of the program's root activity '" + activity +
                     "', which is no custom activity",
                 "only custom activities can be called; the root activity runs the program");
      return;
    }
    std::string use = parent(parent(n.path));
    std::string key = use + "|" + n.peer;
    std::string& id = activity_blocks_[key];
    if (id.empty()) {
      id = b_.add(snake(last_part(n.peer)), activity_files_.at(activity), json::object(),
                  "VPL custom activity " + last_part(n.peer) + " (" + activity + ")", at_path(use));
      instance_blocks_[n.peer].push_back(id);
      if (!callee->state.empty() && instance_blocks_[n.peer].size() == 2) {
        note("semantics", id,
             "the activity " + activity +
                 " keeps state and is used from several boxes: in "
                 "VPL they share one instance, in Formica each box has its own");
      }
    }
    const Action* a = nullptr;
    for (const auto& x : callee->actions) {
      if (x.name == action) a = &x;
    }
    wire_activity_request(r, a, id + "." + action);
    for (const auto& resp : n.responses) {
      b_.sources[n.path + "." + n.response_choice + "." + resp].push_back(id + "." + action);
    }
  }

  void wire_activity_request(const Request& r, const Action* a, const std::string& port) {
    if (!r.folded || !a || a->request.empty()) return b_.sinks[r.entry].push_back(port);
    Request full = r;
    full.fields.clear();
    for (const auto& f : a->request) {
      std::string x = zero_of(formica_type(f.clr_type));
      for (const auto& [name, e] : r.fields) {
        if (name == f.name && e != "null") x = e;
      }
      full.fields.emplace_back(f.name, x);
    }
    std::string calc = request_calculate(full, port.substr(0, port.find('.')));
    b_.sinks[r.entry].push_back(calc + ".in");
    b_.direct.emplace_back(calc + ".out", port);
  }

  // An activity calling its own action (VPL's recursion): the request goes round again, in
  // the next microstep, into the action's own entry.
  void self_call(const Node& n, const std::string& action, const Request& r) {
    std::string use = parent(parent(n.path));
    std::string id =
        b_.add("again", "flow.wait", {{"duration", 0.0}},
               "VPL recursion: " + action + " calls itself (next microstep)", at_path(use));
    const Action* a = nullptr;
    for (const auto& x : activity_.actions) {
      if (x.name == action) a = &x;
    }
    wire_activity_request(r, a, id + ".in");
    b_.sources[action_path(action) + ".request"].push_back(id + ".out");
    for (const auto& resp : n.responses) {
      if (connected_from(n.path + "." + n.response_choice + "." + resp)) {
        note("semantics", id,
             "the response of the recursive call of " + action +
                 " is used: Formica delivers it to the caller of the outermost call only");
        diags_.add("W311", SourceRef::fixed(xml_loc(xml_, n.xml)),
                   "the recursive call '" + n.name + "' of " + action +
                       " uses its response, which Formica does not deliver inside the activity",
                   "VPL's tail recursion (reply, then notify) imports as a loop");
      }
    }
  }

  std::string action_path(const std::string& action) const {
    for (const auto& a : activity_.actions) {
      if (a.name == action) return a.path;
    }
    return action;
  }

  // Subscriptions --------------------------------------------------------------------
  void translate_subscription(const Subscription& s) {
    std::string instance = first_part_after_program(s.peer);
    if (const Activity* a = program_.activity(instance)) {
      return subscribe_activity(s, *a);
    }
    const Service* svc = program_.service(instance);
    std::string contract = svc ? svc->contract : s.contract;
    if (std::find(out_.contracts.begin(), out_.contracts.end(), contract) == out_.contracts.end())
      out_.contracts.push_back(contract);
    if (auto* c = find_contract(contract); c && c->robot) out_.drives_robot = true;
    const ServiceOperation* op = find_operation(contract, s.notification, true);
    auto pos = at_path(s.path);
    std::string friendly = svc && !svc->friendly_name.empty() ? svc->friendly_name : instance;
    if (!op) {
      Node n;
      n.name = last_part(s.path);
      n.operation = s.notification;
      n.xml = s.xml;
      json params = {{"service", friendly}, {"contract", contract}, {"operation", s.notification}};
      std::string why = contract_note(contract);
      if (!why.empty()) params["note"] = why;
      std::string id = b_.add(
          snake(s.notification.empty() ? "notification" : s.notification), "vpl.unsupported",
          params,
          "VPL " + friendly + ": notification " + s.notification + " (no Formica equivalent)", pos);
      b_.sources[s.path].push_back(id + ".out");
      note("unsupported", id,
           friendly + " (" + contract + "): notification " + s.notification +
               (why.empty() ? "" : ": " + why));
      return;
    }
    std::string origin =
        "VPL " + friendly + " (" + last_part(s.peer) + "): notification " + s.notification;
    std::string id =
        b_.add(snake(s.notification), std::string(op->block), json::parse(op->params), origin, pos);
    std::string from = id + "." + std::string(op->output);
    if (!op->fed_by.type.empty()) pending_.push_back({id, op->fed_by});
    if (!op->shape.empty()) {
      std::string shape =
          b_.add_near(id, 130, 0, id + "_message", "flow.calculate",
                      {{"expression", std::string(op->shape)}}, "the notification as VPL saw it");
      b_.direct.emplace_back(from, shape + ".in");
      from = shape + ".out";
    }
    b_.sources[s.path].push_back(from);
    if (op->block.rfind("vpl/", 0) == 0) use_adapter(op->block);
  }

  void subscribe_activity(const Subscription& s, const Activity& a) {
    if (a.notifications.empty()) return;
    std::string name = a.notifications.front().name;
    if (a.notifications.size() > 1) {
      note("semantics", last_part(s.path),
           "a subscription to " + last_part(s.peer) + " takes its first notification, " + name);
    }
    pending_activity_.push_back({s.path, s.peer, name});
  }
  struct PendingActivity {
    std::string pin, peer, notification;
  };
  std::vector<PendingActivity> pending_activity_;

  void finish_subscriptions() {
    for (const auto& p : pending_activity_) {
      for (const auto& id : instance_blocks_[p.peer]) {
        b_.sources[p.pin].push_back(id + "." + p.notification);
      }
    }
    for (const auto& p : pending_) {
      // p.input is the merge standing for the notification: every block of the type feeds it.
      std::vector<std::string> feeders;
      for (const auto& [id, type] : b_.type_of) {
        if (type == p.fed_by.type || (!p.fed_by.type2.empty() && type == p.fed_by.type2))
          feeders.push_back(id + "." + std::string(p.fed_by.port));
      }
      std::sort(feeders.begin(), feeders.end());
      int k = 0;
      for (auto& blk : b_.blocks) {
        if (blk["id"] != p.input) continue;
        blk["params"] = {{"inputs", std::max<size_t>(2, feeders.size())}};
        blk["doc"] = std::string(blk["doc"]) + "; fed by every " + std::string(p.fed_by.type);
      }
      for (const auto& f : feeders)
        b_.direct.emplace_back(f, p.input + ".in" + std::to_string(++k));
      if (feeders.empty())
        note("semantics", p.input, "nothing in the diagram sends this notification");
    }
  }

  // Connections ------------------------------------------------------------------------
  // VPL loops by connecting a node back to one before it (usually into a Merge; the editor
  // warned "Loop detected"). Each message went round on its own; in a Formica wave a loop
  // is a cycle, so the connection that closes it carries the message into the next
  // microstep. Found by a depth-first walk in file order; calls that answer in a later wave
  // (timers, drive motions, dialogs) already break a loop.
  std::set<const Connection*> find_loops(const Body& body) const {
    std::map<std::string, std::vector<const Connection*>> out;
    for (const auto& c : body.connections) {
      const Node* f = node_of_pin(body, c.from);
      if (f && !answers_later(*f)) out[f->path].push_back(&c);
    }
    std::set<const Connection*> loops;
    std::map<std::string, int> colour;  // 0 new, 1 on the path, 2 done
    for (const auto& start : body.nodes) {
      if (colour[start.path]) continue;
      std::vector<std::pair<std::string, size_t>> stack{{start.path, 0}};
      colour[start.path] = 1;
      while (!stack.empty()) {
        auto& [path, next] = stack.back();
        const auto& edges = out[path];
        if (next == edges.size()) {
          colour[path] = 2;
          stack.pop_back();
          continue;
        }
        const Connection* c = edges[next++];
        const Node* t = node_of_pin(body, c->to);
        if (!t) continue;
        if (colour[t->path] == 1) {
          loops.insert(c);
        } else if (colour[t->path] == 0) {
          colour[t->path] = 1;
          stack.emplace_back(t->path, 0);
        }
      }
    }
    return loops;
  }

  bool answers_later(const Node& n) const {
    if (n.kind != "Invoke" || !n.action.empty()) return false;
    const ServiceOperation* op = operation_of(n);
    if (!op) return false;
    static const std::set<std::string_view> later = {
        "flow.wait", "flow.timer", "actuator.drive_distance", "actuator.rotate_degrees", "ui.alert",
        "ui.prompt", "ui.say"};
    return later.count(op->block) > 0;
  }

  void connect(const Body& body) {
    auto loops = find_loops(body);
    for (const auto& c : body.connections) {
      auto from = b_.sources.find(c.from);
      auto to = b_.sinks.find(c.to);
      if (from == b_.sources.end() || to == b_.sinks.end()) {
        if (folded_inside(c)) continue;
        diags_.add("W310", SourceRef::fixed(xml_loc(xml_, c.xml)),
                   "connection from '" + c.from + "' to '" + c.to +
                       "' names a pin the importer "
                       "does not know; it is left out");
        note("dropped", last_part(parent(c.to)), "connection " + c.from + " -> " + c.to);
        continue;
      }
      std::vector<std::string> srcs = from->second;
      if (loops.count(&c)) srcs = {loop_back(srcs, to->second.front())};
      for (const auto& dst : to->second) {
        for (const auto& src : srcs) b_.feed(dst, src);
      }
    }
  }

  // A flow.wait of 0 s on the connection that closes a loop; returns its output.
  std::string loop_back(const std::vector<std::string>& srcs, const std::string& dst) {
    std::string blk = dst.substr(0, dst.find('.'));
    std::string id = b_.add_near(blk, -50, -50, "loop", "flow.wait", {{"duration", 0.0}},
                                 "VPL: this connection closes a loop; each message goes round in "
                                 "the next microstep");
    for (const auto& src : srcs) b_.feed(id + ".in", src);
    return id + ".out";
  }

  bool folded_inside(const Connection& c) const {
    return consumed_.count(parent(c.from)) || consumed_.count(parent(c.to)) ||
           c.to.ends_with(".iftype.sink");
  }

  // Every input with one source is a wire; with several (VPL let any number of connections
  // end at a pin, each message running on), a Merge gathers them first.
  json make_wires() {
    json wires = json::array();
    for (const auto& [from, to] : b_.direct) wires.push_back({{"from", from}, {"to", to}});
    for (const auto& input : b_.feed_order) {
      const auto& srcs = b_.feeds[input];
      if (srcs.size() == 1) {
        wires.push_back({{"from", srcs[0]}, {"to", input}});
        continue;
      }
      std::string blk = input.substr(0, input.find('.'));
      std::string merge = b_.add_near(blk, -60, 40, "merge", "flow.merge",
                                      {{"inputs", std::min<size_t>(64, srcs.size())}},
                                      "VPL: several connections end at " + input);
      for (size_t i = 0; i < srcs.size() && i < 64; ++i) {
        wires.push_back({{"from", srcs[i]}, {"to", merge + ".in" + std::to_string(i + 1)}});
      }
      wires.push_back({{"from", merge + ".out"}, {"to", input}});
    }
    return wires;
  }
};

// The call graph of custom activities: E309 for a cycle through two or more of them.
bool check_cycles(const Program& program, const XmlFile& xml, Diagnostics& diags) {
  std::map<std::string, std::set<std::string>> calls;
  std::map<std::string, pugi::xml_node> where;
  for (const auto& a : program.activities) {
    for (const auto& action : a.actions) {
      for (const auto& n : action.body.nodes) {
        if (n.kind != "Invoke" || n.action.empty()) continue;
        size_t p = n.action.find('.');
        std::string callee = n.action.substr(p + 1, n.action.find('.', p + 1) - p - 1);
        if (callee != a.name) calls[a.name].insert(callee);
        where[a.name] = n.xml;
      }
    }
  }
  enum { White, Grey, Black };
  std::map<std::string, int> colour;
  bool ok = true;
  // Depth first without recursion (a hostile file can chain any number of activities): the
  // stack is the path, each entry an activity and the next of its callees to visit.
  for (const auto& a : program.activities) {
    if (colour[a.name] != White) continue;
    std::vector<std::pair<std::string, std::set<std::string>::const_iterator>> path;
    colour[a.name] = Grey;
    path.emplace_back(a.name, calls[a.name].cbegin());
    while (!path.empty()) {
      std::string at = path.back().first;
      auto& next = path.back().second;
      if (next == calls[at].cend()) {
        colour[at] = Black;
        path.pop_back();
        continue;
      }
      std::string c = *next++;
      if (colour[c] == Grey) {
        std::string cycle;
        auto it =
            std::find_if(path.begin(), path.end(), [&](const auto& p) { return p.first == c; });
        for (; it != path.end(); ++it) cycle += it->first + " -> ";
        diags.add("E309", SourceRef::fixed(xml_loc(xml, where[at])),
                  "custom activities call each other in a cycle: " + cycle + c,
                  "an activity may call itself (recursion); a cycle through others cannot be "
                  "flattened into sub-diagrams");
        ok = false;
      } else if (colour[c] == White) {
        colour[c] = Grey;
        path.emplace_back(c, calls[c].cbegin());
      }
    }
  }
  return ok;
}

std::string file_stem(const Activity& a) {
  std::string base = a.instances.size() == 1 && !a.instances[0].empty() ? a.instances[0] : a.name;
  std::string s;
  for (char c : base) s += is_ident(c) ? c : '_';
  return s;
}

}  // namespace

Translation translate(const Program& program, const XmlFile& xml, const std::string& name,
                      Diagnostics& diags) {
  Translation out;
  if (!check_cycles(program, xml, diags)) return out;
  std::map<std::string, std::string> files;  // activity -> sub-diagram type
  std::set<std::string> used{name};
  for (const auto& a : program.activities) {
    if (a.is_root) continue;
    std::string stem = file_stem(a);
    while (!used.insert(stem).second) stem += "_";
    files[a.name] = stem;
  }
  const Activity* root = nullptr;
  for (const auto& a : program.activities) {
    if (a.is_root && !root) root = &a;
  }
  if (!root) root = &program.activities.front();
  // The adapters are added as they are used; the root goes first, then the activities.
  std::vector<TranslatedDiagram> own;
  own.push_back(
      DiagramTranslator(program, *root, xml, out, diags, files).run(name, name + ".diagram.json"));
  for (const auto& a : program.activities) {
    if (&a == root) continue;
    std::string stem = files.count(a.name) ? files[a.name] : a.name;
    own.push_back(
        DiagramTranslator(program, a, xml, out, diags, files).run(stem, stem + ".diagram.json"));
  }
  out.diagrams.insert(out.diagrams.begin(), std::make_move_iterator(own.begin()),
                      std::make_move_iterator(own.end()));
  return out;
}

std::string rewrite_expression(std::string_view e, const std::vector<std::string>& state_names,
                               const std::vector<std::string>& fresh) {
  auto is_fresh = [&](const std::string& name) {
    return std::find(fresh.begin(), fresh.end(), name) != fresh.end();
  };
  std::string out;
  for (size_t i = 0; i < e.size();) {
    char c = e[i];
    if (c == '"' || (c == '@' && i + 1 < e.size() && e[i + 1] == '"')) {
      size_t j = i + (c == '@' ? 2 : 1);
      bool verbatim = c == '@';
      while (j < e.size()) {
        if (!verbatim && e[j] == '\\') {
          j += 2;
        } else if (e[j] == '"') {
          if (verbatim && j + 1 < e.size() && e[j + 1] == '"') {
            j += 2;
          } else {
            ++j;
            break;
          }
        } else {
          ++j;
        }
      }
      out += e.substr(i, j - i);
      i = j;
      continue;
    }
    if (!is_ident_start(c)) {
      out += c;
      ++i;
      continue;
    }
    size_t j = i;
    while (j < e.size() &&
           (is_ident(e[j]) || (e[j] == '.' && j + 1 < e.size() && is_ident_start(e[j + 1]))))
      ++j;
    std::string word(e.substr(i, j - i));
    bool member = !out.empty() && out.back() == '.';
    std::string head = word.substr(0, word.find('.'));
    bool replaced = false;
    for (const auto& [k, v] : enum_constants()) {
      if (word == k) {
        out += v;
        replaced = true;
      }
    }
    if (!replaced) {
      bool is_state =
          !member && std::find(state_names.begin(), state_names.end(), head) != state_names.end();
      size_t k = j;
      while (k < e.size() && e[k] == ' ') ++k;
      bool call = k < e.size() && e[k] == '(';
      // A record literal's field name ({D: ...}) is no variable.
      size_t before = out.find_last_not_of(' ');
      bool key = k < e.size() && e[k] == ':' && before != std::string::npos &&
                 (out[before] == '{' || out[before] == ',');
      if (key) is_state = false;
      std::string rest = word.substr(head.size());  // ".Member" or ""
      if (head == "state" && !member && rest.size() > 1) {
        std::string var = rest.substr(1, rest.find('.', 1) - 1);
        out += (is_fresh(var) ? "value" : "state") + rest;
      } else if (is_state && !call) {
        out += (is_fresh(head) ? "value." : "state.") + word;
      } else {
        out += word;
      }
    }
    i = j;
  }
  return out;
}

std::string formica_type(std::string_view clr) {
  // The list wrappers unwrapped in a loop, at most kMaxLists deep: a hostile file's type
  // name of a million "[]" is no type, not a million nested calls.
  constexpr int kMaxLists = 16;
  constexpr std::string_view kList = "System.Collections.Generic.List`1[[";
  int lists = 0;
  for (;; ++lists) {
    if (lists > kMaxLists) return "";
    if (clr.ends_with("[]")) {
      clr.remove_suffix(2);
    } else if (clr.starts_with(kList)) {
      clr = clr.substr(kList.size(), clr.find(',') - kList.size());
    } else {
      break;
    }
  }
  std::string t(clr);
  static const std::map<std::string, std::string> names = {
      {"bool", "bool"},        {"System.Boolean", "bool"},
      {"int", "int"},          {"System.Int32", "int"},
      {"System.Int64", "int"}, {"long", "int"},
      {"System.Int16", "int"}, {"short", "int"},
      {"byte", "int"},         {"System.Byte", "int"},
      {"uint", "int"},         {"System.UInt32", "int"},
      {"double", "number"},    {"System.Double", "number"},
      {"float", "number"},     {"System.Single", "number"},
      {"decimal", "number"},   {"System.Decimal", "number"},
      {"string", "string"},    {"System.String", "string"},
  };
  auto it = names.find(t);
  if (it == names.end()) return "";
  std::string out;
  for (int i = 0; i < lists; ++i) out += "list<";
  out += it->second;
  return out + std::string(static_cast<size_t>(lists), '>');
}

}  // namespace formica::vpl
