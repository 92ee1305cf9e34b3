#include "engine/run/runtime.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "engine/core/check.h"

namespace formica {

namespace {

std::string seconds_str(Time t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g s", to_seconds(t));
  return buf;
}

std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

std::string names_of(const std::vector<std::pair<std::string, uint32_t>>& ports) {
  if (ports.empty()) return "none";
  std::string out;
  for (const auto& [name, block] : ports) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::string block_str(const Schedule& s, uint32_t block) {
  return "block " + std::to_string(block) + " " + quoted(s.meta[block].path) + " (" +
         s.blocks[block].info->type + ")";
}

}  // namespace

// FireContext functions that need the runtime --------------------------------------------

bool FireContext::output_used(int o) const {
  return inst_->schedule->meta[index_].output_used[static_cast<size_t>(o)];
}

void FireContext::type_mismatch(const char* what, const std::type_info* declared,
                                const std::type_info& asked) const {
  descriptor_error(block_->info->type,
                   std::string("fire code reads its ") + what + " as " + asked.name() +
                       (declared ? std::string(" but the descriptor declares ") + declared->name()
                                 : std::string(" but the descriptor declares none")) +
                       " (block '" + path() + "')");
}

bool FireContext::inputs_finite(std::string_view code) {
  for (int i = 0; i < input_count(); ++i) {
    if (has(i) && !in(i).finite()) {
      const auto& ports = inst_->schedule->meta[index_].inputs;
      fault(code,
            "input '" + ports[static_cast<size_t>(i)].name + "' is not finite: " + in(i).str());
      return false;
    }
  }
  return true;
}

const std::string& FireContext::path() const {
  return inst_->schedule->meta[index_].path;
}

void FireContext::trace_emit(int o) {
  const auto& meta = inst_->schedule->meta[index_];
  inst_->trace->record(TraceRecord{inst_->wave, inst_->now, inst_->name, meta.path,
                                   meta.outputs[static_cast<size_t>(o)].name,
                                   inst_->slots[block_->out_begin + static_cast<uint32_t>(o)]});
}

void FireContext::fault(std::string_view code, std::string message) {
  int error = block_->out_count - 1;  // the registry puts `error` last
  const auto& meta = inst_->schedule->meta[index_];
  if (error >= 0 && meta.outputs[static_cast<size_t>(error)].is_fault && output_used(error)) {
    emit(error, Value::record(Type::fault(), {meta.path, std::string(code), message}));
    return;
  }
  FaultRecord f{inst_->now, meta.path, std::string(code), std::move(message)};
  if (inst_->trace) {
    Value v = Value::record(Type::fault(), {f.block, f.code, f.message});
    static const std::string port = "error";
    inst_->trace->record(TraceRecord{inst_->wave, inst_->now, inst_->name, meta.path, port, v});
  }
  inst_->runtime->raise_fault(*inst_, f);
}

void FireContext::non_finite(int o, const Value& v) {
  const auto& meta = inst_->schedule->meta[index_];
  fault("value.non_finite", "output '" + meta.outputs[static_cast<size_t>(o)].name +
                                "' would carry a non-finite number (" + v.str() + ")");
}

void FireContext::schedule(Time delay, Value payload, uint64_t tag) {
  inst_->runtime->schedule_event(*inst_, index_, delay, std::move(payload), tag);
}

void FireContext::subscribe(std::string_view channel) {
  inst_->runtime->subscribe(*inst_, index_, channel);
}

void FireContext::forward_output(const Value& v) {
  inst_->runtime->forward_output(*inst_, index_, v);
}

void BlockInfo::fire_number_kernel(FireContext& c) {
  const BlockInfo& info = c.info();
  double a = c.num(0);
  double b = c.input_count() > 1 ? c.num(1) : a;
  double out = info.kernel(a, b);
  if (std::isfinite(out)) {
    c.emit_number(0, out);
  } else {
    info.explain(c, out);
  }
}

// Runtime --------------------------------------------------------------------------------

Runtime::Runtime() = default;

Runtime::~Runtime() {
  for (auto& inst : instances_) {
    if (!inst->state) continue;
    const Schedule& s = *inst->schedule;
    for (const auto& b : s.blocks) {
      if (b.info->state_ops.destroy) b.info->state_ops.destroy(inst->state + b.state_offset);
    }
    std::free(inst->state);
  }
}

InstanceId Runtime::add(std::shared_ptr<const Schedule> schedule, std::string name,
                        ServiceHub* services, uint64_t seed) {
  if (!schedule) {
    throw std::invalid_argument("Runtime::add: instance " + quoted(name) + " has no schedule");
  }
  if (started_) {
    throw std::logic_error("Runtime::add: instance " + quoted(name) +
                           " added after start(); add every instance first");
  }
  if (find_instance(name) >= 0) {
    throw std::invalid_argument("Runtime::add: an instance named " + quoted(name) +
                                " already exists (names order simultaneous events)");
  }
  auto inst = std::make_unique<InstanceState>();
  inst->schedule = schedule.get();
  inst->runtime = this;
  inst->index = static_cast<uint32_t>(instances_.size());
  inst->name = std::move(name);
  inst->seed = seed;
  inst->services = services;
  inst->trace = trace_;
  schedules_.push_back(std::move(schedule));
  instances_.push_back(std::move(inst));
  return instances_.back()->index;
}

int Runtime::find_instance(std::string_view name) const {
  for (const auto& inst : instances_) {
    if (inst->name == name) return static_cast<int>(inst->index);
  }
  return -1;
}

InstanceState& Runtime::checked(InstanceId id, const char* fn) const {
  if (id >= instances_.size()) {
    throw std::out_of_range(std::string(fn) + ": no instance " + std::to_string(id) +
                            " (the runtime has " + std::to_string(instances_.size()) + ")");
  }
  return *instances_[id];
}

int Runtime::checked_channel(int ch, const char* fn) const {
  if (ch < 0 || static_cast<size_t>(ch) >= channels_.size()) {
    throw std::invalid_argument(std::string(fn) + ": no channel " + std::to_string(ch) +
                                " (channel ids come from Runtime::channel)");
  }
  return ch;
}

void Runtime::time_error(Time at, const char* fn, const InstanceState& inst,
                         const std::string& what) const {
  if (!started_) {
    throw std::logic_error(std::string(fn) + ": " + what + " of instance " + quoted(inst.name) +
                           " before start()");
  }
  throw std::invalid_argument(std::string(fn) + ": " + what + " of instance " + quoted(inst.name) +
                              " at " + seconds_str(at) + ", in the past (now is " +
                              seconds_str(now_.t) + ")");
}

void Runtime::connect(InstanceId from, std::string_view output, InstanceId to,
                      std::string_view input) {
  const InstanceState& a = checked(from, "Runtime::connect");
  const InstanceState& b = checked(to, "Runtime::connect");
  const std::string what = quoted(a.name) + "." + std::string(output) + " -> " + quoted(b.name) +
                           "." + std::string(input);
  if (started_) throw std::logic_error("Runtime::connect: " + what + " after start()");
  int out = a.schedule->find_output(output);
  if (out < 0) {
    throw std::invalid_argument("Runtime::connect: " + what + ": instance " + quoted(a.name) +
                                " has no output " + quoted(output) +
                                " (outputs: " + names_of(a.schedule->outputs) + ")");
  }
  int in = b.schedule->find_input(input);
  if (in < 0) {
    throw std::invalid_argument("Runtime::connect: " + what + ": instance " + quoted(b.name) +
                                " has no input " + quoted(input) +
                                " (inputs: " + names_of(b.schedule->inputs) + ")");
  }
  const Type& from_type = a.schedule->meta[static_cast<size_t>(out)].inputs.at(0).type;
  const Type& to_type = b.schedule->meta[static_cast<size_t>(in)].outputs.at(0).type;
  if (!assignable(from_type, to_type)) {
    throw std::invalid_argument("Runtime::connect: " + what + ": the output carries " +
                                from_type.str() + ", the input takes " + to_type.str());
  }
  connections_.push_back({from, std::string(output), to, std::string(input)});
}

// Per instance, per block: the root output it is and the links it feeds, from the
// connections by name. One whose port is gone or no longer fits (after replace_schedule)
// is left out, and named in `dropped`.
void Runtime::build_routes(std::vector<std::string>* dropped) {
  routes_.assign(instances_.size(), {});
  for (const auto& inst : instances_) {
    const Schedule& s = *inst->schedule;
    auto& routes = routes_[inst->index];
    routes.resize(s.blocks.size());
    for (const auto& [name, block] : s.outputs) routes[block].output = &name;
  }
  for (const Connection& c : connections_) {
    const Schedule& a = *instances_[c.from]->schedule;
    const Schedule& b = *instances_[c.to]->schedule;
    const int out = a.find_output(c.output);
    const int in = b.find_input(c.input);
    const bool fits = out >= 0 && in >= 0 &&
                      assignable(a.meta[static_cast<size_t>(out)].inputs.at(0).type,
                                 b.meta[static_cast<size_t>(in)].outputs.at(0).type);
    if (!fits) {
      if (dropped) {
        dropped->push_back(instances_[c.from]->name + "." + c.output + " -> " +
                           instances_[c.to]->name + "." + c.input);
      }
      continue;
    }
    routes_[c.from][static_cast<size_t>(out)].links.push_back({c.to, static_cast<uint32_t>(in)});
  }
}

void Runtime::set_trace(TraceSink* trace) {
  trace_ = trace;
  for (auto& inst : instances_) inst->trace = trace;
}

void Runtime::reset(InstanceState& inst) {
  const Schedule& s = *inst.schedule;
  inst.slots.assign(s.slot_count, Value());
  inst.present.assign(s.slot_count, 0);
  inst.epoch = 0;
  inst.variables.clear();
  for (const auto& v : s.variables) inst.variables.push_back(v.initial);
  if (s.state_size > 0 && !inst.state) {
    size_t align = std::max<size_t>(s.state_align, alignof(std::max_align_t));
    size_t size = (s.state_size + align - 1) / align * align;
    inst.state = static_cast<unsigned char*>(std::aligned_alloc(align, size));
    std::memset(inst.state, 0, size);
    for (const auto& b : s.blocks) {
      if (b.info->state_ops.construct) b.info->state_ops.construct(inst.state + b.state_offset);
    }
  }
  fired_[inst.index].assign(s.blocks.size(), 0);
}

void Runtime::start() {
  if (started_) throw std::logic_error("Runtime::start: already started");
  started_ = true;
  fired_.resize(instances_.size());
  subscriptions_.resize(instances_.size());
  // Ranks by name: the tie-break between instances must not depend on creation order.
  std::vector<InstanceState*> by_name;
  for (auto& inst : instances_) by_name.push_back(inst.get());
  std::sort(by_name.begin(), by_name.end(),
            [](const InstanceState* a, const InstanceState* b) { return a->name < b->name; });
  for (size_t r = 0; r < by_name.size(); ++r) by_name[r]->rank = static_cast<uint32_t>(r);
  build_routes(nullptr);
  now_ = Instant{0, 0};
  for (InstanceState* inst : by_name) {
    reset(*inst);
    inst->now = now_;
    const Schedule& s = *inst->schedule;
    for (uint32_t b = 0; b < s.blocks.size(); ++b) {
      if (!s.blocks[b].info->start) continue;
      FireContext c(*inst, b);
      s.blocks[b].info->start(c);
    }
  }
}

void Runtime::push(InstanceState& inst, uint32_t block, Instant at, Value&& payload, uint64_t tag) {
  FORMICA_ASSERT(at > now_, "an event at or before now: it would run out of order");
  FORMICA_ASSERT(block < inst.schedule->blocks.size(), "an event at a block out of range");
  FORMICA_ASSERT(inst.schedule->blocks[block].info->event, "an event at a block with no event");
  uint32_t slot;
  if (free_payloads_.empty()) {
    slot = static_cast<uint32_t>(payloads_.size());
    payloads_.push_back(std::move(payload));
  } else {
    slot = free_payloads_.back();
    free_payloads_.pop_back();
    payloads_[slot] = std::move(payload);
  }
  queue_.push(Event{at, inst.rank, block, seq_++, inst.index, slot, tag});
}

void Runtime::schedule_event(InstanceState& inst, uint32_t block, Time delay, Value payload,
                             uint64_t tag) {
  Instant at =
      delay <= 0 ? Instant{inst.now.t, inst.now.microstep + 1} : Instant{inst.now.t + delay, 0};
  push(inst, block, at, std::move(payload), tag);
}

int Runtime::channel(std::string_view name) {
  auto it = channels_.find(name);
  if (it != channels_.end()) return it->second;
  int id = static_cast<int>(channels_.size());
  channels_.emplace(std::string(name), id);
  return id;
}

void Runtime::subscribe(InstanceState& inst, uint32_t block, std::string_view name) {
  int id = channel(name);
  FORMICA_ASSERT(inst.index < subscriptions_.size() && block < inst.schedule->blocks.size() &&
                     inst.schedule->blocks[block].info->event,
                 "a subscription for a block out of range or without an event function");
  auto& subs = subscriptions_[inst.index];
  if (subs.size() <= static_cast<size_t>(id)) subs.resize(static_cast<size_t>(id) + 1);
  auto& blocks = subs[static_cast<size_t>(id)];
  blocks.insert(std::upper_bound(blocks.begin(), blocks.end(), block), block);
}

bool Runtime::subscribed(InstanceId id, int ch) const {
  checked(id, "Runtime::subscribed");
  checked_channel(ch, "Runtime::subscribed");
  if (id >= subscriptions_.size()) return false;  // before start()
  const auto& subs = subscriptions_[id];
  return static_cast<size_t>(ch) < subs.size() && !subs[static_cast<size_t>(ch)].empty();
}

void Runtime::notify(InstanceId id, int ch, Time at, const Value& payload) {
  InstanceState& inst = checked(id, "Runtime::notify");
  checked_channel(ch, "Runtime::notify");
  if (bad_time(at)) [[unlikely]]
    time_error(at, "Runtime::notify", inst, "a notification");
  const Instant t = when(at);
  if (!subscribed(id, ch)) return;
  for (uint32_t block : subscriptions_[id][static_cast<size_t>(ch)]) {
    push(inst, block, t, Value(payload), 0);
  }
}

void Runtime::post(InstanceId id, uint32_t block, Time at, Value payload, uint64_t tag) {
  InstanceState& inst = checked(id, "Runtime::post");
  const Schedule& s = *inst.schedule;
  if (block >= s.blocks.size()) {
    throw std::out_of_range("Runtime::post: instance " + quoted(inst.name) + " has no block " +
                            std::to_string(block) + " (it has " + std::to_string(s.blocks.size()) +
                            ")");
  }
  if (!s.blocks[block].info->event) {
    throw std::invalid_argument("Runtime::post: " + block_str(s, block) + " of instance " +
                                quoted(inst.name) +
                                " has no event function: only a block made with on_event "
                                "takes events");
  }
  if (bad_time(at)) [[unlikely]]
    time_error(at, "Runtime::post", inst, "an event at " + block_str(s, block));
  push(inst, block, when(at), std::move(payload), tag);
}

void Runtime::post_input(InstanceId id, std::string_view input, Time at, Value v) {
  InstanceState& inst = checked(id, "Runtime::post_input");
  const Schedule& s = *inst.schedule;
  int block = s.find_input(input);
  if (block < 0) {
    throw std::invalid_argument("Runtime::post_input: instance " + quoted(inst.name) +
                                " has no input " + quoted(input) +
                                " (inputs: " + names_of(s.inputs) + ")");
  }
  const Type& type = s.meta[static_cast<size_t>(block)].outputs.at(0).type;
  // A record made with the port's own type (the usual case) is one pointer compare.
  const bool fits = v.is_record()
                        ? v.as_record().type == type || assignable(v.as_record().type, type)
                        : assignable(v.type(), type);
  if (!fits) {
    throw std::invalid_argument("Runtime::post_input: input " + quoted(input) + " of instance " +
                                quoted(inst.name) + " takes " + type.str() + ", not " + v.str() +
                                " (" + v.type().str() + ")");
  }
  if (bad_time(at)) [[unlikely]]
    time_error(at, "Runtime::post_input", inst, "a message to input " + quoted(input));
  push(inst, static_cast<uint32_t>(block), when(at), std::move(v), 0);
}

void Runtime::forward_output(InstanceState& inst, uint32_t block, const Value& v) {
  // No instance sees another's output of the same microstep.
  FORMICA_ASSERT(inst.index < routes_.size() && block < routes_[inst.index].size(),
                 "an output forwarded from a block out of range");
  const Route& route = routes_[inst.index][block];
  for (const Link& link : route.links) {
    push(*instances_[link.to], link.block, Instant{inst.now.t, inst.now.microstep + 1}, Value(v),
         0);
  }
  if (on_output_ && route.output) on_output_(inst.index, *route.output, inst.now, v);
}

void Runtime::raise_fault(InstanceState& inst, const FaultRecord& f) {
  inst.faults.push_back(f);
  if (on_fault_) on_fault_(inst.index, f);
}

std::optional<Instant> Runtime::next_event() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.top().at;
}

std::optional<InstanceId> Runtime::next_instance() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.top().instance;
}

bool Runtime::step() {
  if (!started_) start();
  if (queue_.empty()) return false;
  Event e = queue_.top();
  queue_.pop();
  FORMICA_ASSERT(e.at >= now_, "the event queue went back in time");
  FORMICA_ASSERT(queue_.empty() || !Later{}(e, queue_.top()), "the event queue is out of order");
  FORMICA_ASSERT(e.instance < instances_.size(), "an event for an instance out of range");
  FORMICA_ASSERT(e.payload < payloads_.size(), "an event payload out of range");
  Value payload = std::move(payloads_[e.payload]);
  free_payloads_.push_back(e.payload);
  now_ = e.at;
  InstanceState& inst = *instances_[e.instance];
  inst.now = e.at;
  in_wave_ = true;
  wave(inst, e.block, payload, e.tag);
  in_wave_ = false;
  return true;
}

bool Runtime::run_until(Time end) {
  if (end < now_.t) {
    throw std::invalid_argument("Runtime::run_until: " + seconds_str(end) + " is before now (" +
                                seconds_str(now_.t) + ")");
  }
  if (!started_) start();
  while (!queue_.empty() && queue_.top().at.t <= end) step();
  if (now_.t < end) now_ = Instant{end, 0};
  return !queue_.empty();
}

void Runtime::wave(InstanceState& inst, uint32_t source, const Value& payload, uint64_t tag) {
  const Schedule& s = *inst.schedule;
  FORMICA_ASSERT(source < s.blocks.size() && source < s.waves.size() && source < s.updates.size(),
                 "a wave from a block out of range");
  FORMICA_ASSERT(inst.slots.size() == s.slot_count && inst.present.size() == s.slot_count,
                 "an instance's slots do not match its schedule");
  FORMICA_ASSERT(fired_[inst.index].size() == s.blocks.size(), "fired marks out of step");
  if (++inst.epoch == 0) {
    // 2^32 waves in one instance: start the presence marks again.
    std::fill(inst.present.begin(), inst.present.end(), 0);
    std::fill(fired_[inst.index].begin(), fired_[inst.index].end(), 0);
    inst.epoch = 1;
  }
  const uint32_t epoch = inst.epoch;
  inst.wave = ++waves_;
  uint32_t* fired = fired_[inst.index].data();
  FireContext c(inst, source);
  s.blocks[source].info->event(c, payload, tag);
  fired[source] = epoch;
  const uint32_t* ready_slots = s.ready_slots.data();
  uint32_t* present = inst.present.data();
  Value* values = inst.slots.data();
  // A trace records every emit, so a traced wave takes the ordinary path only.
  const bool fuse = inst.trace == nullptr;
  const WaveStep* step = s.waves[source].data();
  const WaveStep* const last = step + s.waves[source].size();
  while (step != last) {
    if (step->run != kNoSlot && fuse) {
      const KernelRun& run = s.runs[step->run];
      const uint32_t* k = s.run_inputs.data() + run.inputs_begin;
      const uint32_t* end = k + run.inputs_count;
      while (k != end && present[*k] == epoch) ++k;
      if (k == end) {
        const KernelStep* op = s.kernel_steps.data() + run.first_kernel;
        const WaveStep* run_end = step + run.length;
        for (; step != run_end; ++step, ++op) {
          double out = op->kernel(values[op->a].as_number(), values[op->b].as_number());
          if (!std::isfinite(out)) [[unlikely]]
            break;  // the ordinary path raises the fault
          values[op->out].store_number(out);
          present[op->out] = epoch;
        }
        if (step == run_end) continue;
      }
    }
    // ready_slots lists the connected same-wave inputs only, so the firing rule is one
    // tight loop.
    const uint32_t* k = ready_slots + step->ready_begin;
    const uint32_t* end = k + step->ready_count;
    bool ready;
    if (step->rule == FireRule::All) {
      while (k != end && present[*k] == epoch) ++k;
      ready = k == end;
    } else {
      while (k != end && present[*k] != epoch) ++k;
      ready = k != end;
    }
    if (ready) {
      c.rebind(step->block);
      step->fire(c);
      fired[step->block] = epoch;
    }
    ++step;
  }
  const uint32_t* slots = s.input_slots.data();
  const unsigned char* deferred = s.input_deferred.data();
  // Second phase: state written at the end of the wave, so order never leaks into results.
  for (uint32_t b : s.updates[source]) {
    const CompiledBlock& cb = s.blocks[b];
    bool run = fired[b] == epoch;
    if (!run && cb.has_deferred) {
      for (uint32_t k = cb.in_begin; k < cb.in_begin + cb.in_count; ++k) {
        if (deferred[k] && slots[k] != kNoSlot && present[slots[k]] == epoch) {
          run = true;
          break;
        }
      }
    }
    if (!run) continue;
    c.rebind(b);
    cb.info->update(c);
  }
}

}  // namespace formica
