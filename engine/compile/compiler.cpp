#include "engine/compile/compiler.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <tuple>
#include <unordered_map>

#include "engine/block/fire_context.h"
#include "engine/block/setup_context.h"
#include "engine/load/loader.h"

namespace formica {

namespace {

// Outputs made in on_ports go before the implicit `error`, which stays last.
int first_dynamic_output(const BlockInfo& info) {
  int n = static_cast<int>(info.outputs.size());
  return n > 0 && info.outputs.back().is_fault ? n - 1 : n;
}

// Boundary blocks of a diagram's interface. They are not in any library: the compiler
// makes them for a diagram's declared inputs and outputs.
struct RootInput {
  static constexpr Out<Value> out{0};
  static BlockInfo info() {
    return BlockInfo("formica.input", "A message arriving at an input of the root diagram")
        .role(BlockRole::Boundary)
        .output(out, "out", Type::any())
        .on_event([](FireContext& c, const Value& payload, uint64_t) { c.emit(out, payload); });
  }
};
const BlockInfo& root_input_info() {
  static const BlockInfo info = RootInput::info();
  return info;
}

struct RootOutput {
  static constexpr In<Value> in{0};
  static BlockInfo info() {
    return BlockInfo("formica.output", "A message leaving through an output of the root diagram")
        .role(BlockRole::Boundary)
        .input(in, "in", Type::any())
        .on_fire([](FireContext& c) { c.forward_output(c[in]); });
  }
};
const BlockInfo& root_output_info() {
  static const BlockInfo info = RootOutput::info();
  return info;
}

// A sub-diagram's input or output. It disappears at compile time unless the value must be
// widened on the way (int arriving at a number port).
struct Alias {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static BlockInfo info() {
    return BlockInfo("formica.alias", "A sub-diagram boundary that widens int to number")
        .role(BlockRole::Boundary)
        .input(in, "in", Type::any())
        .output(out, "out", Type::any())
        .config<Type>()
        .on_fire([](FireContext& c) { c.emit(out, widen(c[in], c.config<Type>())); });
  }
};
const BlockInfo& alias_info() {
  static const BlockInfo info = Alias::info();
  return info;
}

// A wire's from end that names a field of the record its port carries ("law.out.left"):
// one node per distinct field, between the port and every wire that names the field. Its
// config is the path as field indexes, checked and typed in setup (Compiler::setup_field).
struct FieldPath {
  std::vector<uint32_t> index;  // "j.out.p.x": field p of j.out, then field x of that
};
struct FieldOf {
  static constexpr In<Value> in{0};
  static constexpr Out<Value> out{0};
  static BlockInfo info() {
    return BlockInfo("formica.field", "A field of the record a port carries, for a wire's from end")
        .role(BlockRole::Boundary)
        .input(in, "in", Type::any())
        .output(out, "out", Type::any())
        .config<FieldPath>()
        .on_fire([](FireContext& c) {
          const Value* v = &c[in];
          for (uint32_t i : c.config<FieldPath>().index) v = &v->field(i);
          c.emit(out, *v);
        });
  }
};
const BlockInfo& field_info() {
  static const BlockInfo info = FieldOf::info();
  return info;
}

// Diagrams on the stack of sub-diagrams are compared by canonical path: "./x.diagram.json"
// and "/abs/x.diagram.json" are the same file when a diagram uses itself.
std::string canonical_key(const std::string& path) {
  return canonical_path(path);
}

// The files a sub-diagram block's type may name, beside the diagram that uses it.
std::vector<std::filesystem::path> sub_diagram_candidates(const std::string& type,
                                                          const std::string& from_file) {
  namespace fs = std::filesystem;
  fs::path dir = from_file.empty() ? fs::current_path() : fs::path(from_file).parent_path();
  std::vector<fs::path> candidates;
  if (type.size() > 13 && type.ends_with(".diagram.json")) {
    candidates.push_back(dir / type);
  } else if (is_valid_id(type)) {
    candidates.push_back(dir / (type + ".diagram.json"));
  }
  return candidates;
}

std::string wire_text(const WireSpec& w) {
  return endpoint_text(w.from) + " -> " + endpoint_text(w.to);
}

// For did-you-mean in messages only.
std::vector<std::string> port_names(const std::vector<PortInfo>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return names;
}
std::vector<std::string> interface_names(const std::map<std::string, int>& ports) {
  std::vector<std::string> names;
  for (const auto& [k, v] : ports) names.push_back(k);
  return names;
}

}  // namespace

struct CompileNode {
  /// A block of a diagram, or a declared input or output of the root diagram or of a
  /// sub-diagram (an alias: removed once typed, unless it must widen what passes), or the
  /// field a wire's from end names (its input's wire is the first wire that names it).
  enum class Role { Block, RootInput, RootOutput, SubInput, SubOutput, Field };
  struct Source {
    int node = -1;
    int port = -1;
    SourceRef loc;                   // the wire's "to" end
    const WireSpec* wire = nullptr;  // the wire as written, or null for a flow.notify's own
    std::string implicit_wire;       // that one's text, "done -> outputs.done"

    // "a.out -> b.in", for messages: made only when one is.
    std::string wire_text() const { return wire ? formica::wire_text(*wire) : implicit_wire; }
  };

  const BlockInfo* info = nullptr;
  Role role = Role::Block;
  std::string path;
  std::string type_name;  // as written (a block type or a sub-diagram's)
  SourceRef loc;
  int level = 0;
  std::vector<Value> params;
  std::vector<bool> given;
  std::vector<SourceRef> param_locs;
  std::vector<PortInfo> inputs;
  std::vector<PortInfo> outputs;
  std::vector<Source> in_from;  // per input
  std::vector<Type> in_types;   // per input, the producer's type
  std::shared_ptr<const void> config;
  bool removed = false;      // aliases eliminated after typing
  bool dead = false;         // can never fire (unwired required input)
  bool broken_wire = false;  // a wire into it was reported: no W026 or E062 about its inputs
  bool setup_failed = false;
  bool setup_done = false;

  bool is_source() const { return info && info->event; }
  bool is_alias() const { return role == Role::SubInput || role == Role::SubOutput; }
};

struct Level {
  std::string prefix;
  uint32_t var_base = 0;
  std::vector<std::pair<std::string, Type>> vars;
  std::vector<expr::ScopeParam> params;  // with the values of this use of the diagram
};

// A diagram's inputs and outputs as nodes: those of the diagram being flattened, or of a
// sub-diagram block in it.
struct DiagramInterface {
  std::map<std::string, int> inputs;   // name -> boundary node
  std::map<std::string, int> outputs;  // name -> boundary node
};

// What a block id of a diagram stands for while its wires are resolved.
struct LocalBlock {
  int node = -1;  // a plain block
  bool is_sub = false;
  bool failed = false;  // not made (unknown type, recursion): reported, and so are its wires
  DiagramInterface sub;
};

// One diagram being flattened: the root, or one use of a sub-diagram.
struct FlattenScope {
  const DiagramSpec& spec;
  const std::string& prefix;  // of its paths: "" for the root, "nav/" in block nav
  const std::vector<Value>& param_values;
  bool root = false;
  int level = 0;
  std::vector<bool> used;  // per declared parameter: referenced by a block
  DiagramInterface own;
  // Keyed by views of the spec's ids, which outlive the scope; only looked up, never
  // walked, so its order cannot reach the schedule.
  std::unordered_map<std::string_view, LocalBlock> local;
  std::vector<std::pair<int, std::string>> notifies;  // node, output name
  // The declared parameters by name, built once: a "$name" or param.X costs one lookup.
  std::unordered_map<std::string_view, size_t> param_index;
  // Per misspelt interface port (of inputs or outputs) the one it probably meant: one search
  // per distinct name, however many wires repeat it.
  mutable std::map<std::pair<bool, std::string>, std::string> meant;

  const DeclSpec* find_param(std::string_view name) const {
    auto it = param_index.find(name);
    return it == param_index.end() ? nullptr : &spec.params[it->second];
  }
  // For hints only: made for the first diagnostic kept that needs it, then kept.
  const std::vector<std::string>& block_ids() const {
    if (ids.empty()) {
      for (const auto& b : spec.blocks) ids.push_back(b.id);
    }
    return ids;
  }
  mutable std::vector<std::string> ids;
};

// A port of a node; node -1 for none.
struct PortRef {
  int node = -1;
  int port = -1;
};

class Compiler {
 public:
  Compiler(const BlockRegistry& registry, Diagnostics& diags)
      : registry_(registry), diags_(diags) {}

  std::shared_ptr<const Schedule> run(const DiagramSpec& root, const CompileOptions& options);

  // Used by the contexts.
  Diagnostics& diags() { return diags_; }
  const CompileOptions& options() const { return *options_; }
  const Level& level(const CompileNode& n) const { return levels_[n.level]; }
  CompileNode& node(int i) { return nodes_[i]; }

 private:
  // Flattening: a diagram's nodes, and those of its sub-diagrams, with their wires. Returns
  // the diagram's interface.
  DiagramInterface flatten(const DiagramSpec& spec, const std::string& prefix,
                           const std::vector<Value>& param_values, bool root,
                           std::vector<std::string>& stack);
  int add_level(const DiagramSpec& spec, const std::string& prefix);
  void add_interface(FlattenScope& scope);
  int add_boundary(const FlattenScope& scope, const DeclSpec& d, bool input);
  LocalBlock add_block(FlattenScope& scope, const BlockSpec& b, std::vector<std::string>& stack);
  LocalBlock add_sub_diagram(FlattenScope& scope, const BlockSpec& b,
                             std::vector<std::string>& stack);
  void report_unknown_type(const BlockSpec& b, const std::string& path);
  std::vector<Value> sub_param_values(FlattenScope& scope, const BlockSpec& b,
                                      const DiagramSpec& sub);
  int add_block_node(FlattenScope& scope, const BlockSpec& b, const BlockInfo& info);
  bool set_block_params(FlattenScope& scope, const BlockSpec& b, CompileNode& n);
  void set_edited_params(FlattenScope& scope, const BlockSpec& b, CompileNode& n);
  void connect_notifies(const FlattenScope& scope);
  struct WireEnd;
  static const WireEnd kFromEnd;
  static const WireEnd kToEnd;
  PortRef resolve_end(const FlattenScope& scope, const WireSpec& w, const WireEnd& end);
  PortRef field_of(const FlattenScope& scope, const WireSpec& w, PortRef port);
  bool setup_field(CompileNode& n);
  void add_wire(const FlattenScope& scope, const WireSpec& w);
  void mark_params_read(FlattenScope& scope, const Value& expression);
  void report_unused_params(const FlattenScope& scope);
  std::optional<Value> resolve_param(const ParamSpec& p, FlattenScope& scope,
                                     const std::string& block_path);
  bool check_param_value(Value& v, const Type& type, const ParamInfo* range,
                         const std::string& name, const std::string& block_id,
                         const std::string& block_path, const SourceRef& loc);
  const DiagramSpec* load_sub(const std::string& path);
  // A sub-diagram type's file and its canonical key, looked up on disk once per distinct
  // (type, diagram file): {"", ""} when it names none.
  struct SubFile {
    std::string path;
    std::string key;
  };
  const SubFile& find_sub_file(const std::string& type, const std::string& from_file);
  const std::vector<std::string>& catalog_names();
  // E016 (once) when `more` blocks would take the flattened diagram past its limit.
  bool too_many_blocks(const SourceRef& loc, size_t more, const std::string& path);
  bool too_large_ = false;
  int add_node(CompileNode n) {
    nodes_.push_back(std::move(n));
    return static_cast<int>(nodes_.size()) - 1;
  }
  void connect(int from_node, int from_port, int to_node, int to_port, const SourceRef& loc,
               const WireSpec* wire, std::string implicit_wire = {});

  bool sort(std::vector<int>& order);
  std::vector<int> typing_order(const std::vector<int>& order) const;
  void report_cycle(const std::vector<int>& remaining);
  void setup_all(const std::vector<int>& order);
  void report_mismatch(const CompileNode& n, size_t k, const Type& arriving, bool suggest_cast);
  void eliminate_aliases(const std::vector<int>& order);
  // Schedule::aliases: each removed boundary's path and the slot its value comes from.
  void record_aliases(Schedule& s, const std::vector<uint32_t>& out_begin) const;
  std::shared_ptr<Schedule> build(const std::vector<int>& order, const std::string& name);
  void analyse_waves(Schedule& s, const std::vector<int>& order);
  // Stamps for fuse_runs: the run a block belongs to, and the run that already takes a slot
  // from outside. Run ids are unique across sources, so one pair serves every source.
  struct RunStamps {
    std::vector<uint32_t> member_of;  // per block
    std::vector<uint32_t> taken_by;   // per slot
  };
  static void fuse_runs(Schedule& s, std::vector<WaveStep>& steps, RunStamps& stamps);

  // CompileOptions::block_params for the block at `path`, checked against its parameters
  // (`info` for a library block, `decls` for a sub-diagram): the values, by position.
  std::vector<std::pair<size_t, Value>> edited_params(const std::string& path,
                                                      const std::string& what,
                                                      const std::vector<std::string>& names,
                                                      const std::vector<Type>& types,
                                                      const BlockInfo* info, const SourceRef& loc);
  void report_unknown_edited_blocks();

  const BlockRegistry& registry_;
  Diagnostics& diags_;
  const CompileOptions* options_ = nullptr;
  std::set<std::string> edited_blocks_;   // block_params paths that named a block
  std::vector<std::string> block_paths_;  // every block and sub-diagram block, for hints
  std::vector<CompileNode> nodes_;
  std::vector<Level> levels_;
  uint32_t var_count_ = 0;
  std::vector<VariableInfo> variables_;
  std::map<std::string, std::unique_ptr<DiagramSpec>> sub_cache_;
  std::map<std::pair<std::string, std::string>, SubFile> sub_files_;
  std::vector<std::string> catalog_names_;  // the registry's, made on first use
  std::vector<std::pair<std::string, int>> root_inputs_;
  std::vector<std::pair<std::string, int>> root_outputs_;
  // The node of each field a wire's from end names, by (producer node, port, field path).
  // Only looked up, so its order cannot reach the schedule.
  std::map<std::tuple<int, int, std::vector<std::string>>, int> field_nodes_;
};

// ------------------------------------------------------------------------------------------
// Contexts

const Value& PortsContext::param(int i) const {
  return node_.params.at(i);
}
SourceLoc PortsContext::param_loc(int i) const {
  return node_.param_locs.at(i);
}
void PortsContext::add_input(std::string name, Type t, std::string doc, bool deferred) {
  for (const auto& p : node_.inputs) {
    if (p.name == name) {
      error("E025", "block '" + node_.path + "' would have two inputs named '" + name + "'");
      return;
    }
  }
  node_.inputs.push_back({std::move(name), std::move(t), std::move(doc), deferred, deferred});
}
void PortsContext::add_output(std::string name, Type t, std::string doc) {
  for (const auto& p : node_.outputs) {
    if (p.name == name) {
      error("E025", "block '" + node_.path + "' would have two outputs named '" + name + "'");
      return;
    }
  }
  // Dynamic outputs go before the implicit `error`, so `error` stays last.
  auto at = node_.outputs.end();
  if (!node_.outputs.empty() && node_.outputs.back().is_fault) --at;
  node_.outputs.insert(at, {std::move(name), std::move(t), std::move(doc), false, false});
}
void PortsContext::error(std::string_view code, std::string message, std::string hint,
                         const SourceLoc* at) {
  compiler_.diags().add(code, at ? *at : node_.loc.loc(), std::move(message), std::move(hint),
                        node_.path);
}

const std::string& SetupContext::path() const {
  return node_.path;
}
SourceLoc SetupContext::loc() const {
  return node_.loc;
}
bool SetupContext::for_running() const {
  return compiler_.options().for_running;
}
const Value& SetupContext::param(int i) const {
  return node_.params.at(i);
}
bool SetupContext::param_given(int i) const {
  return node_.given.at(i);
}
SourceLoc SetupContext::param_loc(int i) const {
  return node_.param_locs.at(i);
}
int SetupContext::input_count() const {
  return static_cast<int>(node_.inputs.size());
}
const PortInfo& SetupContext::input(int i) const {
  return node_.inputs.at(i);
}
bool SetupContext::connected(int i) const {
  return node_.in_from.at(i).node >= 0;
}
const Type& SetupContext::input_type(int i) const {
  if (!connected(i)) return node_.inputs.at(i).type;
  // A deferred input's producer may come later in the order (a cycle through state).
  if (node_.inputs[i].deferred && !compiler_.node(node_.in_from[i].node).setup_done) {
    return node_.inputs.at(i).type;
  }
  return node_.in_types.at(i);
}
void SetupContext::set_input_type(int i, Type t) {
  node_.inputs.at(i).type = std::move(t);
}
int SetupContext::output_count() const {
  return static_cast<int>(node_.outputs.size());
}
const PortInfo& SetupContext::output(int o) const {
  return node_.outputs.at(o);
}
void SetupContext::set_output_type(int o, Type t) {
  node_.outputs.at(o).type = std::move(t);
}
int SetupContext::size(InputArray) const {
  return input_count() - static_cast<int>(node_.info->inputs.size());
}
const PortInfo& SetupContext::port(InputArray, int i) const {
  return input(static_cast<int>(node_.info->inputs.size()) + i);
}
bool SetupContext::connected(InputArray, int i) const {
  return connected(static_cast<int>(node_.info->inputs.size()) + i);
}
const Type& SetupContext::input_type(InputArray, int i) const {
  return input_type(static_cast<int>(node_.info->inputs.size()) + i);
}
int SetupContext::size(OutputArray) const {
  return output_count() - static_cast<int>(node_.info->outputs.size());
}
void SetupContext::set_output_type(OutputArray a, int i, Type t) {
  if (i < 0 || i >= size(a))
    descriptor_error(node_.info->type, "setup types an output array item past its end");
  set_output_type(first_dynamic_output(*node_.info) + i, std::move(t));
}
int SetupContext::variable_index(std::string_view name) const {
  const auto& vars = compiler_.level(node_).vars;
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].first == name) return static_cast<int>(i);
  }
  return -1;
}
const Type& SetupContext::variable_type(int local) const {
  return compiler_.level(node_).vars.at(local).second;
}
std::vector<std::string> SetupContext::variable_names() const {
  std::vector<std::string> names;
  for (const auto& v : compiler_.level(node_).vars) names.push_back(v.first);
  return names;
}
std::vector<std::pair<std::string, Type>> SetupContext::variables() const {
  return compiler_.level(node_).vars;
}
uint32_t SetupContext::variable_global(int local) const {
  return compiler_.level(node_).var_base + static_cast<uint32_t>(local);
}
expr::Scope SetupContext::expression_scope(const Type& value_type) const {
  const Level& level = compiler_.level(node_);
  return expr::Scope{.value_type = value_type, .state = level.vars, .params = level.params};
}
void SetupContext::error(std::string_view code, std::string message, std::string hint,
                         const SourceLoc* at) {
  compiler_.diags().add(code, at ? *at : node_.loc.loc(), std::move(message), std::move(hint),
                        node_.path);
}
Diagnostics& SetupContext::diagnostics() {
  return compiler_.diags();
}
void SetupContext::set_config_ptr(std::shared_ptr<const void> p, const std::type_info& type) {
  const std::type_info* declared = node_.info->config_type;
  if (!declared || *declared != type) {
    descriptor_error(node_.info->type,
                     std::string("setup builds a config of type ") + type.name() +
                         (declared ? std::string(" but the descriptor declares ") + declared->name()
                                   : std::string(" but declares none (config<T>())")));
  }
  node_.config = std::move(p);
}

// ------------------------------------------------------------------------------------------
// Flattening

namespace {
std::atomic<uint64_t> sub_file_lookups{0};
}  // namespace

uint64_t sub_diagram_file_lookups() {
  return sub_file_lookups.load(std::memory_order_relaxed);
}

const Compiler::SubFile& Compiler::find_sub_file(const std::string& type,
                                                 const std::string& from_file) {
  auto [it, made] = sub_files_.try_emplace({type, from_file});
  if (!made) return it->second;
  sub_file_lookups.fetch_add(1, std::memory_order_relaxed);
  for (const auto& c : sub_diagram_candidates(type, from_file)) {
    std::error_code ec;
    const std::string path = c.lexically_normal().string();
    if (overlay_text(options_->files, path) || std::filesystem::is_regular_file(c, ec)) {
      it->second = {path, canonical_key(path)};
      break;
    }
  }
  return it->second;
}

bool Compiler::too_many_blocks(const SourceRef& loc, size_t more, const std::string& path) {
  if (!too_large_ && nodes_.size() + more <= options_->max_blocks) return false;
  if (!too_large_) {
    diags_.add("E016", loc,
               "with this sub-diagram the diagram would have more than " +
                   std::to_string(options_->max_blocks) + " blocks",
               "every use of a sub-diagram copies its blocks; use it fewer times, or nest less",
               path);
  }
  too_large_ = true;
  return true;
}

const std::vector<std::string>& Compiler::catalog_names() {
  if (catalog_names_.empty()) catalog_names_ = registry_.names();
  return catalog_names_;
}

std::string type_mismatch_reason(const Type& from, const Type& to, const std::string& input) {
  return from.short_str() + " does not fit " +
         (input.empty() ? "a " + to.short_str() + " input"
                        : "input '" + input + "' (" + to.short_str() + ")");
}

std::string type_mismatch_hint(const Type& from, const Type& to, bool suggest_cast) {
  bool narrowing = from.kind() == Kind::Number && to.kind() == Kind::Int;
  return suggest_cast && narrowing ? "number does not narrow to int silently; convert with a "
                                     "flow.calculate \"(int)value\""
                                   : "int widens to number; nothing else converts silently";
}

std::string find_sub_diagram_file(const std::string& type, const std::string& from_file) {
  for (const auto& c : sub_diagram_candidates(type, from_file)) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return {};
}

std::string canonical_path(const std::string& path) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : canonical.lexically_normal().string();
}

const std::string* overlay_text(const std::map<std::string, std::string>& files,
                                const std::string& path) {
  if (files.empty()) return nullptr;
  auto it = files.find(path);
  if (it != files.end()) return &it->second;
  const std::string key = canonical_path(path);
  for (const auto& [file, text] : files) {
    if (canonical_path(file) == key) return &text;
  }
  return nullptr;
}

const DiagramSpec* Compiler::load_sub(const std::string& path) {
  auto it = sub_cache_.find(path);
  if (it != sub_cache_.end()) return it->second.get();
  Diagnostics local;
  const std::string* text = overlay_text(options_->files, path);
  auto spec = text ? load_diagram_text(*text, path, local) : load_diagram_file(path, local);
  diags_.append(local);
  std::unique_ptr<DiagramSpec> owned =
      spec && !local.has_errors() ? std::make_unique<DiagramSpec>(std::move(*spec)) : nullptr;
  const DiagramSpec* raw = owned.get();
  sub_cache_[path] = std::move(owned);
  return raw;
}

bool Compiler::check_param_value(Value& v, const Type& type, const ParamInfo* info,
                                 const std::string& name, const std::string& block_id,
                                 const std::string& block_path, const SourceRef& loc) {
  if (!assignable(v.type(), type) ||
      (v.is_list() && v.as_list().empty() && type.kind() != Kind::List)) {
    diags_.add("E031", loc,
               "parameter '" + name + "' of block '" + block_id + "' must be " + type.short_str() +
                   ", not " + v.type().short_str() + " (" + v.str() + ")",
               info && !info->doc.empty() ? name + ": " + info->doc : std::string(), block_path);
    return false;
  }
  v = widen(v, type);
  if (info && info->has_range() && v.is_numeric()) {
    double x = v.as_number();
    bool below = info->min_exclusive ? !(x > info->min) : !(x >= info->min);
    bool above = info->max_exclusive ? !(x < info->max) : !(x <= info->max);
    if (below || above || std::isnan(x)) {
      diags_.add("E032", loc,
                 "parameter '" + name + "' of block '" + block_id + "' is " + v.str() +
                     (info->unit.empty() ? "" : " " + info->unit) + ", outside " +
                     info->range_str(),
                 name + ": " + info->doc, block_path);
      return false;
    }
  }
  return true;
}

std::optional<Value> Compiler::resolve_param(const ParamSpec& p, FlattenScope& scope,
                                             const std::string& block_path) {
  if (!p.is_reference()) return p.literal;
  const DiagramSpec& spec = scope.spec;
  if (const DeclSpec* d = scope.find_param(p.reference)) {
    const size_t i = static_cast<size_t>(d - spec.params.data());
    scope.used[i] = true;
    // No value: the declaration is invalid, and reported where it is written.
    if (scope.param_values[i].is_nothing()) return std::nullopt;
    return scope.param_values[i];
  }
  diags_.add(
      "E034", p.loc,
      "'$" + p.reference + "' names no parameter of diagram '" +
          (spec.name.empty() ? spec.file : spec.name) + "'",
      [&] {
        std::vector<std::string> declared;
        for (const auto& d : spec.params) declared.push_back(d.name);
        return declared.empty() ? "declare it in the diagram's \"params\""
                                : did_you_mean(p.reference, declared, "a declared parameter");
      },
      block_path);
  return std::nullopt;
}

void Compiler::connect(int from_node, int from_port, int to_node, int to_port, const SourceRef& loc,
                       const WireSpec* wire, std::string implicit_wire) {
  auto& slot = nodes_[to_node].in_from[to_port];
  if (slot.node >= 0) {
    diags_.add("E024", loc,
               "input '" + nodes_[to_node].inputs[to_port].name + "' of '" + nodes_[to_node].path +
                   "' is already wired (" + slot.wire_text() + ")",
               "an input takes one wire; combine streams with flow.merge or flow.join",
               nodes_[to_node].path);
    return;
  }
  slot = {from_node, from_port, loc, wire, std::move(implicit_wire)};
}

int Compiler::add_level(const DiagramSpec& spec, const std::string& prefix) {
  const int index = static_cast<int>(levels_.size());
  Level level{prefix, var_count_, {}};
  for (const auto& v : spec.variables) {
    level.vars.emplace_back(v.name, v.type);
    variables_.push_back({prefix + v.name, v.type, v.value});
  }
  var_count_ += static_cast<uint32_t>(spec.variables.size());
  levels_.push_back(std::move(level));
  return index;
}

// A declared input or output of the diagram: a root boundary block, or an alias that
// eliminate_aliases removes again.
int Compiler::add_boundary(const FlattenScope& scope, const DeclSpec& d, bool input) {
  CompileNode n;
  if (input) {
    n.role = scope.root ? CompileNode::Role::RootInput : CompileNode::Role::SubInput;
    n.info = scope.root ? &root_input_info() : &alias_info();
  } else {
    n.role = scope.root ? CompileNode::Role::RootOutput : CompileNode::Role::SubOutput;
    n.info = scope.root ? &root_output_info() : &alias_info();
  }
  n.path = scope.prefix + (input ? kInputsId : kOutputsId) + "." + d.name;
  n.loc = d.loc;
  n.level = scope.level;
  // A root input is a source: it has no input of its own; a root output forwards.
  if (!input || !scope.root) n.inputs.push_back({"in", d.type, d.doc});
  if (input || !scope.root) n.outputs.push_back({"out", d.type, d.doc});
  n.in_from.resize(n.inputs.size());
  return add_node(std::move(n));
}

void Compiler::add_interface(FlattenScope& scope) {
  for (const auto& d : scope.spec.inputs) {
    const int node = add_boundary(scope, d, true);
    scope.own.inputs[d.name] = node;
    if (scope.root) root_inputs_.emplace_back(d.name, node);
  }
  for (const auto& d : scope.spec.outputs) {
    const int node = add_boundary(scope, d, false);
    scope.own.outputs[d.name] = node;
    if (scope.root) root_outputs_.emplace_back(d.name, node);
  }
}

LocalBlock Compiler::add_block(FlattenScope& scope, const BlockSpec& b,
                               std::vector<std::string>& stack) {
  if (b.type.empty()) {
    // The loader reports a missing type (E014); a spec made in code may not have.
    if (!diags_.has_errors()) {
      diags_.add("E014", b.loc, "block '" + b.id + "' has no type", {}, scope.prefix + b.id);
    }
    return LocalBlock{.failed = true};
  }
  const BlockInfo* info = registry_.find(b.type);
  if (!info) return add_sub_diagram(scope, b, stack);
  if (info->is_layout_only) return LocalBlock{};
  const int index = add_block_node(scope, b, *info);
  if (info->sends_to_diagram_output()) {
    const Value& out = nodes_[index].params[0];
    if (out.is_string()) scope.notifies.emplace_back(index, out.as_string());
  }
  return LocalBlock{.node = index};
}

void Compiler::report_unknown_type(const BlockSpec& b, const std::string& path) {
  diags_.add(
      "E010", b.type_loc, "unknown block type '" + b.type + "'",
      [&] {
        const std::string best = closest_name(b.type, catalog_names());
        return best.empty()
                   ? "not a block type (see `formica blocks`) nor a diagram file beside this one"
                   : "did you mean '" + best + "'?";
      },
      path);
}

LocalBlock Compiler::add_sub_diagram(FlattenScope& scope, const BlockSpec& b,
                                     std::vector<std::string>& stack) {
  const std::string path = scope.prefix + b.id;
  const SubFile& found = find_sub_file(b.type, scope.spec.file);
  if (found.path.empty()) {
    report_unknown_type(b, path);
    return LocalBlock{.failed = true};
  }
  const std::string& file = found.path;
  const std::string& key = found.key;
  if (std::find(stack.begin(), stack.end(), key) != stack.end()) {
    std::string chain;
    for (const auto& f : stack) chain += std::filesystem::path(f).filename().string() + " -> ";
    diags_.add("E060", b.type_loc,
               "diagram '" + b.type + "' uses itself: " + chain +
                   std::filesystem::path(file).filename().string(),
               "a diagram cannot contain itself; loop with flow.wait or a variable instead", path);
    return LocalBlock{.failed = true};
  }
  const DiagramSpec* sub = load_sub(file);
  if (!sub || stack.size() > 64) {
    if (sub) diags_.add("E060", b.type_loc, "diagrams nested more than 64 deep", {}, path);
    return LocalBlock{.failed = true};  // a failed load reported its own errors
  }
  if (too_many_blocks(b.type_loc, sub->blocks.size(), path)) return LocalBlock{.failed = true};
  const std::vector<Value> sub_values = sub_param_values(scope, b, *sub);
  stack.push_back(key);
  LocalBlock lb{.is_sub = true};
  lb.sub = flatten(*sub, path + "/", sub_values, false, stack);
  stack.pop_back();
  return lb;
}

// A sub-diagram's parameters: declared defaults, overridden by the block's params.
std::vector<Value> Compiler::sub_param_values(FlattenScope& scope, const BlockSpec& b,
                                              const DiagramSpec& sub) {
  const std::string path = scope.prefix + b.id;
  std::vector<Value> values;
  for (const auto& d : sub.params) values.push_back(d.value);
  std::vector<std::string> declared;
  for (const auto& d : sub.params) declared.push_back(d.name);
  for (const auto& p : b.params) {
    auto it = std::find(declared.begin(), declared.end(), p.name);
    if (it == declared.end()) {
      diags_.add(
          "E030", p.loc, "diagram '" + b.type + "' has no parameter '" + p.name + "'",
          [&] { return did_you_mean(p.name, declared, "one of its parameters"); }, path);
      continue;
    }
    auto v = resolve_param(p, scope, path);
    if (!v) continue;
    size_t k = static_cast<size_t>(it - declared.begin());
    if (check_param_value(*v, sub.params[k].type, nullptr, p.name, b.id, path, p.loc)) {
      values[k] = *v;
    }
  }
  if (options_->block_params.empty()) return values;
  std::vector<Type> types;
  for (const auto& d : sub.params) types.push_back(d.type);
  for (auto& [k, v] :
       edited_params(path, "diagram '" + b.type + "'", declared, types, nullptr, b.loc)) {
    values[k] = std::move(v);
  }
  return values;
}

std::vector<std::pair<size_t, Value>> Compiler::edited_params(
    const std::string& path, const std::string& what, const std::vector<std::string>& names,
    const std::vector<Type>& types, const BlockInfo* info, const SourceRef& loc) {
  block_paths_.push_back(path);
  std::vector<std::pair<size_t, Value>> out;
  auto it = options_->block_params.find(path);
  if (it == options_->block_params.end()) return out;
  edited_blocks_.insert(path);
  const std::string id = path.substr(path.rfind('/') + 1);
  for (const auto& [name, value] : it->second) {
    auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) {
      diags_.add(
          "E030", loc, what + " has no parameter '" + name + "'",
          [&, &name = name] {  // a structured binding is captured by name (clang 14)
            return names.empty() ? what + " takes no parameters"
                                 : did_you_mean(name, names, "one of its parameters");
          },
          path);
      continue;
    }
    const size_t k = static_cast<size_t>(at - names.begin());
    Value v = value;
    if (check_param_value(v, types[k], info ? &info->params[k] : nullptr, name, id, path, loc)) {
      out.emplace_back(k, std::move(v));
    }
  }
  return out;
}

void Compiler::report_unknown_edited_blocks() {
  for (const auto& [path, params] : options_->block_params) {
    if (edited_blocks_.count(path)) continue;
    diags_.add(
        "E030", options_->params_loc,
        "the diagram has no block '" + path + "' whose parameters could be set",
        [&, &path = path] {
          return did_you_mean(path, block_paths_, "a block path (ids joined by \"/\")");
        },
        path);
  }
}

int Compiler::add_block_node(FlattenScope& scope, const BlockSpec& b, const BlockInfo& info) {
  CompileNode n;
  n.info = &info;
  n.path = scope.prefix + b.id;
  n.type_name = b.type;
  n.loc = b.loc;
  n.level = scope.level;
  const bool params_ok = set_block_params(scope, b, n);
  n.inputs = info.inputs;
  n.outputs = info.outputs;
  if (info.ports && params_ok) {
    PortsContext pc(*this, n);
    info.ports(pc);
  }
  if (!params_ok) n.setup_failed = true;
  n.in_from.resize(n.inputs.size());
  return add_node(std::move(n));
}

// The block's parameters as given, resolved and checked, and the defaults of the others.
// False when one is missing or invalid (reported).
bool Compiler::set_block_params(FlattenScope& scope, const BlockSpec& b, CompileNode& n) {
  const BlockInfo& info = *n.info;
  n.params.resize(info.params.size());
  n.given.assign(info.params.size(), false);
  n.param_locs.assign(info.params.size(), b.loc);
  for (const auto& p : b.params) {
    int k = info.param_index(p.name);
    if (k < 0) {
      diags_.add(
          "E030", p.loc, "block type " + info.type + " has no parameter '" + p.name + "'",
          [&] {
            std::vector<std::string> param_names;
            for (const auto& q : info.params) param_names.push_back(q.name);
            return param_names.empty() ? info.type + " takes no parameters"
                                       : did_you_mean(p.name, param_names, "one of");
          },
          n.path);
      continue;
    }
    auto v = resolve_param(p, scope, n.path);
    if (v && info.params[k].expression) mark_params_read(scope, *v);
    n.param_locs[k] = p.loc;
    n.given[k] = true;  // when it is not valid, reported; not also reported missing
    if (v &&
        check_param_value(*v, info.params[k].type, &info.params[k], p.name, b.id, n.path, p.loc)) {
      n.params[k] = *v;
    }
  }
  if (!options_->block_params.empty()) set_edited_params(scope, b, n);
  bool params_ok = true;
  for (size_t k = 0; k < info.params.size(); ++k) {
    if (n.given[k]) {
      if (n.params[k].is_nothing()) params_ok = false;
      continue;
    }
    if (info.params[k].required()) {
      diags_.add(
          "E033", b.loc,
          "block '" + b.id + "' (" + info.type + ") needs parameter '" + info.params[k].name + "'",
          info.params[k].name + ": " + info.params[k].doc, n.path);
      params_ok = false;
    } else {
      n.params[k] = info.params[k].default_value;
    }
  }
  return params_ok;
}

// CompileOptions::block_params over the block's parameters.
void Compiler::set_edited_params(FlattenScope& scope, const BlockSpec& b, CompileNode& n) {
  const BlockInfo& info = *n.info;
  std::vector<std::string> names;
  std::vector<Type> types;
  for (const auto& q : info.params) {
    names.push_back(q.name);
    types.push_back(q.type);
  }
  for (auto& [k, v] :
       edited_params(n.path, "block type " + info.type, names, types, &info, b.loc)) {
    if (info.params[k].expression) mark_params_read(scope, v);
    n.given[k] = true;
    n.params[k] = std::move(v);
  }
}

// flow.notify / flow.reply: feed the diagram's named output.
void Compiler::connect_notifies(const FlattenScope& scope) {
  const auto& outputs = scope.own.outputs;
  for (const auto& [index, name] : scope.notifies) {
    auto it = outputs.find(name);
    if (it == outputs.end()) {
      diags_.add(
          "E061", nodes_[index].param_locs[0],
          "'" + nodes_[index].path + "' sends to output '" + name +
              "', which the diagram does not declare",
          [&, &name = name] {
            return outputs.empty()
                       ? "declare it in the diagram's \"outputs\""
                       : did_you_mean(name, interface_names(outputs), "a declared output");
          },
          nodes_[index].path);
      continue;
    }
    connect(index, 0, it->second, 0, nodes_[index].loc, nullptr,
            nodes_[index].path + " -> outputs." + name);
  }
}

// What differs between the two ends of a wire: the producing end names the diagram's
// inputs or a block's output, the consuming end the diagram's outputs or a block's input.
struct Compiler::WireEnd {
  Endpoint WireSpec::*endpoint;
  SourceRef WireSpec::*loc;
  std::string_view own;    // the side of the diagram's interface this end may name
  std::string_view other;  // and the side it may not
  std::map<std::string, int> DiagramInterface::*interface_ports;  // of the diagram itself
  std::map<std::string, int> DiagramInterface::*sub_ports;        // of a sub-diagram block
  std::vector<PortInfo> CompileNode::*block_ports;
  const char* code;       // a port that is not there, or on the wrong side
  const char* interface;  // "input": "the diagram has no input 'x'"
  const char* port;       // "output": "block 'b' has no output 'x'"
  const char* verb;       // "start": "a wire cannot start at", "wire ... starts at"
  const char* other_hint;
};

const Compiler::WireEnd Compiler::kFromEnd{.endpoint = &WireSpec::from,
                                           .loc = &WireSpec::from_loc,
                                           .own = kInputsId,
                                           .other = kOutputsId,
                                           .interface_ports = &DiagramInterface::inputs,
                                           .sub_ports = &DiagramInterface::outputs,
                                           .block_ports = &CompileNode::outputs,
                                           .code = "E022",
                                           .interface = "input",
                                           .port = "output",
                                           .verb = "start",
                                           .other_hint = "wire into \"outputs.NAME\" instead"};
const Compiler::WireEnd Compiler::kToEnd{.endpoint = &WireSpec::to,
                                         .loc = &WireSpec::to_loc,
                                         .own = kOutputsId,
                                         .other = kInputsId,
                                         .interface_ports = &DiagramInterface::outputs,
                                         .sub_ports = &DiagramInterface::inputs,
                                         .block_ports = &CompileNode::inputs,
                                         .code = "E021",
                                         .interface = "output",
                                         .port = "input",
                                         .verb = "end",
                                         .other_hint = "wire from \"inputs.NAME\" instead"};

// One end of a wire as a node's port, or {-1, -1} after reporting why it names none.
PortRef Compiler::resolve_end(const FlattenScope& scope, const WireSpec& w, const WireEnd& end) {
  const Endpoint& e = w.*end.endpoint;
  const SourceRef& loc = w.*end.loc;
  // Compared as views: their lengths first, not a strlen and a compare per wire end.
  const std::string_view block = e.block;
  if (block == end.own) {
    const auto& ports = scope.own.*end.interface_ports;
    if (auto it = ports.find(e.port); it != ports.end()) return {it->second, 0};
    // A misspelt port: the one it probably meant is not also "never driven". One search
    // per distinct name: it decides what is reported, so it cannot wait for the cap.
    const bool inputs = end.interface_ports == &DiagramInterface::inputs;
    auto [at, made] = scope.meant.try_emplace({inputs, e.port});
    if (made) at->second = closest_name(e.port, interface_names(ports));
    const std::string& meant = at->second;
    if (!meant.empty()) nodes_[ports.at(meant)].broken_wire = true;
    diags_.add("E061", loc,
               "the diagram has no " + std::string(end.interface) + " '" + e.port + "'", [&] {
                 if (!meant.empty()) return "did you mean '" + meant + "'?";
                 return did_you_mean(e.port, interface_names(ports),
                                     "a declared " + std::string(end.interface));
               });
    return {};
  }
  if (block == end.other) {
    diags_.add(
        end.code, loc,
        std::string("a wire cannot ") + end.verb + " at the diagram's " + std::string(end.other),
        end.other_hint);
    return {};
  }
  auto it = scope.local.find(block);
  if (it == scope.local.end()) {
    diags_.add("E020", loc,
               "wire " + wire_text(w) + " " + end.verb + "s at unknown block '" + e.block + "'",
               [&] { return did_you_mean(e.block, scope.block_ids(), "a block id"); });
    return {};
  }
  const LocalBlock& local = it->second;
  if (local.failed) return {};  // the block's own error is reported
  if (local.is_sub) {
    const auto& ports = local.sub.*end.sub_ports;
    if (auto p = ports.find(e.port); p != ports.end()) return {p->second, 0};
    diags_.add(
        end.code, loc, "sub-diagram '" + e.block + "' has no " + end.port + " '" + e.port + "'",
        [&] { return did_you_mean(e.port, interface_names(ports), "one of"); },
        scope.prefix + e.block);
    return {};
  }
  if (local.node < 0) {
    diags_.add("E020", loc, "wire " + wire_text(w) + " " + end.verb + "s at a comment", {},
               scope.prefix + e.block);
    return {};
  }
  const CompileNode& n = nodes_[local.node];
  const auto& ports = n.*end.block_ports;
  int k = -1;
  for (size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name == e.port) k = static_cast<int>(i);
  }
  if (k >= 0) return {local.node, k};
  diags_.add(
      end.code, loc, "block '" + e.block + "' has no " + end.port + " '" + e.port + "'",
      [&] {
        std::string list;
        for (const auto& p : ports) list += (list.empty() ? "" : ", ") + p.name;
        std::string best = closest_name(e.port, port_names(ports));
        return (list.empty() ? n.info->type + " has no " + end.port + "s"
                             : std::string(end.port) + "s of " + n.info->type + " are: " + list) +
               (best.empty() ? "" : " (did you mean '" + best + "'?)");
      },
      n.path);
  return {};
}

// The node that reads the field path of w's from end out of `port`, made by the first wire
// that names it and shared by the others. Its path is the end as written, which no block or
// boundary path can be: those have at most one dot.
PortRef Compiler::field_of(const FlattenScope& scope, const WireSpec& w, PortRef port) {
  auto [it, made] = field_nodes_.try_emplace({port.node, port.port, w.from.fields}, -1);
  if (made) {
    CompileNode n;
    n.role = CompileNode::Role::Field;
    n.info = &field_info();
    n.path = scope.prefix + endpoint_text(w.from);
    n.loc = w.from_loc;
    n.level = scope.level;
    n.inputs = n.info->inputs;
    n.outputs = n.info->outputs;
    n.in_from.resize(1);
    it->second = add_node(std::move(n));
    connect(port.node, port.port, it->second, 0, w.from_loc, &w);
  }
  return {it->second, 0};
}

void Compiler::add_wire(const FlattenScope& scope, const WireSpec& w) {
  PortRef from = resolve_end(scope, w, kFromEnd);
  PortRef to = resolve_end(scope, w, kToEnd);
  if (from.node >= 0 && to.node >= 0) {
    if (!w.from.fields.empty()) from = field_of(scope, w, from);
    connect(from.node, from.port, to.node, to.port, w.to_loc, &w);
    return;
  }
  // The wire's error is reported: do not also warn that the input it feeds is unwired.
  if (to.node < 0) {
    auto it = scope.local.find(w.to.block);
    if (it != scope.local.end() && it->second.node >= 0) to.node = it->second.node;
  }
  if (to.node >= 0) nodes_[to.node].broken_wire = true;
}

// The diagram parameters an expression reads (`param.X`) are used, whether or not its
// block is ever set up: an unknown name is the block's error, reported when it compiles.
void Compiler::mark_params_read(FlattenScope& scope, const Value& expression) {
  auto mark = [&](const Value& text) {
    if (!text.is_string()) return;
    for (const auto& name : expr::params_read(text.as_string())) {
      const DeclSpec* d = scope.find_param(name);
      if (d) scope.used[static_cast<size_t>(d - scope.spec.params.data())] = true;
    }
  };
  if (expression.is_list()) {
    for (const auto& e : expression.as_list()) mark(e);
  } else {
    mark(expression);
  }
}

void Compiler::report_unused_params(const FlattenScope& scope) {
  const DiagramSpec& spec = scope.spec;
  for (size_t i = 0; i < spec.params.size(); ++i) {
    if (!scope.used[i]) {
      diags_.add("W036", spec.params[i].loc,
                 "parameter '" + spec.params[i].name + "' of diagram '" +
                     (spec.name.empty() ? spec.file : spec.name) + "' is never used",
                 "reference it as \"$" + spec.params[i].name +
                     "\" in a block's params or as param." + spec.params[i].name +
                     " in an expression, or remove it");
    }
  }
}

DiagramInterface Compiler::flatten(const DiagramSpec& spec, const std::string& prefix,
                                   const std::vector<Value>& param_values, bool root,
                                   std::vector<std::string>& stack) {
  FlattenScope scope{spec, prefix, param_values, root, add_level(spec, prefix)};
  scope.used.assign(spec.params.size(), false);
  scope.param_index.reserve(spec.params.size());
  for (size_t i = 0; i < spec.params.size(); ++i) {
    scope.param_index.try_emplace(spec.params[i].name, i);  // the first, as find_param did
    levels_[scope.level].params.push_back(
        {spec.params[i].name, spec.params[i].type, param_values[i]});
  }
  // Sub-diagrams add more, but most diagrams have none.
  if (root) nodes_.reserve(spec.inputs.size() + spec.outputs.size() + spec.blocks.size());
  add_interface(scope);
  scope.local.reserve(spec.blocks.size());
  for (const auto& b : spec.blocks) {
    LocalBlock made = add_block(scope, b, stack);
    scope.local[b.id] = std::move(made);
  }
  connect_notifies(scope);
  for (const auto& w : spec.wires) add_wire(scope, w);
  report_unused_params(scope);
  return std::move(scope.own);
}

// ------------------------------------------------------------------------------------------
// Ordering and typing

bool Compiler::sort(std::vector<int>& order) {
  // Kahn's algorithm over same-wave dependencies; ready blocks leave in path order, so the
  // schedule does not depend on the order of blocks in the file.
  std::vector<int> pending(nodes_.size(), 0);
  std::vector<std::vector<int>> consumers(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    for (size_t k = 0; k < nodes_[i].inputs.size(); ++k) {
      const auto& src = nodes_[i].in_from[k];
      if (src.node < 0 || nodes_[i].inputs[k].deferred) continue;
      ++pending[i];
      consumers[src.node].push_back(static_cast<int>(i));
    }
  }
  // Rank every node by path once; the ready set then orders plain integers. Paths are
  // unique; sorting them beside their nodes spares each comparison two lookups.
  std::vector<std::pair<std::string_view, int>> by_path(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) by_path[i] = {nodes_[i].path, static_cast<int>(i)};
  std::sort(by_path.begin(), by_path.end());
  std::vector<int> rank(nodes_.size());
  for (size_t r = 0; r < by_path.size(); ++r) rank[by_path[r].second] = static_cast<int>(r);
  // The ready ranks as a min-heap: the same order as a sorted set, without a node per block.
  std::vector<int> ready;
  ready.reserve(nodes_.size());
  const auto later = std::greater<int>();
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (pending[i] == 0) ready.push_back(rank[i]);
  }
  std::make_heap(ready.begin(), ready.end(), later);
  order.reserve(nodes_.size());
  while (!ready.empty()) {
    std::pop_heap(ready.begin(), ready.end(), later);
    int n = by_path[ready.back()].second;
    ready.pop_back();
    order.push_back(n);
    for (int c : consumers[n]) {
      if (--pending[c] == 0) {
        ready.push_back(rank[c]);
        std::push_heap(ready.begin(), ready.end(), later);
      }
    }
  }
  if (order.size() == nodes_.size()) return true;
  std::vector<int> remaining;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (pending[i] > 0) remaining.push_back(static_cast<int>(i));
  }
  report_cycle(remaining);
  return false;
}

// The order blocks are typed in: the firing order, except that a block whose input is
// deferred (read at the end of the wave: flow.wait, flow.timer, flow.variable's set) comes
// after that input's producer too, unless they are in a cycle through state. Then a
// flow.wait passes on its producer's type instead of `any`. Typing never changes firing.
std::vector<int> Compiler::typing_order(const std::vector<int>& order) const {
  std::vector<int> position(nodes_.size());
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  std::vector<int> pending(nodes_.size(), 0);
  std::vector<std::vector<int>> consumers(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    for (const auto& src : nodes_[i].in_from) {
      if (src.node < 0 || src.node == static_cast<int>(i)) continue;
      ++pending[i];
      consumers[src.node].push_back(static_cast<int>(i));
    }
  }
  std::set<int> ready;  // by position in the firing order
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (pending[i] == 0) ready.insert(position[i]);
  }
  std::vector<int> typed;
  std::vector<bool> done(nodes_.size(), false);
  size_t next_stuck = 0;  // a cycle through state: take the earliest untyped block
  while (typed.size() < nodes_.size()) {
    int n;
    if (!ready.empty()) {
      n = order[*ready.begin()];
      ready.erase(ready.begin());
    } else {
      while (done[order[next_stuck]]) ++next_stuck;
      n = order[next_stuck];
    }
    if (done[n]) continue;
    done[n] = true;
    typed.push_back(n);
    for (int c : consumers[n]) {
      if (--pending[c] == 0 && !done[c]) ready.insert(position[c]);
    }
  }
  return typed;
}

void Compiler::report_cycle(const std::vector<int>& remaining) {
  // Walk backwards along unsorted producers until a block repeats: that is a cycle.
  std::set<int> left(remaining.begin(), remaining.end());
  std::set<int> reported;
  // Nodes an earlier walk went through: from there it is that walk again, to a cycle found
  // already, so a long chain below a cycle is walked once, not once per node in it.
  std::vector<bool> walked(nodes_.size(), false);
  for (int start : remaining) {
    if (reported.count(start)) continue;
    std::vector<int> walk;
    std::map<int, size_t> seen;
    int n = start;
    while (!seen.count(n)) {
      if (walked[n]) break;
      walked[n] = true;
      seen[n] = walk.size();
      walk.push_back(n);
      int next = -1;
      for (size_t k = 0; k < nodes_[n].inputs.size(); ++k) {
        const auto& src = nodes_[n].in_from[k];
        if (src.node >= 0 && !nodes_[n].inputs[k].deferred && left.count(src.node)) {
          next = src.node;
          break;
        }
      }
      if (next < 0) break;
      n = next;
    }
    if (!seen.count(n)) continue;
    std::vector<int> cycle(walk.begin() + static_cast<long>(seen[n]), walk.end());
    std::reverse(cycle.begin(), cycle.end());
    bool already = false;
    for (int c : cycle) already |= reported.count(c) > 0;
    for (int c : cycle) reported.insert(c);
    if (already) continue;
    std::string text;
    for (int c : cycle) text += nodes_[c].path + " -> ";
    text += nodes_[cycle.front()].path;
    diags_.add(
        "E042", nodes_[cycle.front()].loc, "cycle within one wave: " + text,
        "break it with a state-holding block (flow.variable, control.unit_delay) or a flow.wait",
        nodes_[cycle.front()].path);
  }
}

void Compiler::report_mismatch(const CompileNode& n, size_t k, const Type& arriving,
                               bool suggest_cast) {
  const auto& src = n.in_from[k];
  diags_.add(kTypeMismatchCode, src.loc,
             "type mismatch on wire " + src.wire_text() + ": " +
                 type_mismatch_reason(arriving, n.inputs[k].type, n.inputs[k].name),
             type_mismatch_hint(arriving, n.inputs[k].type, suggest_cast), n.path);
}

void Compiler::setup_all(const std::vector<int>& order) {
  for (int i : order) {
    CompileNode& n = nodes_[i];
    n.in_types.resize(n.inputs.size());
    bool inputs_ok = true;
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      const auto& src = n.in_from[k];
      if (src.node < 0) continue;
      const CompileNode& p = nodes_[src.node];
      if (p.setup_failed && !n.inputs[k].deferred) inputs_ok = false;
      n.in_types[k] = p.outputs[src.port].type;
    }
    if (!inputs_ok || n.setup_failed) {
      n.setup_failed = true;  // its errors are reported where they arose
      continue;
    }
    n.setup_done = true;
    if (n.is_alias()) {
      // A boundary takes its declared type; `any` takes what arrives.
      if (n.in_from[0].node >= 0 && n.outputs.size() == 1 && n.outputs[0].type.is_any()) {
        n.outputs[0].type = n.in_types[0];
      }
    } else if (n.role == CompileNode::Role::Field) {
      if (!setup_field(n)) {
        n.setup_failed = true;
        continue;
      }
    } else if (n.info->setup) {
      SetupContext sc(*this, n);
      if (!n.info->setup(sc)) {
        n.setup_failed = true;
        continue;
      }
    }
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      const auto& src = n.in_from[k];
      if (src.node < 0 || n.inputs[k].deferred) continue;
      if (!assignable(n.in_types[k], n.inputs[k].type)) {
        report_mismatch(n, k, n.in_types[k], /*suggest_cast=*/true);
      }
    }
  }
  // Deferred inputs: their producers may come later in the order.
  for (int i : order) {
    CompileNode& n = nodes_[i];
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      const auto& src = n.in_from[k];
      if (src.node < 0 || !n.inputs[k].deferred || n.setup_failed) continue;
      const CompileNode& p = nodes_[src.node];
      if (p.setup_failed) continue;
      const Type& t = p.outputs[src.port].type;
      if (!assignable(t, n.inputs[k].type)) report_mismatch(n, k, t, /*suggest_cast=*/false);
    }
  }
  // A required input left unwired: under the all-inputs rule the block never fires.
  for (int i : order) {
    CompileNode& n = nodes_[i];
    if (n.role != CompileNode::Role::Block || n.info->rule != FireRule::All || n.broken_wire) {
      continue;
    }
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      if (n.in_from[k].node >= 0 || n.inputs[k].optional || n.inputs[k].deferred) continue;
      diags_.add("W026", n.loc,
                 "input '" + n.inputs[k].name + "' of block '" + n.path + "' is not wired",
                 "the block fires only when all its inputs are present, so it never fires", n.path);
      n.dead = true;
    }
  }
  // A declared output of a sub-diagram or root that nothing drives.
  for (int i : order) {
    CompileNode& n = nodes_[i];
    bool is_output =
        n.role == CompileNode::Role::RootOutput || n.role == CompileNode::Role::SubOutput;
    if (is_output && n.in_from[0].node < 0 && !n.broken_wire) {
      size_t dot = n.path.rfind('.');
      diags_.add("E062", n.loc,
                 "output '" + n.path.substr(dot + 1) + "' (" + n.path + ") is never driven",
                 "wire something into it, or remove the declaration", n.path);
    }
  }
}

// A field node's path checked against the type that arrives, which is known only now: a
// flow.calculate's output, say, is typed by its own setup, earlier in the order. The node
// then carries the field's type, which its consumers' inputs are checked against (E040).
namespace {
// E027's hint for a record without field f: its fields, and the one probably meant.
std::string field_hint(const Type& record, const std::string& f) {
  std::vector<std::string> names;
  for (const auto& field : record.fields()) names.push_back(field.name);
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  const std::string best = closest_name(f, names);
  return (names.empty() ? std::string("it has no fields") : "its fields are: " + list) +
         (best.empty() ? "" : " (did you mean '" + best + "'?)");
}
}  // namespace

bool Compiler::setup_field(CompileNode& n) {
  const CompileNode::Source& src = n.in_from[0];
  const Endpoint& end = src.wire->from;
  const Type* t = &n.in_types[0];
  std::string reached = end.block + "." + end.port;  // the part read so far: "j.out.p"
  FieldPath path;
  for (const auto& f : end.fields) {
    std::string problem;
    std::string hint;
    const int k = t->kind() == Kind::Record ? t->field_index(f) : -1;
    if (k >= 0) {
      path.index.push_back(static_cast<uint32_t>(k));
      t = t->fields()[static_cast<size_t>(k)].type.get();
      reached += "." + f;
      continue;
    }
    if (t->is_any()) {
      problem = reached + " has type any, so its field '" + f + "' cannot be checked";
      hint =
          "fields are checked when the diagram compiles: give the value a record type where "
          "it is declared (e.g. \"type\": \"pose\"), or wire \"" +
          reached + "\" whole to a block that takes any";
    } else if (t->kind() != Kind::Record) {
      problem = reached + " is " + t->short_str() + ", not a record: it has no field '" + f + "'";
      hint = "only records (pose, vec2, a flow.join's output, ...) have fields; wire \"" + reached +
             "\" for the whole value";
    } else {
      problem = reached + " (" + t->short_str() + ") has no field '" + f + "'";
    }
    diags_.add(
        "E027", src.loc, "wire " + src.wire_text() + ": " + problem,
        [&] { return hint.empty() ? field_hint(*t, f) : hint; }, n.path);
    return false;
  }
  n.outputs[0].type = *t;
  n.config = std::make_shared<const FieldPath>(std::move(path));
  return true;
}

void Compiler::eliminate_aliases(const std::vector<int>& order) {
  for (int i : order) {
    CompileNode& n = nodes_[i];
    if (!n.is_alias()) continue;
    const auto& src = n.in_from[0];
    const Type& declared = n.outputs[0].type;
    if (src.node >= 0 && !(n.in_types[0] == declared) && !declared.is_any()) {
      // The value changes type on the way: keep a widening step.
      n.role = CompileNode::Role::Block;
      n.config = std::make_shared<const Type>(declared);
      continue;
    }
    n.removed = true;
  }
  // Point every consumer at the first producer that is not a removed alias.
  for (auto& n : nodes_) {
    if (n.removed) continue;
    for (auto& src : n.in_from) {
      while (src.node >= 0 && nodes_[src.node].removed) {
        const auto& up = nodes_[src.node].in_from[0];
        src.node = up.node;
        src.port = up.port;
      }
    }
  }
}

void Compiler::record_aliases(Schedule& s, const std::vector<uint32_t>& out_begin) const {
  for (const auto& n : nodes_) {
    if (!n.removed) continue;
    CompileNode::Source src = n.in_from[0];
    while (src.node >= 0 && nodes_[src.node].removed) src = nodes_[src.node].in_from[0];
    if (src.node < 0) continue;
    s.aliases.emplace_back(n.path, out_begin[src.node] + static_cast<uint32_t>(src.port));
  }
}

std::shared_ptr<Schedule> Compiler::build(const std::vector<int>& sorted, const std::string& name) {
  auto s = std::make_shared<Schedule>();
  s->name = name;
  std::vector<int> order;
  for (int i : sorted) {
    if (!nodes_[i].removed) order.push_back(i);
  }
  std::vector<uint32_t> index_of(nodes_.size(), kNoSlot);
  for (size_t k = 0; k < order.size(); ++k) index_of[order[k]] = static_cast<uint32_t>(k);

  uint32_t slot = 0;
  size_t state = 0;
  std::vector<uint32_t> out_begin(nodes_.size(), 0);
  for (int i : order) {
    out_begin[i] = slot;
    slot += static_cast<uint32_t>(nodes_[i].outputs.size());
  }
  s->slot_count = slot;
  s->slot_block.resize(slot);
  for (int i : order) {
    CompileNode& n = nodes_[i];
    CompiledBlock b;
    b.info = n.info;
    b.fire = n.dead ? nullptr : n.info->fire;
    b.rule = n.info->rule;
    b.in_count = static_cast<uint16_t>(n.inputs.size());
    b.out_count = static_cast<uint16_t>(n.outputs.size());
    b.dynamic_in = static_cast<uint16_t>(n.info->inputs.size());
    b.dynamic_out = static_cast<uint16_t>(first_dynamic_output(*n.info));
    b.dynamic_out_count = static_cast<uint16_t>(n.outputs.size() - n.info->outputs.size());
    b.in_begin = static_cast<uint32_t>(s->input_slots.size());
    b.out_begin = out_begin[i];
    for (uint32_t o = 0; o < b.out_count; ++o) s->slot_block[b.out_begin + o] = index_of[i];
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      const auto& src = n.in_from[k];
      s->input_slots.push_back(src.node >= 0 && !nodes_[src.node].removed
                                   ? out_begin[src.node] + static_cast<uint32_t>(src.port)
                                   : kNoSlot);
      s->input_deferred.push_back(n.inputs[k].deferred ? 1 : 0);
      b.has_deferred |= n.inputs[k].deferred && src.node >= 0;
    }
    b.ready_begin = static_cast<uint32_t>(s->ready_slots.size());
    for (uint32_t k = b.in_begin; k < b.in_begin + b.in_count; ++k) {
      if (s->input_slots[k] != kNoSlot && !s->input_deferred[k])
        s->ready_slots.push_back(s->input_slots[k]);
    }
    b.ready_count = static_cast<uint16_t>(s->ready_slots.size() - b.ready_begin);
    b.param_begin = static_cast<uint32_t>(s->params.size());
    for (const auto& p : n.params) s->params.push_back(p);
    if (n.info->state_ops.size > 0) {
      size_t align = n.info->state_ops.align;
      state = (state + align - 1) / align * align;
      b.state_offset = static_cast<uint32_t>(state);
      state += n.info->state_ops.size;
    }
    b.var_base = levels_[n.level].var_base;
    if (n.config) {
      s->configs.push_back(n.config);
      b.config = n.config.get();
    }
    s->blocks.push_back(b);
    // The node is done with: its ports move rather than copy.
    BlockMeta meta{n.path, std::move(n.inputs), std::move(n.outputs),
                   std::vector<bool>(b.out_count, false)};
    s->meta.push_back(std::move(meta));
  }
  s->state_size = state;
  s->variables = variables_;
  for (size_t b = 0; b < s->blocks.size(); ++b) {
    const auto& cb = s->blocks[b];
    for (uint32_t k = 0; k < cb.in_count; ++k) {
      uint32_t src = s->input_slots[cb.in_begin + k];
      if (src == kNoSlot) continue;
      uint32_t producer = s->slot_block[src];
      s->meta[producer].output_used[src - s->blocks[producer].out_begin] = true;
    }
  }
  for (const auto& [input, node] : root_inputs_) s->inputs.emplace_back(input, index_of[node]);
  for (const auto& [output, node] : root_outputs_) s->outputs.emplace_back(output, index_of[node]);
  record_aliases(*s, out_begin);
  analyse_waves(*s, order);
  return s;
}

// A block the wave may run as a bare kernel: its arithmetic is all it does, and every input
// arrives by a same-wave wire.
static bool fusable(const Schedule& s, const CompiledBlock& cb) {
  if (!cb.info->kernel || cb.fire != cb.info->fire || cb.rule != FireRule::All) return false;
  if (cb.info->update || cb.info->event || cb.info->state_ops.size > 0) return false;
  if (cb.in_count < 1 || cb.in_count > 2 || cb.out_count < 1) return false;
  for (uint32_t k = cb.in_begin; k < cb.in_begin + cb.in_count; ++k) {
    if (s.input_slots[k] == kNoSlot || s.input_deferred[k]) return false;
  }
  return true;
}

void Compiler::fuse_runs(Schedule& s, std::vector<WaveStep>& steps, RunStamps& stamps) {
  auto& member_of = stamps.member_of;
  auto& taken_by = stamps.taken_by;
  size_t i = 0;
  while (i < steps.size()) {
    if (!fusable(s, s.blocks[steps[i].block])) {
      ++i;
      continue;
    }
    const auto id = static_cast<uint32_t>(s.runs.size());
    KernelRun run;
    run.first_kernel = static_cast<uint32_t>(s.kernel_steps.size());
    run.inputs_begin = static_cast<uint32_t>(s.run_inputs.size());
    size_t first = i;
    for (; i < steps.size() && fusable(s, s.blocks[steps[i].block]); ++i) {
      const CompiledBlock& cb = s.blocks[steps[i].block];
      const uint32_t* in = s.input_slots.data() + cb.in_begin;
      for (uint32_t k = 0; k < cb.in_count; ++k) {
        if (member_of[s.slot_block[in[k]]] == id || taken_by[in[k]] == id) continue;
        taken_by[in[k]] = id;
        s.run_inputs.push_back(in[k]);
      }
      s.kernel_steps.push_back({cb.info->kernel, in[0], in[cb.in_count - 1], cb.out_begin});
      member_of[steps[i].block] = id;
    }
    run.length = static_cast<uint32_t>(i - first);
    run.inputs_count = static_cast<uint32_t>(s.run_inputs.size() - run.inputs_begin);
    steps[first].run = id;
    s.runs.push_back(run);
  }
}

void Compiler::analyse_waves(Schedule& s, const std::vector<int>& order) {
  size_t n = s.blocks.size();
  // Consumers of each block: (block, deferred?).
  std::vector<std::vector<std::pair<uint32_t, bool>>> consumers(n);
  for (uint32_t b = 0; b < n; ++b) {
    const auto& cb = s.blocks[b];
    for (uint32_t k = 0; k < cb.in_count; ++k) {
      uint32_t src = s.input_slots[cb.in_begin + k];
      if (src == kNoSlot) continue;
      consumers[s.slot_block[src]].emplace_back(b, s.meta[b].inputs[k].deferred);
    }
  }
  s.waves.assign(n, {});
  s.updates.assign(n, {});
  std::vector<std::vector<uint32_t>> sources_of(n);  // sources whose waves fire each block
  std::vector<uint32_t> mark(n, kNoSlot);
  std::vector<bool> reached_any(n, false);
  RunStamps stamps{std::vector<uint32_t>(n, kNoSlot), std::vector<uint32_t>(s.slot_count, kNoSlot)};
  // The root's inputs count as one source for the Join check: a diagram checked on its own
  // is usually a part, whose inputs the enclosing diagram feeds from one wave.
  uint32_t first_input = kNoSlot;
  for (uint32_t b = 0; b < n && first_input == kNoSlot; ++b) {
    if (s.blocks[b].info == &root_input_info()) first_input = b;
  }
  for (uint32_t src = 0; src < n; ++src) {
    if (!s.blocks[src].info->event) continue;
    uint32_t group = s.blocks[src].info == &root_input_info() ? first_input : src;
    // Blocks reached along same-wave wires fire; a deferred wire only brings its target's
    // update into the wave.
    std::vector<uint32_t> stack = {src};
    std::vector<uint32_t> wave;
    mark[src] = src;
    std::vector<bool> immediate(n, false);
    immediate[src] = true;
    while (!stack.empty()) {
      uint32_t b = stack.back();
      stack.pop_back();
      for (auto [c, deferred] : consumers[b]) {
        if (!deferred && !immediate[c]) {
          immediate[c] = true;
          stack.push_back(c);
        }
        if (mark[c] != src) {
          mark[c] = src;
          wave.push_back(c);
        }
      }
    }
    std::sort(wave.begin(), wave.end());
    wave.erase(std::remove(wave.begin(), wave.end(), src), wave.end());
    for (uint32_t b : wave) {
      reached_any[b] = true;
      if (immediate[b]) sources_of[b].push_back(group);
    }
    sources_of[src].push_back(group);
    reached_any[src] = true;
    std::vector<uint32_t> updates;
    if (s.blocks[src].info->update) updates.push_back(src);
    for (uint32_t b : wave) {
      if (s.blocks[b].info->update) updates.push_back(b);
    }
    // Only blocks reached along same-wave wires can fire; a block reached by deferred wires
    // alone takes part in the second phase only. A block that needs all its inputs cannot
    // fire either when one of them comes from outside this wave (a Join of independent
    // sources, W043): it has no step.
    for (uint32_t b : wave) {
      const CompiledBlock& cb = s.blocks[b];
      if (!cb.fire || !immediate[b]) continue;
      const uint32_t* ready = s.ready_slots.data() + cb.ready_begin;
      bool reachable = cb.rule == FireRule::Any ||
                       std::all_of(ready, ready + cb.ready_count,
                                   [&](uint32_t slot) { return immediate[s.slot_block[slot]]; });
      if (reachable) s.waves[src].push_back({cb.fire, b, cb.ready_begin, cb.ready_count, cb.rule});
    }
    fuse_runs(s, s.waves[src], stamps);
    s.updates[src] = std::move(updates);
  }
  for (auto& list : sources_of) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  for (uint32_t b = 0; b < n; ++b) {
    const auto& cb = s.blocks[b];
    const auto& meta = s.meta[b];
    if (!cb.fire && !cb.info->update) continue;
    bool has_inputs = false;
    std::vector<uint32_t> common;
    bool first = true;
    int immediate_inputs = 0;
    for (uint32_t k = 0; k < cb.in_count; ++k) {
      uint32_t src = s.input_slots[cb.in_begin + k];
      if (src == kNoSlot) continue;
      has_inputs = true;
      if (meta.inputs[k].deferred) continue;
      ++immediate_inputs;
      const auto& from = sources_of[s.slot_block[src]];
      if (first) {
        common = from;
        first = false;
      } else {
        std::vector<uint32_t> both;
        std::set_intersection(common.begin(), common.end(), from.begin(), from.end(),
                              std::back_inserter(both));
        common = std::move(both);
      }
    }
    bool is_internal = cb.info->block_role == BlockRole::Boundary;
    if (cb.fire && cb.rule == FireRule::All && immediate_inputs >= 2 && common.empty() &&
        !is_internal) {
      bool all_reached = true;
      for (uint32_t k = 0; k < cb.in_count; ++k) {
        uint32_t src = s.input_slots[cb.in_begin + k];
        if (src != kNoSlot && !meta.inputs[k].deferred) {
          all_reached &= !sources_of[s.slot_block[src]].empty();
        }
      }
      if (all_reached) {
        diags_.add("W043", nodes_[order[b]].loc,
                   "block '" + meta.path + "' (" + cb.info->type +
                       ") is fed from independent sources: it will never complete",
                   "it fires only when all inputs arrive in one wave; combine independent "
                   "streams with flow.latest, which keeps the latest message of each input",
                   meta.path);
      }
    }
    if (has_inputs && !reached_any[b] && !is_internal && cb.fire) {
      diags_.add(
          "W044", nodes_[order[b]].loc, "block '" + meta.path + "' is never reached by any source",
          "nothing upstream of it ever starts a wave (a clock, a sensor, an input)", meta.path);
    }
  }
}

std::shared_ptr<const Schedule> Compiler::run(const DiagramSpec& root,
                                              const CompileOptions& options) {
  options_ = &options;
  std::vector<Value> values;
  for (const auto& d : root.params) values.push_back(d.value);
  const SourceRef params_loc = SourceRef::fixed(options.params_loc);
  // By name, built once: a case file may set as many parameters as the diagram declares.
  std::multimap<std::string_view, size_t> declared;
  for (size_t i = 0; i < root.params.size(); ++i) declared.emplace(root.params[i].name, i);
  for (const auto& [name, value] : options.params) {
    const auto [first, last] = declared.equal_range(name);
    const bool found = first != last;
    for (auto at = first; at != last; ++at) {
      const size_t i = at->second;
      Value v = value;
      if (check_param_value(v, root.params[i].type, nullptr, name, root.name, root.name,
                            params_loc)) {
        values[i] = v;
      }
    }
    if (!found) {
      diags_.add("E030", options.params_loc,
                 "diagram '" + root.name + "' has no parameter '" + name + "'", [&, &name = name] {
                   std::vector<std::string> names;
                   for (const auto& d : root.params) names.push_back(d.name);
                   return did_you_mean(name, names, "one of its parameters");
                 });
    }
  }
  std::vector<std::string> stack;
  if (!root.file.empty()) stack.push_back(canonical_key(root.file));
  flatten(root, "", values, true, stack);
  report_unknown_edited_blocks();
  std::vector<int> order;
  if (!sort(order)) return nullptr;
  setup_all(typing_order(order));
  if (diags_.has_errors()) return nullptr;
  eliminate_aliases(order);
  auto schedule = build(order, root.name);
  if (diags_.has_errors()) return nullptr;
  assert_consistent(*schedule);
  return schedule;
}

// The nodes' locations are file positions; warnings raised after building the schedule
// report the block path instead.

std::shared_ptr<const Schedule> compile(const DiagramSpec& root, const BlockRegistry& registry,
                                        Diagnostics& diags, const CompileOptions& options) {
  Compiler compiler(registry, diags);
  return compiler.run(root, options);
}

std::shared_ptr<const Schedule> compile_file(const std::string& path, const BlockRegistry& registry,
                                             Diagnostics& diags, const CompileOptions& options) {
  const std::string* text = overlay_text(options.files, path);
  auto spec = text ? load_diagram_text(*text, path, diags) : load_diagram_file(path, diags);
  if (!spec) return nullptr;
  auto schedule = compile(*spec, registry, diags, options);
  return diags.has_errors() ? nullptr : schedule;
}

std::string schedule_to_dot(const Schedule& s) {
  std::string out =
      "digraph \"" + s.name + "\" {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (size_t b = 0; b < s.blocks.size(); ++b) {
    out += "  b" + std::to_string(b) + " [label=\"" + s.meta[b].path + "\\n" +
           s.blocks[b].info->type + "\"];\n";
  }
  for (size_t b = 0; b < s.blocks.size(); ++b) {
    const auto& cb = s.blocks[b];
    for (uint32_t k = 0; k < cb.in_count; ++k) {
      uint32_t src = s.input_slots[cb.in_begin + k];
      if (src == kNoSlot) continue;
      uint32_t p = s.slot_block[src];
      out += "  b" + std::to_string(p) + " -> b" + std::to_string(b) + " [label=\"" +
             s.meta[p].outputs[src - s.blocks[p].out_begin].name + " → " +
             s.meta[b].inputs[k].name + "\"" +
             (s.meta[b].inputs[k].deferred ? ", style=dashed" : "") + "];\n";
    }
  }
  return out + "}\n";
}

}  // namespace formica
