#include "engine/compile/diagram_walk.h"

#include <algorithm>
#include <filesystem>

#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica::walk {

namespace {

constexpr int kMaxDepth = 16;

// A file as the stack of diagrams being drawn compares it.
std::string canonical(const std::string& file) {
  std::error_code ec;
  auto path = std::filesystem::weakly_canonical(file, ec);
  return ec ? file : path.string();
}

// The type `fields` name inside `type` ("law.out.left": left of out's record), or any.
Type field_type(Type type, const std::vector<std::string>& fields) {
  for (const auto& f : fields) {
    const int k = type.kind() == Kind::Record ? type.field_index(f) : -1;
    if (k < 0) return Type::any();
    type = *type.fields()[static_cast<size_t>(k)].type;
  }
  return type;
}

}  // namespace

const PortInfo* find_port(const std::vector<PortInfo>& ports, std::string_view name) {
  for (const auto& p : ports) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<PortInfo> decl_ports(const std::vector<DeclSpec>& decls) {
  std::vector<PortInfo> ports;
  for (const auto& d : decls) ports.push_back({d.name, d.type, d.doc});
  return ports;
}

const DiagramSpec* DiagramWalk::load_sub(const std::string& file) {
  auto it = subs_.find(file);
  if (it != subs_.end()) return it->second.get();
  Diagnostics local;  // the compile already reported them
  auto spec = load_diagram_file(file, local);
  auto& slot = subs_[file];
  if (spec) slot = std::make_unique<DiagramSpec>(std::move(*spec));
  return slot.get();
}

Local DiagramWalk::make_local(const Scope& scope, const BlockSpec& b) {
  Local l;
  l.spec = &b;
  l.info = registry_.find(b.type);
  if (!l.info) {
    const std::string file = find_sub_diagram_file(b.type, scope.spec.file);
    if (!file.empty()) l.sub = load_sub(file);
    if (l.sub) {
      const std::string key = canonical(file);
      const bool recursive = std::find(stack_.begin(), stack_.end(), key) != stack_.end();
      l.expanded = expand_ && !recursive && scope.depth < kMaxDepth;
      if (recursive) notes_.push_back(scope.prefix + b.id + ": uses itself; drawn closed");
    } else {
      notes_.push_back(scope.prefix + b.id + ": unknown block type '" + b.type + "'");
    }
  }
  if (!l.expanded) l.ports = block_ports(scope, b, l.info, l.sub);
  return l;
}

Ports DiagramWalk::block_ports(const Scope& scope, const BlockSpec& b, const BlockInfo* info,
                               const DiagramSpec* sub) const {
  if (sub) return {decl_ports(sub->inputs), decl_ports(sub->outputs)};
  const int k = schedule_ ? schedule_->find_block(scope.prefix + b.id) : -1;
  Ports p;
  if (k >= 0) {
    p = {schedule_->meta[static_cast<size_t>(k)].inputs,
         schedule_->meta[static_cast<size_t>(k)].outputs};
  } else if (info) {
    p = {info->inputs, info->outputs};
  }
  // A block's faults have a port on every block; it is drawn only where it is wired.
  std::erase_if(p.outputs, [&](const PortInfo& o) {
    if (!o.is_fault) return false;
    return std::none_of(scope.spec.wires.begin(), scope.spec.wires.end(), [&](const WireSpec& w) {
      return w.from.block == b.id && w.from.port == o.name;
    });
  });
  return p;
}

// A wire to a port the block does not have (the file has errors) still gets a port to
// arrive at.
void DiagramWalk::add_wired_ports(Scope& scope) const {
  auto add = [](std::vector<PortInfo>& ports, const std::string& name) {
    if (!find_port(ports, name)) ports.push_back({name, Type::any(), ""});
  };
  for (const auto& w : scope.spec.wires) {
    auto from = scope.blocks.find(w.from.block);
    if (from != scope.blocks.end() && !from->second.expanded)
      add(from->second.ports.outputs, w.from.port);
    auto to = scope.blocks.find(w.to.block);
    if (to != scope.blocks.end() && !to->second.expanded) add(to->second.ports.inputs, w.to.port);
  }
}

// An input that takes any type (a Merge's, an If's) shows the type that arrives on its wire.
void DiagramWalk::type_any_inputs(Scope& scope) const {
  for (const auto& w : scope.spec.wires) {
    auto to = scope.blocks.find(w.to.block);
    if (to == scope.blocks.end() || to->second.expanded) continue;
    for (auto& p : to->second.ports.inputs) {
      if (p.name == w.to.port && p.type.is_any()) p.type = from_type(scope, w.from);
    }
  }
}

// The type the wire carries: the producing port's (its field's, for a field end).
Type DiagramWalk::from_type(const Scope& scope, const Endpoint& e) const {
  const PortInfo* port = nullptr;
  std::vector<PortInfo> decls;
  if (e.block == kInputsId) {
    decls = decl_ports(scope.spec.inputs);
    port = find_port(decls, e.port);
  } else if (auto it = scope.blocks.find(e.block); it != scope.blocks.end()) {
    if (it->second.expanded) decls = decl_ports(it->second.sub->outputs);
    port = find_port(it->second.expanded ? decls : it->second.ports.outputs, e.port);
  }
  return port ? field_type(port->type, e.fields) : Type::any();
}

void DiagramWalk::begin(const DiagramSpec& root) {
  if (!root.file.empty()) stack_.push_back(canonical(root.file));
}

void DiagramWalk::enter(Scope& scope) {
  for (const auto& b : scope.spec.blocks) scope.blocks.emplace(b.id, make_local(scope, b));
  add_wired_ports(scope);
  type_any_inputs(scope);
}

Scope DiagramWalk::inner(const Scope& outer, const Local& l) {
  stack_.push_back(canonical(l.sub->file));
  return Scope{*l.sub, outer.prefix + l.spec->id + "/", outer.depth + 1, {}};
}

}  // namespace formica::walk
