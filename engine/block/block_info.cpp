#include "engine/block/block_info.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/compile/schedule.h"

namespace formica {

namespace {

int index_of(const std::vector<PortInfo>& ports, std::string_view name) {
  for (size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string bound_str(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Value(v).str();
}

}  // namespace

void descriptor_error(const std::string& block_type, const std::string& problem) {
  throw std::logic_error("block " + block_type + ": " + problem);
}

void BlockInfo::handle_error(const char* what, const std::string& name,
                             const std::string& problem) const {
  descriptor_error(type, std::string(what) + " '" + name + "' " + problem);
}

std::string ParamInfo::range_str() const {
  return std::string(min_exclusive || std::isinf(min) ? "(" : "[") + bound_str(min) + ", " +
         bound_str(max) + (max_exclusive || std::isinf(max) ? ")" : "]");
}

int BlockInfo::input_index(std::string_view name) const {
  return index_of(inputs, name);
}
int BlockInfo::output_index(std::string_view name) const {
  return index_of(outputs, name);
}
int BlockInfo::param_index(std::string_view name) const {
  for (size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void BlockRegistry::add(BlockInfo info) {
  if (info.type.empty() || info.doc.empty()) {
    throw std::logic_error("a block needs a type name and a doc string");
  }
  if (find(info.type)) throw std::logic_error("block type registered twice: " + info.type);
  if (!info.is_layout_only && !info.fire && !info.event && !info.update && !info.start) {
    throw std::logic_error("block " + info.type + " has no behaviour");
  }
  // Every block can fail; the fault arrives on `error`, wired or not (VPL's fault output).
  const bool has_fault = std::any_of(info.outputs.begin(), info.outputs.end(),
                                     [](const PortInfo& p) { return p.is_fault; });
  if (!info.is_layout_only && !has_fault) {
    if (info.output_index("error") >= 0) {
      throw std::logic_error("block " + info.type + " declares 'error', the name of its faults");
    }
    info.output("error", Type::fault(),
                "faults raised by this block (invalid maths, refused commands)");
    info.outputs.back().is_fault = true;
  }
  for (const auto& name : info.ports_params) {
    if (!info.ports || info.param_index(name) < 0) {
      throw std::logic_error("block " + info.type + " makes its ports from '" + name +
                             "', which is no parameter of it (or it has no on_ports)");
    }
  }
  if (info.family.empty()) info.family = info.type.substr(0, info.type.find('.'));
  auto at = std::lower_bound(blocks_.begin(), blocks_.end(), info.type,
                             [](const BlockInfo& b, const std::string& t) { return b.type < t; });
  blocks_.insert(at, std::move(info));
}

const BlockInfo* BlockRegistry::find(std::string_view type) const {
  auto at = std::lower_bound(blocks_.begin(), blocks_.end(), type,
                             [](const BlockInfo& b, std::string_view t) { return b.type < t; });
  return (at != blocks_.end() && at->type == type) ? &*at : nullptr;
}

std::vector<std::string> BlockRegistry::names() const {
  std::vector<std::string> out;
  out.reserve(blocks_.size());
  for (const auto& b : blocks_) out.push_back(b.type);
  return out;
}

int Schedule::find_block(std::string_view path) const {
  for (size_t i = 0; i < meta.size(); ++i) {
    if (meta[i].path == path) return static_cast<int>(i);
  }
  return -1;
}

int Schedule::find_input(std::string_view n) const {
  for (const auto& [name, block] : inputs) {
    if (name == n) return static_cast<int>(block);
  }
  return -1;
}

int Schedule::find_output(std::string_view n) const {
  for (const auto& [name, block] : outputs) {
    if (name == n) return static_cast<int>(block);
  }
  return -1;
}

}  // namespace formica
