// comms: radio between robots. A message published in one wave reaches the other robots no
// earlier than the next microstep, so no robot sees another's output of the same instant.
#include "blocks/library.h"
#include "blocks/services.h"
#include "engine/block/block.h"

namespace formica {

namespace {

BlockInfo publish_info() {
  return BlockInfo("comms.publish", "Broadcasts the message on a radio topic to the other robots")
      .input("in", Type::any(), "the message")
      .param("topic", Type::string(), Value(), "", "the topic, e.g. \"leader/pose\"")
      .on_setup([](SetupContext& s) {
        if (s.param(0).as_string().empty()) {
          SourceLoc at = s.param_loc(0);
          s.error("E031", "the radio topic must not be empty", {}, &at);
          return false;
        }
        return true;
      })
      .on_fire([](FireContext& c) {
        auto* robot = dynamic_cast<RobotServices*>(c.services());
        if (!robot || !robot->radio) {
          c.fault("service.missing", "this robot has no radio");
          return;
        }
        robot->radio->publish(c.param(0).as_string(), c.in(0));
      });
}

BlockInfo receive_info() {
  return BlockInfo("comms.receive", "Messages received on a radio topic, one wave each")
      .output("out", Type::any(), "the message")
      .param("topic", Type::string(), Value(), "", "the topic")
      .param("type", Type::string(), Value("any"), "",
             "the type of the messages (e.g. \"pose\"), checked against their consumers")
      .on_setup([](SetupContext& s) {
        auto t = Type::parse(s.param(1).as_string());
        if (!t) {
          SourceLoc at = s.param_loc(1);
          s.error("E037", "unknown type '" + s.param(1).as_string() + "'", {}, &at);
          return false;
        }
        s.set_output_type(0, *t);
        return true;
      })
      .on_start([](FireContext& c) { c.subscribe(radio_channel(c.param(0).as_string())); })
      .on_event([](FireContext& c, const Value& payload, uint64_t) { c.emit(0, payload); });
}

}  // namespace

void register_comms_blocks(BlockRegistry& r) {
  r.add(publish_info());
  r.add(receive_info());
}

}  // namespace formica
