#include "blocks/library.h"

namespace formica {

const BlockRegistry& standard_library() {
  static const BlockRegistry registry = [] {
    BlockRegistry r;
    register_flow_blocks(r);
    register_math_blocks(r);
    register_logic_blocks(r);
    register_drive_blocks(r);
    register_formation_blocks(r);
    register_control_blocks(r);
    register_sensor_blocks(r);
    register_comms_blocks(r);
    register_ui_blocks(r);
    register_vpl_blocks(r);
    return r;
  }();
  return registry;
}

}  // namespace formica
