#include "sim/catalog.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/compile/schedule.h"
#include "engine/expr/expr.h"
#include "engine/load/loader.h"

namespace formica::sim {

namespace {

using json = nlohmann::ordered_json;

const char* role_name(BlockRole r) {
  switch (r) {
    case BlockRole::Notify:
      return "notify";
    case BlockRole::Reply:
      return "reply";
    case BlockRole::Boundary:
      return "boundary";
    case BlockRole::Ordinary:
      break;
  }
  return "ordinary";
}

json port_json(const PortInfo& p, bool input) {
  json j = {{"name", p.name}, {"type", p.type.short_str()}, {"doc", p.doc}};
  if (input) {
    j["optional"] = p.optional;
    j["deferred"] = p.deferred;
  } else {
    j["fault"] = p.is_fault;
  }
  return j;
}

json ports_json(const std::vector<PortInfo>& ports, bool input) {
  json list = json::array();
  for (const auto& p : ports) list.push_back(port_json(p, input));
  return list;
}

json bound(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);  // JSON has no infinity
}

json param_json(const ParamInfo& p) {
  json range = nullptr;
  if (p.has_range()) {
    range = {{"min", bound(p.min)},
             {"max", bound(p.max)},
             {"min_exclusive", p.min_exclusive},
             {"max_exclusive", p.max_exclusive},
             {"text", p.range_str()}};
  }
  return {{"name", p.name},
          {"type", p.type.short_str()},
          {"required", p.required()},
          // JSON has no infinity: such a default is null here, and default_text says it.
          {"default", p.required() ? json(nullptr) : value_to_json(p.default_value)},
          {"default_text", p.required() ? "" : p.default_value.str()},
          {"unit", p.unit},
          {"range", range},
          {"expression", p.expression},
          {"doc", p.doc}};
}

// The ports a block makes from its parameters when they keep their defaults, as the
// compiler makes them (a one-block diagram); null when a parameter has no default.
json default_ports(const BlockInfo& b) {
  if (std::any_of(b.params.begin(), b.params.end(),
                  [](const ParamInfo& p) { return p.required(); })) {
    return nullptr;
  }
  json probe = {{"format", "formica-diagram/1"},
                {"name", "catalog"},
                {"blocks", json::array({{{"id", "block"}, {"type", b.type}}})}};
  Diagnostics diags;
  auto spec = load_diagram_text(probe.dump(), "catalog", diags);
  auto schedule = spec ? compile(*spec, standard_library(), diags) : nullptr;
  int at = schedule ? schedule->find_block("block") : -1;
  if (at < 0) return nullptr;
  const BlockMeta& meta = schedule->meta[static_cast<size_t>(at)];
  return {{"inputs", ports_json(meta.inputs, true)}, {"outputs", ports_json(meta.outputs, false)}};
}

json block_json(const BlockInfo& b) {
  json params = json::array();
  for (const auto& p : b.params) params.push_back(param_json(p));
  json dynamic = nullptr;
  if (b.ports) {
    dynamic = {{"from", b.ports_params}, {"with_defaults", default_ports(b)}};
  }
  return {{"type", b.type},
          {"family", b.family},
          {"doc", b.doc},
          {"role", role_name(b.block_role)},
          {"fires", b.rule == FireRule::Any ? "any" : "all"},
          {"stateful", b.state_ops.type != nullptr},
          {"layout_only", b.is_layout_only},
          {"inputs", ports_json(b.inputs, true)},
          {"outputs", ports_json(b.outputs, false)},
          {"params", params},
          {"dynamic_ports", dynamic}};
}

// The named records that ports and parameters carry ("pose"), with their fields: a type
// written by its name in the catalog is defined here, once.
void collect_named(const Type& t, std::map<std::string, Type>& named) {
  if (t.kind() == Kind::List) collect_named(t.element(), named);
  if (t.kind() != Kind::Record) return;
  if (!t.record_name().empty()) named.emplace(t.record_name(), t);
  for (const auto& f : t.fields()) collect_named(*f.type, named);
}

json types_json(const BlockRegistry& registry) {
  std::map<std::string, Type> named;
  for (const auto& b : registry.all()) {
    for (const auto& p : b.inputs) collect_named(p.type, named);
    for (const auto& p : b.outputs) collect_named(p.type, named);
    for (const auto& p : b.params) collect_named(p.type, named);
  }
  json types = json::array();
  for (const auto& [name, t] : named) {
    json fields = json::array();
    for (const auto& f : t.fields())
      fields.push_back({{"name", f.name}, {"type", f.type->short_str()}});
    types.push_back({{"name", name}, {"fields", fields}});
  }
  return types;
}

}  // namespace

json blocks_json() {
  json blocks = json::array();
  for (const auto& b : standard_library().all()) blocks.push_back(block_json(b));
  json functions = json::array();
  for (const auto& signature : expr::function_signatures()) {
    functions.push_back(
        {{"name", signature.substr(0, signature.find('('))}, {"signature", signature}});
  }
  return {{"format", "formica-catalog/1"},
          {"blocks", blocks},
          {"types", types_json(standard_library())},
          {"functions", functions}};
}

std::optional<Type> parse_catalog_type(std::string_view text) {
  if (auto t = Type::parse(text)) return t;
  if (text.starts_with("list<") && text.ends_with(">")) {
    auto element = parse_catalog_type(text.substr(5, text.size() - 6));
    if (element) return Type::list(*element);
    return std::nullopt;
  }
  static const std::map<std::string, Type> named = [] {
    std::map<std::string, Type> found;
    for (const auto& b : standard_library().all()) {
      for (const auto& p : b.inputs) collect_named(p.type, found);
      for (const auto& p : b.outputs) collect_named(p.type, found);
      for (const auto& p : b.params) collect_named(p.type, found);
    }
    return found;
  }();
  auto it = named.find(std::string(text));
  if (it == named.end()) return std::nullopt;
  return it->second;
}

}  // namespace formica::sim
