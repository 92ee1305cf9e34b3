// The typed-handle block API (engine/block/handles.h): a handle out of place, a handle whose
// C++ type cannot carry its port's type, and a state or config read as the wrong type are
// each a descriptor error that names the block, never a silent read of another slot.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/library.h"
#include "engine/block/block.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "engine/run/runtime.h"

namespace formica {
namespace {

std::string descriptor_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "(no error)";
}

// A block with two number inputs, one output and one parameter, declared through handles.
struct Scale {
  static constexpr In<double> x{0};
  static constexpr In<double> k{1};
  static constexpr Out<double> out{0};
  static constexpr Param<double> offset{0};
};

TEST(BlockHandles, DeclaredInOrderRegisters) {
  BlockRegistry r;
  r.add(BlockInfo("test.scale", "k x + offset")
            .input(Scale::x, "x", "number")
            .input(Scale::k, "k", Type::number(), "factor")
            .output(Scale::out, "out", "k x + offset")
            .param(Scale::offset, "offset", 0.0, "", "added")
            .on_fire([](FireContext& c) {
              c.emit(Scale::out, c[Scale::k] * c[Scale::x] + c[Scale::offset]);
            }));
  const BlockInfo* b = r.find("test.scale");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->inputs.at(1).name, "k");
  EXPECT_EQ(b->inputs.at(0).type, Type::number());  // the handle's type when none is given
}

TEST(BlockHandles, AHandleOutOfPlaceIsADescriptorErrorNamingTheBlock) {
  // Two .input() lines swapped: the handle k (index 1) declared first.
  std::string message = descriptor_error_of([] {
    (void)BlockInfo("test.swapped", "inputs in the wrong order")
        .input(Scale::k, "k", "factor")
        .input(Scale::x, "x", "number");
  });
  EXPECT_NE(message.find("block test.swapped"), std::string::npos) << message;
  EXPECT_NE(message.find("input 'k'"), std::string::npos) << message;
  EXPECT_NE(message.find("handle index 1"), std::string::npos) << message;
  EXPECT_NE(message.find("position 0"), std::string::npos) << message;
}

TEST(BlockHandles, AHandleWhoseTypeCannotCarryThePortIsADescriptorError) {
  static constexpr In<double> x{0};
  static constexpr Out<bool> flag{0};
  static constexpr Param<std::string> name{0};
  EXPECT_NE(descriptor_error_of([] {
              (void)BlockInfo("test.bad_in", "a number handle on a string port")
                  .input(x, "x", Type::string(), "text");
            }).find("is declared string but its handle reads double"),
            std::string::npos);
  EXPECT_NE(descriptor_error_of([] {
              (void)BlockInfo("test.bad_out", "a bool handle on a vec2 output")
                  .output(flag, "flag", Type::vec2(), "point");
            }).find("output 'flag'"),
            std::string::npos);
  EXPECT_NE(descriptor_error_of([] {
              (void)BlockInfo("test.bad_param", "a string handle on a number parameter")
                  .param(name, "name", Type::number(), 1.0, "", "number");
            }).find("parameter 'name'"),
            std::string::npos);
  // A Value handle carries anything; a Vec2 handle only vec2.
  static constexpr In<Value> any{0};
  static constexpr In<geometry::Vec2> point{0};
  EXPECT_EQ(descriptor_error_of(
                [] { (void)BlockInfo("test.any", "any").input(any, "v", Type::pose(), "pose"); }),
            "(no error)");
  EXPECT_NE(descriptor_error_of([] {
              (void)BlockInfo("test.point", "vec2 only").input(point, "p", Type::pose(), "pose");
            }),
            "(no error)");
}

// State and config read as a type the descriptor does not declare.
struct Counted {
  int64_t n = 0;
};
struct Other {
  double d = 0;
};

struct Probe {
  static constexpr In<double> x{0};
  static constexpr Out<double> out{0};
};

std::shared_ptr<const Schedule> probe_diagram(const BlockRegistry& r, const std::string& type) {
  std::string text = R"({
    "format": "formica-diagram/1", "name": "probe",
    "inputs": { "x": { "type": "number" } },
    "outputs": { "y": { "type": "number" } },
    "blocks": [ { "id": "p", "type": ")" +
                     type + R"(" } ],
    "wires": [ { "from": "inputs.x", "to": "p.x" }, { "from": "p.out", "to": "outputs.y" } ]
  })";
  Diagnostics diags;
  auto spec = load_diagram_text(text, "probe.diagram.json", diags);
  EXPECT_TRUE(spec.has_value()) << format_diagnostics(diags);
  return spec ? compile(*spec, r, diags) : nullptr;
}

// Posts one message to the probe and runs its wave: the descriptor error it raised.
std::string error_of_one_wave(const std::shared_ptr<const Schedule>& schedule) {
  Runtime runtime;
  InstanceId id = runtime.add(schedule, "probe");
  runtime.start();
  runtime.post_input(id, "x", kMillisecond, Value(1.0));
  return descriptor_error_of([&] { runtime.run_until(2 * kMillisecond); });
}

BlockInfo probe_info(std::string type) {
  return BlockInfo(std::move(type), "probe")
      .input(Probe::x, "x", "number")
      .output(Probe::out, "out", "number");
}

TEST(BlockHandles, StateReadAsTheDeclaredTypeWorks) {
  BlockRegistry r;
  r.add(probe_info("test.counted").state<Counted>().on_fire([](FireContext& c) {
    c.emit(Probe::out, static_cast<double>(++c.state<Counted>().n));
  }));
  auto schedule = probe_diagram(r, "test.counted");
  ASSERT_NE(schedule, nullptr);
  Runtime runtime;
  InstanceId id = runtime.add(schedule, "probe");
  std::vector<double> got;
  runtime.on_output([&](InstanceId, const std::string&, Instant, const Value& v) {
    got.push_back(v.as_number());
  });
  runtime.start();
  runtime.post_input(id, "x", kMillisecond, Value(1.0));
  runtime.post_input(id, "x", 2 * kMillisecond, Value(1.0));
  runtime.run_until(3 * kMillisecond);
  EXPECT_EQ(got, (std::vector<double>{1.0, 2.0}));
}

TEST(BlockHandles, StateReadAsAnotherTypeThrowsNamingTheBlock) {
  BlockRegistry r;
  r.add(probe_info("test.wrong_state").state<Counted>().on_fire([](FireContext& c) {
    c.emit(Probe::out, c.state<Other>().d);
  }));
  auto schedule = probe_diagram(r, "test.wrong_state");
  ASSERT_NE(schedule, nullptr);
  std::string message = error_of_one_wave(schedule);
  EXPECT_NE(message.find("block test.wrong_state"), std::string::npos) << message;
  EXPECT_NE(message.find("state"), std::string::npos) << message;
  EXPECT_NE(message.find("block 'p'"), std::string::npos) << message;
}

TEST(BlockHandles, StateReadWithoutADeclaredStateThrows) {
  BlockRegistry r;
  r.add(probe_info("test.no_state").on_fire([](FireContext& c) {
    c.emit(Probe::out, static_cast<double>(c.state<Counted>().n));
  }));
  auto schedule = probe_diagram(r, "test.no_state");
  ASSERT_NE(schedule, nullptr);
  std::string message = error_of_one_wave(schedule);
  EXPECT_NE(message.find("declares none"), std::string::npos) << message;
}

TEST(BlockHandles, ConfigOfAnUndeclaredTypeIsRefusedAtSetup) {
  BlockRegistry r;
  r.add(probe_info("test.config")
            .config<Counted>()
            .on_setup([](SetupContext& s) {
              s.set_config(Other{2.0});
              return true;
            })
            .on_fire([](FireContext& c) { c.emit(Probe::out, c.config<Other>().d); }));
  std::string message = descriptor_error_of([&] { (void)probe_diagram(r, "test.config"); });
  EXPECT_NE(message.find("block test.config"), std::string::npos) << message;
  EXPECT_NE(message.find("setup builds a config"), std::string::npos) << message;
}

TEST(BlockHandles, ConfigReadAsAnotherTypeThrows) {
  BlockRegistry r;
  r.add(probe_info("test.config_read")
            .config<Counted>()
            .on_setup([](SetupContext& s) {
              s.set_config(Counted{3});
              return true;
            })
            .on_fire([](FireContext& c) { c.emit(Probe::out, c.config<Other>().d); }));
  auto schedule = probe_diagram(r, "test.config_read");
  ASSERT_NE(schedule, nullptr);
  std::string message = error_of_one_wave(schedule);
  EXPECT_NE(message.find("config"), std::string::npos) << message;
  EXPECT_NE(message.find("block test.config_read"), std::string::npos) << message;
}

TEST(BlockHandles, EveryLibraryBlockRegistersWithItsHandlesInPlace) {
  // standard_library() runs every descriptor's handle checks; a swapped line anywhere in
  // blocks/ throws here.
  EXPECT_NO_THROW({
    const BlockRegistry& r = standard_library();
    EXPECT_GT(r.all().size(), 90u);
  });
}

}  // namespace
}  // namespace formica
