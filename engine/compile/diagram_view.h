// A diagram as the studio draws it while it runs: blocks, wires and interface as the file
// writes them (ids, not flattened paths), each sub-diagram block with its own nested view,
// and on each wire the name find_wire (wire_probe.h) takes for its source, so that the UI
// can show the wire's value. It is the walk `formica graph` makes (diagram_walk.h), as JSON.
//
//   auto spec = load_diagram_file("diagrams/leader.diagram.json", diags);
//   auto view = diagram_view_json(*spec, standard_library(), schedule.get());
//
// The view:
//   {"name", "file", "doc",
//    "inputs": [{"name", "type", "doc"}], "outputs": [...],
//    "blocks": [{"id", "type", "doc", "params": {"L": 1.2, "k": "$k"}, "position": [x, y],
//                "inputs": [{"name", "type"}], "outputs": [...],
//                "diagram": {a view of the same shape, for a sub-diagram block}}],
//    "wires": [{"from": "look.ahead", "to": "obstacle.in", "type": "bool",
//               "probe": "look.ahead"}]}
// "position" is the file's `view` entry, absent when it has none. A sub-diagram block that
// cannot be walked (it uses itself, or lies deeper than 16) has "diagram_file" instead of
// "diagram"; one whose file cannot be read has neither. "probe" is null when the schedule
// has no such wire (an unwired sub-diagram input), and always given when `schedule` is null.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/block/block_info.h"
#include "engine/compile/schedule.h"
#include "engine/load/diagram_spec.h"

namespace formica {

/// The view above. `schedule` is the root diagram compiled (it types the ports and checks
/// the probe names); null when it did not compile.
nlohmann::ordered_json diagram_view_json(const DiagramSpec& spec, const BlockRegistry& registry,
                                         const Schedule* schedule);

}  // namespace formica
