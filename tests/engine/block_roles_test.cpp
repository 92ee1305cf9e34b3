// Roles are descriptor flags: the engine tells Notify/Reply blocks and the implicit fault
// output by what the descriptor says, not by names.
#include <gtest/gtest.h>

#include <stdexcept>

#include "blocks/library.h"
#include "engine/block/block_info.h"

namespace formica {
namespace {

TEST(BlockRoles, NotifyAndReplySendToADiagramOutput) {
  const BlockRegistry& lib = standard_library();
  EXPECT_EQ(lib.find("flow.notify")->block_role, BlockRole::Notify);
  EXPECT_EQ(lib.find("flow.reply")->block_role, BlockRole::Reply);
  for (const auto& b : lib.all()) {
    const bool sends = b.type == "flow.notify" || b.type == "flow.reply";
    EXPECT_EQ(b.sends_to_diagram_output(), sends) << b.type;
    EXPECT_NE(b.block_role, BlockRole::Boundary) << b.type;
  }
}

TEST(BlockRoles, EveryBlockEndsWithItsFaultOutput) {
  for (const auto& b : standard_library().all()) {
    if (b.is_layout_only) {
      EXPECT_TRUE(b.outputs.empty()) << b.type;
      continue;
    }
    ASSERT_FALSE(b.outputs.empty()) << b.type;
    EXPECT_TRUE(b.outputs.back().is_fault) << b.type;
    EXPECT_EQ(b.outputs.back().name, "error") << b.type;
    for (size_t o = 0; o + 1 < b.outputs.size(); ++o) EXPECT_FALSE(b.outputs[o].is_fault) << b.type;
  }
}

TEST(BlockRoles, AnOutputNamedErrorIsAProgrammerError) {
  BlockRegistry r;
  BlockInfo b("test.block", "declares its own error");
  b.output("error", Type::string()).on_fire([](FireContext&) {});
  EXPECT_THROW(r.add(b), std::logic_error);
}

}  // namespace
}  // namespace formica
