#include "engine/compile/diagram_view.h"

#include "engine/compile/diagram_walk.h"
#include "engine/compile/wire_probe.h"
#include "engine/load/loader.h"

namespace formica {

namespace {

using json = nlohmann::ordered_json;

json ports_json(const std::vector<PortInfo>& ports) {
  json a = json::array();
  for (const auto& p : ports) a.push_back(json{{"name", p.name}, {"type", p.type.short_str()}});
  return a;
}

json decls_json(const std::vector<DeclSpec>& decls) {
  json a = json::array();
  for (const auto& d : decls) {
    a.push_back(json{{"name", d.name}, {"type", d.type.short_str()}, {"doc", d.doc}});
  }
  return a;
}

json params_json(const BlockSpec& b) {
  json o = json::object();
  for (const auto& p : b.params) {
    o[p.name] = p.is_reference() ? json("$" + p.reference) : value_to_json(p.literal);
  }
  return o;
}

class ViewWriter {
 public:
  ViewWriter(const BlockRegistry& registry, const Schedule* schedule)
      : walk_(registry, schedule, true, notes_) {}

  json root(const DiagramSpec& spec) {
    walk_.begin(spec);
    walk::Scope scope{spec, "", 0, {}};
    return diagram(scope);
  }

 private:
  json diagram(walk::Scope& scope);
  json block(walk::Scope& scope, const walk::Local& l);
  json wire(const walk::Scope& scope, const WireSpec& w) const;

  std::vector<std::string> notes_;
  walk::DiagramWalk walk_;
};

json ViewWriter::diagram(walk::Scope& scope) {
  walk_.enter(scope);
  const DiagramSpec& spec = scope.spec;
  json v{{"name", spec.name},
         {"file", spec.file},
         {"doc", spec.doc},
         {"inputs", decls_json(spec.inputs)},
         {"outputs", decls_json(spec.outputs)}};
  json blocks = json::array();
  for (const auto& b : spec.blocks) blocks.push_back(block(scope, scope.blocks.at(b.id)));
  v["blocks"] = std::move(blocks);
  json wires = json::array();
  for (const auto& w : spec.wires) wires.push_back(wire(scope, w));
  v["wires"] = std::move(wires);
  return v;
}

json ViewWriter::block(walk::Scope& scope, const walk::Local& l) {
  const BlockSpec& b = *l.spec;
  json j{{"id", b.id}, {"type", b.type}, {"doc", b.doc}, {"params", params_json(b)}};
  if (auto it = scope.spec.view.find(b.id); it != scope.spec.view.end()) {
    j["position"] = json::array({it->second.first, it->second.second});
  }
  if (l.sub) {
    j["inputs"] = ports_json(walk::decl_ports(l.sub->inputs));
    j["outputs"] = ports_json(walk::decl_ports(l.sub->outputs));
  } else {
    j["inputs"] = ports_json(l.ports.inputs);
    j["outputs"] = ports_json(l.ports.outputs);
  }
  if (l.expanded) {
    walk::Scope inner = walk_.inner(scope, l);
    j["diagram"] = diagram(inner);
    walk_.leave();
  } else if (l.sub) {
    j["diagram_file"] = l.sub->file;
  }
  return j;
}

json ViewWriter::wire(const walk::Scope& scope, const WireSpec& w) const {
  const std::string probe = scope.prefix + endpoint_text(w.from);
  const Schedule* s = walk_.schedule();
  json j{{"from", endpoint_text(w.from)},
         {"to", endpoint_text(w.to)},
         {"type", walk_.from_type(scope, w.from).short_str()}};
  j["probe"] = !s || find_wire(*s, probe) ? json(probe) : json();
  return j;
}

}  // namespace

json diagram_view_json(const DiagramSpec& spec, const BlockRegistry& registry,
                       const Schedule* schedule) {
  ViewWriter writer(registry, schedule);
  return writer.root(spec);
}

}  // namespace formica
