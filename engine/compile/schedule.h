// Schedule: a compiled diagram (stage 2 of 3). Flattened, topologically sorted, every port
// resolved to a slot. Immutable once built and shared by every instance that runs it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica {

inline constexpr uint32_t kNoSlot = 0xffffffffu;

struct CompiledBlock {
  const BlockInfo* info = nullptr;
  FireFn fire = nullptr;  // copied from info: one less indirection in the wave loop
  FireRule rule = FireRule::All;
  bool has_deferred = false;
  uint16_t in_count = 0;
  uint16_t out_count = 0;
  uint16_t ready_count = 0;        // connected same-wave inputs
  uint16_t dynamic_in = 0;         // first input made by on_ports (InputArray item 0)
  uint16_t dynamic_out = 0;        // first output made by on_ports (OutputArray item 0)
  uint16_t dynamic_out_count = 0;  // outputs made by on_ports; `error` stays last, after them
  uint32_t ready_begin = 0;        // into Schedule::ready_slots
  uint32_t in_begin = 0;           // into Schedule::input_slots
  uint32_t out_begin = 0;          // first slot of its outputs; outputs are contiguous
  uint32_t param_begin = 0;        // into Schedule::params, in the order of info->params
  uint32_t state_offset = 0;
  uint32_t var_base = 0;  // first variable of the diagram this block came from
  const void* config = nullptr;
};

/// One block of a wave, with what the wave loop needs to decide whether it fires. The
/// steps of one source are contiguous, so a wave reads its list front to back.
struct WaveStep {
  FireFn fire = nullptr;
  uint32_t block = 0;
  uint32_t ready_begin = 0;  // into Schedule::ready_slots
  uint16_t ready_count = 0;  // at least one: a block in a wave is reached by a wire
  FireRule rule = FireRule::All;
  uint32_t run = kNoSlot;  // first step of a fused run: index into Schedule::runs
};

/// Fused arithmetic (docs/semantics.md): consecutive steps of a wave whose blocks are all
/// on_number blocks with every input wired. When every input the run takes from outside is
/// present, each of its blocks fires, so the wave computes the run kernel after kernel with
/// no firing-rule check and no call through a FireContext. Anything else (an input missing,
/// a kernel without a finite result, tracing) takes the ordinary path, block by block.
struct KernelStep {
  NumberKernel kernel = nullptr;
  uint32_t a = 0;  // input slots; a unary block reads a twice
  uint32_t b = 0;
  uint32_t out = 0;  // slot of output 0
};
struct KernelRun {
  uint32_t length = 0;        // steps, and kernel steps from first_kernel
  uint32_t first_kernel = 0;  // into Schedule::kernel_steps
  uint32_t inputs_begin = 0;  // into Schedule::run_inputs: slots produced outside the run
  uint32_t inputs_count = 0;
};

/// Everything about a block that the wave loop does not need.
struct BlockMeta {
  std::string path;               // "formation/follower/target"
  std::vector<PortInfo> inputs;   // static ports, then dynamic ones
  std::vector<PortInfo> outputs;  // types resolved at compile time
  std::vector<bool> output_used;  // some input reads this output
};

struct VariableInfo {
  std::string path;  // "follower/count"
  Type type;
  Value initial;
};

struct Schedule {
  std::string name;
  std::vector<CompiledBlock> blocks;  // in topological order; ties broken by path
  std::vector<BlockMeta> meta;        // parallel to blocks
  std::vector<uint32_t> input_slots;  // per block input: the producing output's slot, or kNoSlot
  std::vector<unsigned char> input_deferred;  // parallel to input_slots
  std::vector<uint32_t> ready_slots;          // per block: slots of its connected same-wave inputs
  std::vector<uint32_t> slot_block;           // per slot: the block producing it
  std::vector<Value> params;
  std::vector<VariableInfo> variables;
  size_t slot_count = 0;
  size_t state_size = 0;
  size_t state_align = alignof(std::max_align_t);
  /// waves[b]: the blocks with a fire function that a wave started at block b may reach,
  /// in schedule order.
  std::vector<std::vector<WaveStep>> waves;
  std::vector<KernelRun> runs;
  std::vector<KernelStep> kernel_steps;
  std::vector<uint32_t> run_inputs;
  /// updates[b]: the blocks of waves[b] (and b) that have an update function.
  std::vector<std::vector<uint32_t>> updates;
  /// The root diagram's interface: boundary blocks by name.
  std::vector<std::pair<std::string, uint32_t>> inputs;
  std::vector<std::pair<std::string, uint32_t>> outputs;
  /// Sub-diagram boundaries the compiler removed, being plain wires ("nav/inputs.goal",
  /// "nav/outputs.heading"): the slot of the value that passes through, for find_wire
  /// (engine/compile/wire_probe.h). An input nothing feeds is not listed.
  std::vector<std::pair<std::string, uint32_t>> aliases;
  std::vector<std::shared_ptr<const void>> configs;  // owns CompiledBlock::config

  /// Index of the block, root input or root output of that name, or -1.
  int find_block(std::string_view path) const;
  int find_input(std::string_view name) const;
  int find_output(std::string_view name) const;
};

/// FORMICA_ASSERTs every promise of a compiled schedule that the wave loop relies on
/// without checking: every index in bounds, same-wave wires and waves in schedule order,
/// fused runs inside their waves. Does nothing unless FORMICA_CHECKED.
void assert_consistent(const Schedule& schedule);

}  // namespace formica
