// comms: radio between robots. A message published in one wave reaches the other robots no
// earlier than the next microstep, so no robot sees another's output of the same instant.
#include "blocks/library.h"
#include "blocks/services.h"
#include "engine/block/block.h"

namespace formica {

namespace {

struct Publish {
  static constexpr In<Value> in{0};
  static constexpr Param<std::string> topic{0};
  static BlockInfo info() {
    return BlockInfo("comms.publish", "Broadcasts the message on a radio topic to the other robots")
        .input(in, "in", Type::any(), "the message")
        .param(topic, "topic", Type::string(), Value(), "", "the topic, e.g. \"leader/pose\"")
        .on_setup([](SetupContext& s) {
          if (s[topic].empty()) {
            SourceLoc at = s.param_loc(topic);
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
          robot->radio->publish(c[topic], c[in]);
        });
  }
};

struct Receive {
  static constexpr Out<Value> out{0};
  static constexpr Param<std::string> topic{0};
  static constexpr Param<std::string> type{1};
  static BlockInfo info() {
    return BlockInfo("comms.receive", "Messages received on a radio topic, one wave each")
        .output(out, "out", Type::any(), "the message")
        .param(topic, "topic", Type::string(), Value(), "", "the topic")
        .param(type, "type", Type::string(), Value("any"), "",
               "the type of the messages (e.g. \"pose\"), checked against their consumers")
        .on_setup([](SetupContext& s) {
          auto t = Type::parse(s[type]);
          if (!t) {
            SourceLoc at = s.param_loc(type);
            s.error("E037", "unknown type '" + s[type] + "'", {}, &at);
            return false;
          }
          s.set_output_type(out, *t);
          return true;
        })
        .on_start([](FireContext& c) { c.subscribe(radio_channel(c[topic])); })
        .restart_on_retune()  // another topic is another subscription
        .on_event([](FireContext& c, const Value& payload, uint64_t) { c.emit(out, payload); });
  }
};

}  // namespace

void register_comms_blocks(BlockRegistry& r) {
  r.add(Publish::info());
  r.add(Receive::info());
}

}  // namespace formica
