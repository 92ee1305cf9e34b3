// `formica layouts`: random layouts of the paper's formation as scenario files that
// `formica check` and `formica test` read where they are written (docs/cli.md#layouts).
#include "sim/layouts.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "cli/commands.h"
#include "formica_process.h"

namespace formica::cli {
namespace {

namespace fs = std::filesystem;

TEST(CliLayouts, WritesCountFilesFromTheSeedThatCheckCleanWhereTheyAre) {
  const fs::path dir = formica::testing::scratch_dir("layouts");
  LayoutsOptions o;
  o.out_dir = (dir / "out").string();
  o.seed = 41;
  o.count = 2;
  o.diagrams_dir = (formica::testing::source_dir() / "diagrams").string();
  std::ostringstream out, err;
  ASSERT_EQ(layouts(o, out, err), kExitOk) << err.str();
  const fs::path first = dir / "out" / "layout-41.scenario.json";
  const fs::path second = dir / "out" / "layout-42.scenario.json";
  EXPECT_EQ(out.str(), first.string() + "\n" + second.string() + "\n");
  EXPECT_FALSE(fs::exists(dir / "out" / "layout-43.scenario.json"));
  std::ostringstream checked;
  CheckOptions c;
  c.files = {first.string(), second.string()};
  EXPECT_EQ(check(c, checked), kExitOk) << checked.str();
  // The file is the generator's scenario for that seed, in canonical form.
  EXPECT_EQ(nlohmann::ordered_json::parse(formica::testing::read_text(first))["doc"],
            sim::random_layout(41, {})["doc"]);
}

TEST(CliLayouts, NeedsAnOutFolder) {
  std::ostringstream out, err;
  EXPECT_EQ(run_command_line({"layouts"}, out, err), kExitUsage);
  EXPECT_NE(err.str().find("--out"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace formica::cli
