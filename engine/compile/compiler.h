// The compiler: DiagramSpec -> Schedule. It flattens sub-diagrams, checks and resolves
// parameters, resolves every port to a slot, types every wire, and fixes one topological
// order (ties broken by block path) with a precomputed wave order per source.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/compile/schedule.h"
#include "engine/core/diagnostics.h"
#include "engine/load/diagram_spec.h"

namespace formica {

/// The most blocks a diagram may have once its sub-diagrams are flattened, each use of one
/// counting its blocks again (E016): ten uses of a diagram that uses another ten times
/// nest to a hundred copies, and 64 levels of that would exhaust any memory.
inline constexpr size_t kMaxFlattenedBlocks = 500'000;

struct CompileOptions {
  /// Values for the root diagram's declared parameters (a scenario's per-robot params).
  std::map<std::string, Value> params;
  /// Where the parameter overrides come from, for diagnostics.
  SourceLoc params_loc;
  /// Parameters of blocks by block path, ids joined by "/" through sub-diagrams as in
  /// BlockMeta::path ("formation/target" -> {"k": 2}), over what the files give and checked
  /// as theirs are: E030 for a block or parameter that does not exist, E031 for a value of
  /// the wrong type, E032 out of range. A sub-diagram block's path sets that diagram's
  /// parameters. How a live edit tunes one robot without touching its files.
  std::map<std::string, std::map<std::string, Value>> block_params;
  /// File texts by path, read instead of the disk for the root (compile_file) and for every
  /// sub-diagram file (an edit not saved). Paths match as canonical_path() makes them.
  std::map<std::string, std::string> files;
  /// The schedule is compiled to run (`formica run`, `formica test`, the scenario runner),
  /// not only to be checked, shown or edited: blocks that cannot run say so at setup
  /// (SetupContext::for_running), vpl.unsupported with E081 instead of W080.
  bool for_running = false;
  /// E016 past this many flattened blocks (tests lower it to prove the limit cheaply).
  size_t max_blocks = kMaxFlattenedBlocks;
};

/// The path as a key: absolute, symlinks resolved, normalised (the file need not exist).
std::string canonical_path(const std::string& path);
/// The text that `files` gives for `path`, or null.
const std::string* overlay_text(const std::map<std::string, std::string>& files,
                                const std::string& path);

/// Compiles a parsed diagram. Returns null if there were errors (all are in diags).
std::shared_ptr<const Schedule> compile(const DiagramSpec& root, const BlockRegistry& registry,
                                        Diagnostics& diags, const CompileOptions& options = {});
/// Loads, checks and compiles a diagram file.
std::shared_ptr<const Schedule> compile_file(const std::string& path, const BlockRegistry& registry,
                                             Diagnostics& diags,
                                             const CompileOptions& options = {});

/// A wire whose value's type is not assignable() to its input's (E040), in the checker's
/// words: "pose does not fit input 'in' (number)", or without an input name "pose does not
/// fit a number input"; the hint says what converts. The compiler's E040 message is
/// "type mismatch on wire W: " and the reason; the studio's /api/assignable gives both.
inline constexpr const char* kTypeMismatchCode = "E040";
std::string type_mismatch_reason(const Type& from, const Type& to, const std::string& input = {});
/// suggest_cast: a number into an int input may be converted with "(int)value".
std::string type_mismatch_hint(const Type& from, const Type& to, bool suggest_cast);

/// The file a sub-diagram block's type names ("parts/x.diagram.json", or "x" for
/// x.diagram.json), beside the diagram file that uses it; "" when there is none.
std::string find_sub_diagram_file(const std::string& type, const std::string& from_file);

/// How many times, in this process, a compiler has looked on disk for the file a
/// sub-diagram block's type names: once per distinct type and diagram file, whatever the
/// number of blocks (a test counts them).
uint64_t sub_diagram_file_lookups();

/// The schedule as GraphViz DOT (one node per block, one edge per wire).
std::string schedule_to_dot(const Schedule& schedule);

}  // namespace formica
