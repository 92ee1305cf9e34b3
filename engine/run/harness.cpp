#include "engine/run/harness.h"

#include "engine/block/block.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/trace.h"

namespace formica {

namespace {

struct HarnessSource {
  static constexpr Param<ValueList> ports{0};
  static constexpr Param<ValueList> types{1};
  static constexpr OutputArray outs{};
  static BlockInfo info();
};

BlockInfo HarnessSource::info() {
  return BlockInfo("harness.source", "Test source: emits the inputs of one wave")
      .param(ports, "ports", Type::list(Type::string()), Value(), "", "output names")
      .param(types, "types", Type::list(Type::string()), Value(), "", "output types")
      .on_ports([](PortsContext& p) {
        const auto& names = p[ports];
        const auto& types = p[HarnessSource::types];
        for (size_t i = 0; i < names.size(); ++i) {
          auto t = Type::parse(types[i].as_string());
          p.add_output(names[i].as_string(), t ? *t : Type::any());
        }
      })
      .on_event([](FireContext& c, const Value& payload, uint64_t) {
        const auto& values = payload.as_list();
        for (size_t i = 0; i < values.size(); ++i) {
          if (!values[i].is_nothing()) c.emit(outs, static_cast<int>(i), values[i]);
        }
      });
}

}  // namespace

class BlockHarness::Recorder : public TraceSink {
 public:
  void record(const TraceRecord& r) override {
    if (r.block != "dut") return;
    emissions.push_back({to_seconds(r.at.t), r.port, r.value});
    last[r.port] = r.value;
  }
  std::vector<Emission> emissions;
  std::map<std::string, Value> last;
};

BlockHarness::BlockHarness(std::string type, nlohmann::ordered_json params,
                           const BlockRegistry& registry,
                           std::map<std::string, std::string> input_types,
                           nlohmann::ordered_json variables)
    : registry_(registry), recorder_(std::make_unique<Recorder>()) {
  registry_.add(HarnessSource::info());
  const BlockInfo* info = registry_.find(type);
  if (!info) {
    diags_.add("E010", {}, "unknown block type '" + type + "'");
    return;
  }
  // The block's ports may depend on its parameters (Join, Merge): compile it once alone
  // to learn them.
  DiagramSpec probe;
  probe.format = kDiagramFormat;
  probe.name = "harness";
  BlockSpec dut;
  dut.id = "dut";
  dut.type = type;
  for (const auto& [name, value] : params.items()) {
    ParamSpec p;
    p.name = name;
    if (auto v = value_from_json(value)) p.literal = *v;
    dut.params.push_back(p);
  }
  for (const auto& [name, decl] : variables.items()) {
    DeclSpec d;
    d.name = name;
    d.type = Type::parse(decl.value("type", "number")).value_or(Type::number());
    d.value = widen(value_from_json(decl.at("initial")).value_or(Value()), d.type);
    probe.variables.push_back(d);
  }
  probe.blocks.push_back(dut);
  std::vector<PortInfo> inputs;
  {
    Diagnostics ignored;
    auto alone = compile(probe, registry_, ignored);
    if (alone) {
      inputs = alone->meta[static_cast<size_t>(alone->find_block("dut"))].inputs;
    } else {
      inputs = info->inputs;
    }
  }
  ValueList names;
  ValueList types;
  for (const auto& in : inputs) {
    input_names_.push_back(in.name);
    names.push_back(Value(in.name));
    auto it = input_types.find(in.name);
    types.push_back(Value(it != input_types.end() ? it->second : in.type.str()));
  }
  DiagramSpec spec = probe;
  BlockSpec src;
  src.id = "src";
  src.type = "harness.source";
  src.params.push_back(ParamSpec{"ports", Value::list(names), {}, {}});
  src.params.push_back(ParamSpec{"types", Value::list(types), {}, {}});
  spec.blocks.push_back(src);
  for (const auto& in : inputs) {
    spec.wires.push_back(WireSpec{{"src", in.name}, {"dut", in.name}, {}, {}});
  }
  schedule_ = compile(spec, registry_, diags_);
  if (!schedule_) return;
  source_block_ = static_cast<uint32_t>(schedule_->find_block("src"));
  runtime_ = std::make_unique<Runtime>();
  runtime_->add(schedule_, "harness");
  runtime_->set_trace(recorder_.get());
  runtime_->start();
}

BlockHarness::~BlockHarness() = default;

std::map<std::string, Value> BlockHarness::fire(const std::map<std::string, Value>& inputs,
                                                double at_seconds) {
  if (!runtime_) return {};
  if (at_seconds < 0) at_seconds = fired_once_ ? now_ + 0.1 : now_;
  fired_once_ = true;
  ValueList payload(input_names_.size());
  for (const auto& [name, value] : inputs) {
    auto it = std::find(input_names_.begin(), input_names_.end(), name);
    if (it == input_names_.end()) throw std::logic_error("harness: no input " + name);
    payload[static_cast<size_t>(it - input_names_.begin())] = value;
  }
  // Events already due run first, then the wave with these inputs.
  Time at = from_seconds(at_seconds);
  runtime_->run_until(at - 1);
  recorder_->last.clear();
  runtime_->post(0, source_block_, at, Value::list(std::move(payload)));
  runtime_->run_until(at);
  now_ = at_seconds;
  return recorder_->last;
}

std::map<std::string, Value> BlockHarness::advance(double at_seconds) {
  if (!runtime_) return {};
  recorder_->last.clear();
  runtime_->run_until(from_seconds(at_seconds));
  now_ = at_seconds;
  return recorder_->last;
}

void BlockHarness::set_services(ServiceHub* services) {
  if (runtime_) runtime_->instance(0).services = services;
}

std::map<std::string, Value> BlockHarness::notify(const std::string& channel, Value payload,
                                                  double at_seconds) {
  if (!runtime_) return {};
  Time at = from_seconds(at_seconds);
  runtime_->run_until(at - 1);
  recorder_->last.clear();
  runtime_->notify(0, runtime_->channel(channel), at, payload);
  runtime_->run_until(at);
  now_ = at_seconds;
  return recorder_->last;
}

const std::vector<BlockHarness::Emission>& BlockHarness::emissions() const {
  return recorder_->emissions;
}

std::vector<FaultRecord> BlockHarness::faults() const {
  if (!runtime_) return {};
  return runtime_->instance(0).faults;
}

}  // namespace formica
