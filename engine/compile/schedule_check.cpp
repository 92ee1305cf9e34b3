// assert_consistent: the compiler's promises about a Schedule, which the wave loop relies on
// without checking (every index in bounds, waves in schedule order). Checked once per
// compile in a FORMICA_CHECKED build; compiled out elsewhere.
#include "engine/compile/schedule.h"
#include "engine/core/check.h"

namespace formica {

#if defined(FORMICA_CHECKED) && FORMICA_CHECKED

void assert_consistent(const Schedule& s) {
  const size_t n = s.blocks.size();
  FORMICA_ASSERT(s.meta.size() == n, "schedule: meta not parallel to blocks");
  FORMICA_ASSERT(s.waves.size() == n, "schedule: waves not parallel to blocks");
  FORMICA_ASSERT(s.updates.size() == n, "schedule: updates not parallel to blocks");
  FORMICA_ASSERT(s.slot_block.size() == s.slot_count, "schedule: slot_block not one per slot");
  FORMICA_ASSERT(s.input_deferred.size() == s.input_slots.size(),
                 "schedule: input_deferred not parallel to input_slots");
  for (uint32_t b = 0; b < n; ++b) {
    const CompiledBlock& cb = s.blocks[b];
    const BlockMeta& meta = s.meta[b];
    FORMICA_ASSERT(cb.info != nullptr, "schedule: a block without its descriptor");
    FORMICA_ASSERT(cb.fire == nullptr || cb.fire == cb.info->fire,
                   "schedule: a fire function that is not the descriptor's");
    FORMICA_ASSERT(meta.inputs.size() == cb.in_count && meta.outputs.size() == cb.out_count &&
                       meta.output_used.size() == cb.out_count,
                   "schedule: a block's ports and its meta disagree");
    FORMICA_ASSERT(size_t{cb.in_begin} + cb.in_count <= s.input_slots.size(),
                   "schedule: a block's inputs run past input_slots");
    FORMICA_ASSERT(size_t{cb.out_begin} + cb.out_count <= s.slot_count,
                   "schedule: a block's outputs run past the slots");
    FORMICA_ASSERT(size_t{cb.ready_begin} + cb.ready_count <= s.ready_slots.size(),
                   "schedule: a block's ready slots run past ready_slots");
    FORMICA_ASSERT(cb.param_begin <= s.params.size(), "schedule: parameters out of range");
    FORMICA_ASSERT(cb.var_base <= s.variables.size(), "schedule: variables out of range");
    FORMICA_ASSERT(
        cb.info->state_ops.size == 0 || cb.state_offset + cb.info->state_ops.size <= s.state_size,
        "schedule: a block's state runs past the instance's state");
    for (uint32_t o = 0; o < cb.out_count; ++o) {
      FORMICA_ASSERT(s.slot_block[cb.out_begin + o] == b, "schedule: a slot's producer is wrong");
    }
    uint32_t ready = 0;
    for (uint32_t k = cb.in_begin; k < cb.in_begin + cb.in_count; ++k) {
      const uint32_t src = s.input_slots[k];
      if (src == kNoSlot) continue;
      FORMICA_ASSERT(src < s.slot_count, "schedule: an input reads a slot out of range");
      // Same-wave wires go forward in the schedule; only a deferred wire may go back.
      FORMICA_ASSERT(s.input_deferred[k] || s.slot_block[src] < b,
                     "schedule: a same-wave wire that goes back in the schedule");
      if (!s.input_deferred[k]) {
        FORMICA_ASSERT(ready < cb.ready_count && s.ready_slots[cb.ready_begin + ready] == src,
                       "schedule: ready slots are not the connected same-wave inputs");
        ++ready;
      }
    }
    FORMICA_ASSERT(ready == cb.ready_count, "schedule: a block has ready slots it does not read");
  }
  for (uint32_t src = 0; src < n; ++src) {
    const auto& steps = s.waves[src];
    FORMICA_ASSERT(steps.empty() || s.blocks[src].info->event,
                   "schedule: a wave from a block that takes no events");
    uint32_t last = src;
    for (size_t i = 0; i < steps.size(); ++i) {
      const WaveStep& step = steps[i];
      FORMICA_ASSERT(step.block > last && step.block < n,
                     "schedule: a wave's steps are not in schedule order after its source");
      last = step.block;
      const CompiledBlock& cb = s.blocks[step.block];
      FORMICA_ASSERT(step.fire != nullptr && step.fire == cb.fire,
                     "schedule: a step's fire function is not its block's");
      FORMICA_ASSERT(step.ready_begin == cb.ready_begin && step.ready_count == cb.ready_count,
                     "schedule: a step's ready slots are not its block's");
      if (step.run == kNoSlot) continue;
      FORMICA_ASSERT(step.run < s.runs.size(), "schedule: a fused run out of range");
      const KernelRun& run = s.runs[step.run];
      FORMICA_ASSERT(run.length > 0 && i + run.length <= steps.size(),
                     "schedule: a fused run past the end of its wave");
      FORMICA_ASSERT(size_t{run.first_kernel} + run.length <= s.kernel_steps.size(),
                     "schedule: a fused run past kernel_steps");
      FORMICA_ASSERT(size_t{run.inputs_begin} + run.inputs_count <= s.run_inputs.size(),
                     "schedule: a fused run's inputs past run_inputs");
      for (uint32_t k = 0; k < run.length; ++k) {
        const KernelStep& op = s.kernel_steps[run.first_kernel + k];
        const CompiledBlock& member = s.blocks[steps[i + k].block];
        FORMICA_ASSERT(op.kernel != nullptr && op.kernel == member.info->kernel,
                       "schedule: a kernel step is not its block's kernel");
        FORMICA_ASSERT(op.a < s.slot_count && op.b < s.slot_count && op.out == member.out_begin,
                       "schedule: a kernel step's slots are out of range");
      }
      for (uint32_t k = 0; k < run.inputs_count; ++k) {
        FORMICA_ASSERT(s.run_inputs[run.inputs_begin + k] < s.slot_count,
                       "schedule: a fused run's input out of range");
      }
    }
    // The source's own update first, then the others in schedule order (a deferred wire
    // may reach blocks before the source).
    const auto& updates = s.updates[src];
    const size_t others = !updates.empty() && updates[0] == src ? 1 : 0;
    for (size_t i = 0; i < updates.size(); ++i) {
      const uint32_t b = updates[i];
      FORMICA_ASSERT(b < n && s.blocks[b].info->update, "schedule: an update without a block");
      FORMICA_ASSERT(i < others || b != src, "schedule: the source's update is not first");
      FORMICA_ASSERT(i <= others || b > updates[i - 1],
                     "schedule: updates are not in schedule order");
    }
  }
  for (const auto& [name, b] : s.inputs) {
    FORMICA_ASSERT(b < n && s.blocks[b].info->event, "schedule: a root input that is no source");
  }
  for (const auto& [name, b] : s.outputs) {
    FORMICA_ASSERT(b < n, "schedule: a root output out of range");
  }
}

#else

void assert_consistent(const Schedule&) {}

#endif

}  // namespace formica
