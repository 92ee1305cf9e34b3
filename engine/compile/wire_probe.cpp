#include "engine/compile/wire_probe.h"

#include "engine/core/diagnostics.h"
#include "engine/load/diagram_spec.h"

namespace formica {

namespace {

// "a/b/near.out.x" -> prefix "a/b/", parts {near, out, x}.
struct WireName {
  std::string prefix;
  std::vector<std::string> parts;
};

WireName split(std::string_view name) {
  WireName n;
  const size_t slash = name.rfind('/');
  if (slash != std::string_view::npos) n.prefix = std::string(name.substr(0, slash + 1));
  std::string_view rest = slash == std::string_view::npos ? name : name.substr(slash + 1);
  while (true) {
    const size_t dot = rest.find('.');
    n.parts.emplace_back(rest.substr(0, dot));
    if (dot == std::string_view::npos) break;
    rest = rest.substr(dot + 1);
  }
  return n;
}

// The slot of output `port` of the block at `path`, or kNoSlot.
uint32_t output_slot(const Schedule& s, const std::string& path, std::string_view port) {
  const int b = s.find_block(path);
  if (b < 0) return kNoSlot;
  const auto& outputs = s.meta[static_cast<size_t>(b)].outputs;
  for (size_t o = 0; o < outputs.size(); ++o) {
    if (outputs[o].name == port) return s.blocks[static_cast<size_t>(b)].out_begin + uint32_t(o);
  }
  return kNoSlot;
}

// A sub-diagram boundary or root input: a block of its own, or a removed alias.
uint32_t boundary_slot(const Schedule& s, const std::string& path) {
  const uint32_t slot = output_slot(s, path, "out");
  if (slot != kNoSlot) return slot;
  for (const auto& [alias, from] : s.aliases) {
    if (alias == path) return from;
  }
  return kNoSlot;
}

const Type& slot_type(const Schedule& s, uint32_t slot) {
  const uint32_t b = s.slot_block[slot];
  return s.meta[b].outputs[slot - s.blocks[b].out_begin].type;
}

// The port the author's form names: "id.port" of a block, an input, a sub-diagram output.
uint32_t author_slot(const Schedule& s, const WireName& n) {
  const std::string& id = n.parts[0];
  const std::string& port = n.parts[1];
  if (id == kInputsId) return boundary_slot(s, n.prefix + kInputsId + "." + port);
  const uint32_t slot = output_slot(s, n.prefix + id, port);
  if (slot != kNoSlot) return slot;
  return boundary_slot(s, n.prefix + id + "/" + kOutputsId + "." + port);
}

// The name find_wire gives a port: a boundary or field node is named by its path.
std::string probe_name(const std::string& path, const std::string& port) {
  const size_t slash = path.rfind('/');
  const size_t start = slash == std::string::npos ? 0 : slash + 1;
  if (path.find('.', start) == std::string::npos) return path + "." + port;
  const std::string out_prefix = std::string(kOutputsId) + ".";
  if (start > 0 && path.compare(start, out_prefix.size(), out_prefix) == 0) {
    return path.substr(0, start - 1) + "." + path.substr(start + out_prefix.size());
  }
  return path;
}

}  // namespace

std::optional<WireProbe> find_wire(const Schedule& s, std::string_view name) {
  const WireName n = split(name);
  if (n.parts.size() < 2) return std::nullopt;
  for (const auto& p : n.parts) {
    if (p.empty()) return std::nullopt;
  }
  WireProbe probe;
  probe.name = std::string(name);
  // The trace's form first: "r.out.n.out" is the port out of field node "r.out.n".
  std::string block = n.prefix + n.parts[0];
  for (size_t i = 1; i + 1 < n.parts.size(); ++i) block += "." + n.parts[i];
  probe.slot = output_slot(s, block, n.parts.back());
  if (probe.slot != kNoSlot) {
    probe.type = slot_type(s, probe.slot);
    return probe;
  }
  probe.slot = author_slot(s, n);
  if (probe.slot == kNoSlot) return std::nullopt;
  Type type = slot_type(s, probe.slot);
  for (size_t i = 2; i < n.parts.size(); ++i) {
    const int k = type.kind() == Kind::Record ? type.field_index(n.parts[i]) : -1;
    if (k < 0) return std::nullopt;
    probe.fields.push_back(static_cast<uint32_t>(k));
    Type inner = *type.fields()[static_cast<size_t>(k)].type;
    type = std::move(inner);
  }
  probe.type = std::move(type);
  return probe;
}

std::vector<WireInfo> list_wires(const Schedule& s) {
  std::vector<WireInfo> out;
  for (size_t b = 0; b < s.meta.size(); ++b) {
    for (const auto& port : s.meta[b].outputs) {
      out.push_back({probe_name(s.meta[b].path, port.name), s.meta[b].path, port.name, port.type});
    }
  }
  for (const auto& [alias, slot] : s.aliases) {
    const uint32_t b = s.slot_block[slot];
    const auto& port = s.meta[b].outputs[slot - s.blocks[b].out_begin];
    out.push_back({probe_name(alias, "out"), s.meta[b].path, port.name, port.type});
  }
  return out;
}

std::string unknown_wire_message(const Schedule& s, std::string_view name) {
  std::vector<std::string> names;
  for (const auto& w : list_wires(s)) names.push_back(w.name);
  return "no wire '" + std::string(name) + "' in diagram '" + s.name + "' (" +
         did_you_mean(name, names, "wires are") + ")";
}

}  // namespace formica
