// The small sub-diagrams the importer writes beside an imported program (in `vpl/` of the
// output folder) so that one VPL service box stays one block: each turns Formica's sensor
// blocks into the message VPL's service sent ({Name, HardwareIdentifier, Pressed} for a
// bumper, millimetre DistanceMeasurements for the laser, the controller's own axes).
#pragma once

#include <string_view>
#include <vector>

namespace formica::vpl {

struct Adapter {
  std::string_view name;  // "vpl/contact_update": the block type, relative to the diagram
  std::string_view text;  // the diagram file
};

const std::vector<Adapter>& adapters();
const Adapter* find_adapter(std::string_view name);

}  // namespace formica::vpl
