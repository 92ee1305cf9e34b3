// The walk over a diagram as written and its sub-diagrams, shared by the two pictures of
// it: `formica graph` (diagram_dot.h) and the studio's view (diagram_view.h). For each block
// id of a diagram: what it is (a block type, a sub-diagram, unknown) and its ports, typed
// from the compiled schedule where the diagram compiled, from the declarations otherwise.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/compile/schedule.h"
#include "engine/load/diagram_spec.h"

namespace formica::walk {

struct Ports {
  std::vector<PortInfo> inputs;
  std::vector<PortInfo> outputs;
};

/// What one block id of a diagram stands for.
struct Local {
  const BlockSpec* spec = nullptr;
  const BlockInfo* info = nullptr;   // a block type
  const DiagramSpec* sub = nullptr;  // a sub-diagram block
  bool expanded = false;             // walked into: its blocks are a scope of their own
  Ports ports;                       // when not expanded
};

/// One diagram being walked: the root, or a sub-diagram block's diagram.
struct Scope {
  const DiagramSpec& spec;
  std::string prefix;  // of block paths: "" for the root, "me/" inside block me
  int depth = 0;
  std::map<std::string, Local> blocks;
};

const PortInfo* find_port(const std::vector<PortInfo>& ports, std::string_view name);
std::vector<PortInfo> decl_ports(const std::vector<DeclSpec>& decls);

class DiagramWalk {
 public:
  /// `schedule` (may be null) is the root diagram compiled; `expand` walks into
  /// sub-diagram blocks (never into one that uses itself, nor deeper than 16). What
  /// cannot be walked is said in `notes`.
  DiagramWalk(const BlockRegistry& registry, const Schedule* schedule, bool expand,
              std::vector<std::string>& notes)
      : registry_(registry), schedule_(schedule), expand_(expand), notes_(notes) {}

  /// Walks the root: call before entering its scope.
  void begin(const DiagramSpec& root);
  /// Fills scope.blocks: a Local per block id, ports typed, any-typed inputs showing the
  /// type that arrives.
  void enter(Scope& scope);
  /// The scope of an expanded sub-diagram block `l` of `outer`; leave() it when done.
  Scope inner(const Scope& outer, const Local& l);
  void leave() { stack_.pop_back(); }
  /// The type a wire's from end carries (its field's, for a field end), or any.
  Type from_type(const Scope& scope, const Endpoint& e) const;
  const Schedule* schedule() const { return schedule_; }

 private:
  Local make_local(const Scope& scope, const BlockSpec& b);
  const DiagramSpec* load_sub(const std::string& file);
  Ports block_ports(const Scope& scope, const BlockSpec& b, const BlockInfo* info,
                    const DiagramSpec* sub) const;
  void add_wired_ports(Scope& scope) const;
  void type_any_inputs(Scope& scope) const;

  const BlockRegistry& registry_;
  const Schedule* schedule_;
  bool expand_;
  std::vector<std::string>& notes_;
  std::map<std::string, std::unique_ptr<DiagramSpec>> subs_;  // by file; null: unreadable
  std::vector<std::string> stack_;                            // files being walked
};

}  // namespace formica::walk
