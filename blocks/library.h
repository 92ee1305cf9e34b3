// The standard block library: one registration function per family, one line per block.
#pragma once

#include "engine/block/block_info.h"

namespace formica {

void register_flow_blocks(BlockRegistry& r);       // blocks/flow.cpp
void register_math_blocks(BlockRegistry& r);       // blocks/math.cpp
void register_logic_blocks(BlockRegistry& r);      // blocks/logic.cpp
void register_drive_blocks(BlockRegistry& r);      // blocks/drive.cpp
void register_formation_blocks(BlockRegistry& r);  // blocks/formation.cpp
void register_control_blocks(BlockRegistry& r);    // blocks/control.cpp
void register_sensor_blocks(BlockRegistry& r);     // blocks/sensors.cpp
void register_comms_blocks(BlockRegistry& r);      // blocks/comms.cpp
void register_ui_blocks(BlockRegistry& r);         // blocks/ui.cpp
void register_vpl_blocks(BlockRegistry& r);        // blocks/vpl.cpp

/// Every family, registered once (thread-safe on first use).
const BlockRegistry& standard_library();

}  // namespace formica
