// The generated documents must match what the code says: docs/blocks.md from the block
// descriptors, docs/diagnostics.md from the code table. Regenerate with
//   build/cli/formica blocks --markdown > docs/blocks.md
//   build/cli/formica diagnostics --markdown > docs/diagnostics.md
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "blocks/library.h"
#include "cli/commands.h"
#include "support/paths.h"

namespace formica {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Catalog, BlocksDocIsUpToDate) {
  EXPECT_EQ(read(formica::testing::source_dir() / "docs" / "blocks.md"), cli::blocks_markdown())
      << "docs/blocks.md is stale: run build/cli/formica blocks --markdown > docs/blocks.md";
}

TEST(Catalog, DiagnosticsDocIsUpToDate) {
  EXPECT_EQ(read(formica::testing::source_dir() / "docs" / "diagnostics.md"),
            cli::diagnostics_markdown())
      << "docs/diagnostics.md is stale: run build/cli/formica diagnostics --markdown > "
         "docs/diagnostics.md";
}

TEST(Catalog, EveryBlockPortAndParameterIsDocumented) {
  for (const auto& b : standard_library().all()) {
    EXPECT_FALSE(b.doc.empty()) << b.type;
    for (const auto& p : b.inputs) EXPECT_FALSE(p.doc.empty()) << b.type << " input " << p.name;
    for (const auto& p : b.outputs) EXPECT_FALSE(p.doc.empty()) << b.type << " output " << p.name;
    for (const auto& p : b.params) EXPECT_FALSE(p.doc.empty()) << b.type << " param " << p.name;
  }
}

TEST(Catalog, EveryFamilyIsThere) {
  std::set<std::string> families;
  for (const auto& b : standard_library().all()) families.insert(b.family);
  for (const char* f :
       {"flow", "math", "logic", "drive", "formation", "control", "sensor", "actuator", "comms"}) {
    EXPECT_TRUE(families.count(f)) << f;
  }
}

}  // namespace
}  // namespace formica
