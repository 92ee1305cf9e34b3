// Sub-diagrams: flattened at compile time (no boundary blocks left at run time), parameters
// passed down, diagnostics naming the path.
#include <gtest/gtest.h>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "support/paths.h"

namespace formica {
namespace {

std::string sub(const char* name) {
  return (formica::testing::data_dir() / "sub" / name).string();
}

TEST(Subdiagram, FlattensWithoutBoundaryBlocks) {
  Diagnostics diags;
  auto s = compile_file(sub("two_offsets.diagram.json"), standard_library(), diags);
  ASSERT_TRUE(s) << format_diagnostics(diags);
  // 4 sub-diagram instances of `offset` (1 + 1 + 2 nested), 4 blocks each, plus the root's
  // boundary: one input and three outputs. Nothing else: sub-diagram inputs and outputs are
  // wires, not blocks.
  int boundary = 0;
  for (const auto& b : s->blocks) boundary += b.info->type.rfind("formica.", 0) == 0;
  EXPECT_EQ(boundary, 4);
  EXPECT_EQ(s->blocks.size(), 4u * 4u + 4u);
  EXPECT_GE(s->find_block("nested/second/sum"), 0) << "paths keep the nesting";
  EXPECT_GE(s->find_block("plus_hundred/k"), 0);
}

TEST(Subdiagram, ParametersDifferPerUse) {
  Diagnostics diags;
  auto s = compile_file(sub("two_offsets.diagram.json"), standard_library(), diags);
  ASSERT_TRUE(s) << format_diagnostics(diags);
  auto k_of = [&](const char* path) {
    int b = s->find_block(path);
    EXPECT_GE(b, 0) << path;
    return s->params[s->blocks[static_cast<size_t>(b)].param_begin].as_number();
  };
  EXPECT_EQ(k_of("plus_one/k"), 1.0);
  EXPECT_EQ(k_of("plus_hundred/k"), 100.0);
  EXPECT_EQ(k_of("nested/first/k"), 5.0);
  EXPECT_EQ(k_of("nested/second/k"), 5.0);
}

TEST(Subdiagram, DiagnosticNamesThePath) {
  Diagnostics diags;
  auto s = compile_file(sub("bad_inner.diagram.json"), standard_library(), diags);
  EXPECT_FALSE(s);
  ASSERT_TRUE(diags.contains("E031")) << format_diagnostics(diags);
  bool found = false;
  for (const auto& d : diags.items()) {
    if (d.code == "E031" && d.block == "inner") found = true;
  }
  EXPECT_TRUE(found) << format_diagnostics(diags);
}

}  // namespace
}  // namespace formica

namespace formica {
namespace {

TEST(Subdiagram, NestedRangeErrorNamesTheFullPath) {
  Diagnostics diags;
  auto s = compile_file(sub("bad_period.diagram.json"), standard_library(), diags);
  EXPECT_FALSE(s);
  bool found = false;
  for (const auto& d : diags.items()) {
    if (d.code == "E032" && d.block == "outer/inner/clock") {
      found = true;
      EXPECT_NE(d.loc.file.find("ticker.diagram.json"), std::string::npos) << d.loc.file;
      EXPECT_GT(d.loc.line, 0);
    }
  }
  EXPECT_TRUE(found) << format_diagnostics(diags);
}

}  // namespace
}  // namespace formica
