#include "studio/server/project_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "studio_test_util.h"

namespace formica::studio {
namespace {

namespace fs = std::filesystem;
using testing::studio_project;

TEST(StudioProjectDir, ResolvesInsideAndRefusesEverythingThatLeadsOut) {
  fs::path dir = studio_project("resolve");
  fs::create_symlink("/etc", dir / "etc-link");
  fs::create_symlink(dir / "diagrams", dir / "inner-link");
  ProjectDir project(dir);
  auto inside = project.resolve("diagrams/leader.diagram.json");
  ASSERT_TRUE(inside);
  EXPECT_EQ(*inside, fs::canonical(dir / "diagrams/leader.diagram.json"));
  EXPECT_TRUE(project.resolve("out/new/file.txt"));  // need not exist yet
  EXPECT_TRUE(project.resolve("inner-link/leader.diagram.json"));
  EXPECT_FALSE(project.resolve("../etc/passwd"));
  EXPECT_FALSE(project.resolve("diagrams/../../etc/passwd"));
  EXPECT_FALSE(project.resolve("/etc/passwd"));
  EXPECT_FALSE(project.resolve("etc-link/passwd"));
  EXPECT_FALSE(project.resolve(""));
  EXPECT_FALSE(project.resolve(std::string("diagrams/\0x", 10)));
}

TEST(StudioProjectDir, ListsFormicaFilesWithTheCheckersDiagnostics) {
  fs::path dir = studio_project("listing");
  std::ofstream(dir / "diagrams" / "broken.diagram.json")
      << R"({"format": "formica-diagram/1", "doc": "a typo", "blocks": [{"id": "a", "type": "math.ad"}], "wires": []})";
  std::ofstream(dir / "package.json") << R"({"name": "not ours"})";
  fs::create_directories(dir / "out" / "old");
  fs::copy_file(dir / "diagrams/leader.diagram.json", dir / "out/old/leader.diagram.json");
  ProjectDir project(dir);
  auto listing = project.listing();
  std::map<std::string, nlohmann::ordered_json> by_path;
  for (auto& f : listing["files"]) by_path[f["path"]] = f;
  EXPECT_FALSE(by_path.contains("package.json"));
  EXPECT_FALSE(by_path.contains("out/old/leader.diagram.json"));
  // Every file the studio lists is one the checker knows; a tutorial's changes file is not.
  for (const auto& [path, file] : by_path) EXPECT_FALSE(path.ends_with("changes.json")) << path;
  // The READMEs, for the folders' text (a tutorial's step), by path; none from out/.
  std::ofstream(dir / "out" / "old" / "README.md") << "# a run's notes";
  auto readmes = ProjectDir(dir).listing()["readmes"];
  ASSERT_TRUE(readmes.is_array());
  std::vector<std::string> paths(readmes.begin(), readmes.end());
  EXPECT_TRUE(std::is_sorted(paths.begin(), paths.end()));
  EXPECT_NE(std::find(paths.begin(), paths.end(), "diagrams/tutorials/05-go-to-a-point/README.md"),
            paths.end());
  for (const auto& p : paths) EXPECT_FALSE(p.starts_with("out/")) << p;
  ASSERT_TRUE(by_path.contains("diagrams/scenarios/paper.scenario.json"));
  EXPECT_EQ(by_path["diagrams/scenarios/paper.scenario.json"]["kind"], "scenario");
  EXPECT_EQ(by_path["diagrams/scenarios/paper.scenario.json"]["errors"], 0);
  auto& broken = by_path["diagrams/broken.diagram.json"];
  EXPECT_EQ(broken["kind"], "diagram");
  EXPECT_EQ(broken["doc"], "a typo");
  ASSERT_GE(broken["errors"].get<int>(), 1);
  EXPECT_EQ(broken["diagnostics"][0]["severity"], "error");
  EXPECT_EQ(broken["diagnostics"][0]["file"], "diagrams/broken.diagram.json");
  // A changed file is checked again.
  std::ofstream(dir / "diagrams" / "broken.diagram.json")
      << R"({"format": "formica-diagram/1", "doc": "fixed", "blocks": [], "wires": []})";
  bool fixed = false;
  auto again = project.listing();
  for (auto& f : again["files"]) {
    if (f["path"] == "diagrams/broken.diagram.json") fixed = f["doc"] == "fixed";
  }
  EXPECT_TRUE(fixed);
}

TEST(StudioProjectDir, AFolderThatIsNotOneIsRefused) {
  EXPECT_THROW(ProjectDir("/no/such/folder"), std::invalid_argument);
}

}  // namespace
}  // namespace formica::studio
