// The runtime: one event queue in superdense time for many diagram instances. Each event
// starts one synchronous wave in one instance; blocks fire in the schedule's fixed order.
//
// Misuse of this API throws in every build, with a message naming the function, the
// instance and the block or port: std::out_of_range for an instance or block that does not
// exist, std::invalid_argument for a bad name, type or time, std::logic_error for a call
// at the wrong moment (before or after start()).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <string>
#include <vector>

#include "engine/block/fire_context.h"
#include "engine/compile/schedule.h"
#include "engine/core/time.h"
#include "engine/run/trace.h"

namespace formica {

using InstanceId = uint32_t;

/// What Runtime::replace_schedule carried from an instance's old schedule into its new one.
/// Blocks are matched by path (BlockMeta::path) and type; lists are in the new schedule's
/// order (dropped ones in the old's).
struct ScheduleReplacement {
  std::vector<std::string> kept;       // blocks with state whose state was carried over
  std::vector<std::string> retuned;    // kept with other parameters or port types
  std::vector<std::string> restarted;  // the same, restart_on_retune: started again
  std::vector<std::string> added;      // new paths (or a new type): reset and started
  std::vector<std::string> dropped;    // gone, or of another type: state and events dropped
  std::vector<std::string> variables_kept;
  std::vector<std::string> variables_reset;  // new, or their old value no longer fits
  std::vector<std::string> links_dropped;    // connections whose port is gone or misfits
  size_t events_kept = 0;
  size_t events_dropped = 0;
};

class Runtime {
 public:
  Runtime();
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  /// Adds an instance of a schedule, before start(). Names must be unique: events at the
  /// same instant are ordered by name, so the creation order never changes a result.
  InstanceId add(std::shared_ptr<const Schedule> schedule, std::string name,
                 ServiceHub* services = nullptr, uint64_t seed = 0);
  /// Messages from an output of one instance to an input of another, delivered in the next
  /// microstep; before start(). Both ports must exist and the output's type must fit the
  /// input's.
  void connect(InstanceId from, std::string_view output, InstanceId to, std::string_view input);
  /// Called for every message leaving a root output.
  using OutputFn =
      std::function<void(InstanceId, const std::string& output, Instant, const Value&)>;
  void on_output(OutputFn fn) { on_output_ = std::move(fn); }
  using FaultFn = std::function<void(InstanceId, const FaultRecord&)>;
  void on_fault(FaultFn fn) { on_fault_ = std::move(fn); }
  void set_trace(TraceSink* trace);

  /// Resets every instance and runs the blocks' start functions (clocks schedule ticks).
  /// Once only; step() and run_until() call it if you have not.
  void start();
  bool started() const { return started_; }
  /// Runs every event at or before `end` (not before now()). Returns false when the queue
  /// is empty.
  bool run_until(Time end);
  /// Runs one event (one wave). Returns false when the queue is empty.
  bool step();
  /// Time of the next event, or nothing.
  std::optional<Instant> next_event() const;
  /// The instance whose wave the next event starts, or nothing.
  std::optional<InstanceId> next_instance() const;

  // Events, after start(), at `at` (not before now(); at now() they run in the next
  // microstep).
  /// Posts an event at a block of an instance (its `event` function starts the wave).
  void post(InstanceId id, uint32_t block, Time at, Value payload, uint64_t tag = 0);
  /// Posts a message to a root input of an instance; its type must fit the input's.
  void post_input(InstanceId id, std::string_view input, Time at, Value v);
  /// The id of a notification channel ("gps", "laser", ...), made on first use.
  int channel(std::string_view name);
  /// Starts a wave at every block of the instance subscribed to the channel (none: no wave).
  void notify(InstanceId id, int channel, Time at, const Value& payload);
  bool subscribed(InstanceId id, int channel) const;

  /// Replaces a running instance's schedule between two waves (after start(), never from
  /// inside one). Every block whose path still exists with the same type keeps its state,
  /// its pending events and its subscriptions; a kept block whose parameters or port types
  /// changed is retuned (BlockInfo::on_retune) or restarted (restart_on_retune). Variables
  /// whose path still exists with a type their value fits keep it. New blocks are reset and
  /// their start functions run at now(); kept blocks' start does not run again. Connections
  /// are made again by port name. Other instances are untouched. docs/semantics.md,
  /// "Replacing a running diagram".
  ScheduleReplacement replace_schedule(InstanceId id, std::shared_ptr<const Schedule> schedule);

  Instant now() const { return now_; }
  uint64_t waves() const { return waves_; }
  size_t instance_count() const { return instances_.size(); }
  const InstanceState& instance(InstanceId id) const { return checked(id, "Runtime::instance"); }
  InstanceState& instance(InstanceId id) { return checked(id, "Runtime::instance"); }
  /// The instance's id, or -1.
  int find_instance(std::string_view name) const;

  // Used by FireContext.
  void schedule_event(InstanceState& inst, uint32_t block, Time delay, Value payload, uint64_t tag);
  void subscribe(InstanceState& inst, uint32_t block, std::string_view channel);
  void forward_output(InstanceState& inst, uint32_t block, const Value& v);
  void raise_fault(InstanceState& inst, const FaultRecord& f);

 private:
  // Events are plain data, so the queue moves them with a copy; their payloads wait in a
  // pool of their own.
  struct Event {
    Instant at;
    uint32_t rank;
    uint32_t block;
    uint64_t seq;
    uint32_t instance;
    uint32_t payload;  // into payloads_
    uint64_t tag;
  };
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      if (a.at != b.at) return a.at > b.at;
      if (a.rank != b.rank) return a.rank > b.rank;
      if (a.block != b.block) return a.block > b.block;
      return a.seq > b.seq;
    }
  };
  struct Link {
    InstanceId to;
    uint32_t block;
  };
  // A connect() call, by name: replace_schedule resolves it again.
  struct Connection {
    InstanceId from;
    std::string output;
    InstanceId to;
    std::string input;
  };
  // The instance, or std::out_of_range naming `fn`.
  InstanceState& checked(InstanceId id, const char* fn) const;
  // Whether an event from outside cannot be posted at `at`: before start(), or in the past.
  bool bad_time(Time at) const { return !started_ || at < now_.t; }
  // Throws what bad_time found, naming `fn`, the instance and `what`.
  [[noreturn]] void time_error(Time at, const char* fn, const InstanceState& inst,
                               const std::string& what) const;
  // The instant an event posted from outside at `at` runs at (at now: the next microstep).
  Instant when(Time at) const {
    return at > now_.t ? Instant{at, 0} : Instant{at, now_.microstep + 1};
  }
  int checked_channel(int channel, const char* fn) const;
  void push(InstanceState& inst, uint32_t block, Instant at, Value&& payload, uint64_t tag);
  void wave(InstanceState& inst, uint32_t source, const Value& payload, uint64_t tag);
  void reset(InstanceState& inst);
  void build_routes(std::vector<std::string>* dropped);
  // Per old block: its new index, or kNoSlot (gone, another type, restarted).
  std::vector<uint32_t> match_blocks(const Schedule& old, const Schedule& next,
                                     std::vector<unsigned char>& fresh,
                                     std::vector<unsigned char>& retune,
                                     ScheduleReplacement& report) const;
  void move_state(InstanceState& inst, const Schedule& next, const std::vector<uint32_t>& map);
  void carry_slots(InstanceState& inst, const Schedule& next, const std::vector<uint32_t>& map);
  void carry_variables(InstanceState& inst, const Schedule& next, ScheduleReplacement& report);
  void remap_events(InstanceId id, const std::vector<uint32_t>& map, ScheduleReplacement& report);
  void remap_subscriptions(InstanceId id, const std::vector<uint32_t>& map);

  std::vector<std::unique_ptr<InstanceState>> instances_;
  std::vector<std::vector<uint32_t>> fired_;  // per instance, per block: epoch it last fired
  std::vector<std::shared_ptr<const Schedule>> schedules_;
  std::priority_queue<Event, std::vector<Event>, Later> queue_;
  std::vector<Value> payloads_;
  std::vector<uint32_t> free_payloads_;
  std::vector<Connection> connections_;
  // Resolved at start(), so that a message leaving an output looks nothing up by name:
  // per instance, per block, the name of the root output it is and the links it feeds.
  struct Route {
    const std::string* output = nullptr;  // the root output this block is, if any
    std::vector<Link> links;
  };
  std::vector<std::vector<Route>> routes_;  // per instance, per block
  std::map<std::string, int, std::less<>> channels_;
  // Per instance, per channel: subscribed blocks in schedule order.
  std::vector<std::vector<std::vector<uint32_t>>> subscriptions_;
  OutputFn on_output_;
  FaultFn on_fault_;
  TraceSink* trace_ = nullptr;
  Instant now_;
  uint64_t seq_ = 0;
  uint64_t waves_ = 0;
  bool started_ = false;
  bool in_wave_ = false;
};

}  // namespace formica
