// A diagram drawn for people, as GraphViz DOT (`formica graph`): drawn from the files as
// written (block ids as in them), each block a table of its id, type, parameters and named
// ports, wires coloured by the type they carry, each sub-diagram block a cluster of its own
// blocks. schedule_to_dot (compiler.h) is the other picture: the flattened schedule.
//
//   Diagnostics diags;
//   DiagramDot d = diagram_file_to_dot("diagrams/leader.diagram.json", library, diags, {});
//   // d.dot | dot -Tsvg
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/block/block_info.h"
#include "engine/core/diagnostics.h"
#include "engine/core/types.h"
#include "engine/load/diagram_spec.h"

namespace formica {

/// Where the blocks go.
enum class DiagramLayout {
  Ranked,  // GraphViz dot, left to right; sub-diagram blocks are clusters of their blocks
  View,    // each block at its `view` position ([x, y], editor pixels, y down), for
           // `neato -n2`; sub-diagram blocks stay one block each, as in the editor
};

struct DiagramDotOptions {
  DiagramLayout layout = DiagramLayout::Ranked;
  size_t max_value_chars = 40;  // a longer parameter value is cut, with an ellipsis
};

struct DiagramDot {
  std::string dot;
  /// What the picture could not show as the file asks: blocks without a view position
  /// (placed in a row below the others), sub-diagrams that could not be read.
  std::vector<std::string> notes;
};

/// How wires of one type are drawn: the legend's name for it ("number", "pose",
/// "record", "list") and its colour ("#1f77b4"). Named records the world shares (pose,
/// vec2, fault) have their own; other records, and lists, share one each.
struct WireStyle {
  std::string_view name;
  std::string_view colour;
};
WireStyle wire_style(const Type& type);

/// The diagram and its sub-diagrams as DOT. Port types come from compiling it with the
/// registry; when it does not compile (the errors are in diags), from the block types'
/// declared ports, and wires whose type is unknown are drawn as `any`.
DiagramDot diagram_to_dot(const DiagramSpec& spec, const BlockRegistry& registry,
                          Diagnostics& diags, const DiagramDotOptions& options = {});
/// Loads the file first; an unreadable file gives an empty dot (and its errors in diags).
DiagramDot diagram_file_to_dot(const std::string& path, const BlockRegistry& registry,
                               Diagnostics& diags, const DiagramDotOptions& options = {});

/// Text for a DOT HTML-like label: & < > " ' as entities, line breaks as spaces.
std::string html_escape(std::string_view text);
/// `text` cut to at most max_chars code points, the last of them an ellipsis.
std::string shorten(std::string_view text, size_t max_chars);

}  // namespace formica
