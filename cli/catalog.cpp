// `formica blocks` and `formica diagnostics`: the block catalog and the diagnostic codes,
// for a terminal, as the generated docs (Markdown), and for programs (JSON).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "blocks/library.h"
#include "cli/commands.h"
#include "engine/compile/compiler.h"
#include "engine/compile/schedule.h"
#include "engine/expr/expr.h"
#include "engine/load/loader.h"

namespace formica::cli {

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

std::string blocks_markdown() {
  std::ostringstream s;
  s << "# Block catalog\n\n"
    << "Generated from the block descriptors by `formica blocks --markdown`; do not edit.\n"
    << "`tests/cli/catalog_test.cpp` fails when this file is stale.\n\n"
    << "Every block also has an `error` output (type `fault`) on which it reports invalid "
       "input, invalid maths and refused commands.\n";
  std::string family;
  for (const auto& b : standard_library().all()) {
    if (b.family != family) {
      family = b.family;
      s << "\n## " << family << "\n";
    }
    s << "\n### `" << b.type << "`\n\n" << b.doc << "\n";
    if (b.rule == FireRule::Any) s << "\nFires when any input arrives.\n";
    if (b.is_layout_only) s << "\nLayout only: never runs.\n";
    auto ports = [&](const char* title, const std::vector<PortInfo>& list) {
      bool any = false;
      for (const auto& p : list) any = any || !p.is_fault;
      if (!any) return;
      s << "\n| " << title << " | type | |\n| --- | --- | --- |\n";
      for (const auto& p : list) {
        if (p.is_fault) continue;
        s << "| `" << p.name << "` | " << p.type.short_str() << " | " << p.doc
          << (p.deferred   ? " *(read at the end of the wave)*"
              : p.optional ? " *(optional)*"
                           : "")
          << " |\n";
      }
    };
    ports("input", b.inputs);
    ports("output", b.outputs);
    if (!b.params.empty()) {
      s << "\n| parameter | type | default | unit | range | |\n| --- | --- | --- | --- | --- | --- "
           "|\n";
      for (const auto& p : b.params) {
        s << "| `" << p.name << "` | " << p.type.short_str() << " | "
          << (p.required() ? "*required*" : "`" + p.default_value.str() + "`") << " | " << p.unit
          << " | " << (p.has_range() ? p.range_str() : "") << " | " << p.doc << " |\n";
      }
    }
    if (b.ports) s << "\nSome ports depend on the parameters (see above).\n";
  }
  return s.str();
}

int blocks(CatalogFormat format, std::ostream& out) {
  switch (format) {
    case CatalogFormat::Markdown:
      out << blocks_markdown();
      break;
    case CatalogFormat::Json:
      out << blocks_json().dump(2) << "\n";
      break;
    case CatalogFormat::Text:
      for (const auto& b : standard_library().all()) {
        out << std::left << std::setw(32) << b.type << b.doc << "\n";
      }
      break;
  }
  return kExitOk;
}

std::string diagnostics_text() {
  size_t code_width = 0;
  for (const auto& c : diagnostic_codes()) code_width = std::max(code_width, c.code.size());
  std::ostringstream s;
  for (const auto& c : diagnostic_codes()) {
    s << std::left << std::setw(static_cast<int>(code_width + 2)) << c.code << std::setw(9)
      << severity_name(c.severity) << c.title << "\n";
  }
  return s.str();
}

std::string diagnostics_markdown() {
  std::ostringstream s;
  s << "# Diagnostics\n\n"
    << "Generated by `formica diagnostics --markdown` from `engine/core/diagnostic_codes.cpp`; do "
       "not "
       "edit. Codes are stable. Each code has a case that produces it: a file named after it "
       "in `tests/data/bad/` or `tests/data/bad-scenarios/`, or a case generated in "
       "`tests/engine/diagnostics_test.cpp` (checked by `DiagnosticCodes.EveryCodeHasATest`).\n\n"
    << "Diagnostics print like a compiler's:\n\n```\n"
    << "diagrams/follower.diagram.json:14:9: error[E021]: block 'target' has no input 'mastr'\n"
    << "  block: target\n  at: /wires/3/to\n"
    << "  hint: inputs of formation.follower_target are: master, self (did you mean 'master'?)\n"
    << "```\n\n| code | severity | what | explanation |\n| --- | --- | --- | --- |\n";
  for (const auto& c : diagnostic_codes()) {
    s << "| " << c.code << " | " << severity_name(c.severity) << " | " << c.title << " | "
      << c.explanation << " |\n";
  }
  s << "\nRun-time faults are not diagnostics: they are events on a block's `error` output "
       "(see docs/semantics.md).\n";
  return s.str();
}

int diagnostics(bool markdown, std::ostream& out) {
  out << (markdown ? diagnostics_markdown() : diagnostics_text());
  return kExitOk;
}

}  // namespace formica::cli
