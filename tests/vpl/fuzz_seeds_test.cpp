// The VPL importer's fuzz target (tests/fuzz/vpl_fuzz.cpp) on its seed corpus, in the normal
// build, so that the target and its seeds cannot rot: every seed goes through the target's
// own entry function once, and through vpl::import_bytes, which must give a project or a
// coded diagnostic. The hand-written programs of tests/fuzz/seeds/vpl must import; the bad
// inputs of tests/data/bad-vpl are seeds too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "sim/file_check.h"
#include "vpl/import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace formica::vpl {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = FORMICA_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Every file under the folders, in a stable order.
std::vector<fs::path> files_under(const std::vector<fs::path>& dirs) {
  std::vector<fs::path> out;
  for (const auto& d : dirs) {
    for (const auto& e : fs::recursive_directory_iterator(d)) {
      if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool coded(const Diagnostics& diags) {
  for (const auto& d : diags.items()) {
    if (d.code.size() == 4 && (d.code[0] == 'E' || d.code[0] == 'W') && d.code[1] == '3')
      return true;
  }
  return false;
}

TEST(VplFuzzSeeds, EverySeedGivesAProjectOrACodedDiagnostic) {
  auto seeds =
      files_under({kSourceDir / "tests/fuzz/seeds/vpl", kSourceDir / "tests/data/bad-vpl"});
  ASSERT_GE(seeds.size(), 20u);
  for (const auto& p : seeds) {
    std::string bytes = read(p);
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
              0)
        << p;
    Diagnostics diags;
    auto project = import_bytes(bytes, p.stem().string(), diags);
    EXPECT_TRUE(project || coded(diags)) << p << ":\n" << format_diagnostics(diags);
    if (project) {
      EXPECT_FALSE(diags.has_errors()) << p;
    }
  }
}

// The hand-written seeds are programs that import, so the fuzzer starts from inputs that
// reach the translation; their root diagrams load in the engine.
TEST(VplFuzzSeeds, TheHandWrittenSeedsImportAndTheirRootDiagramsLoad) {
  auto seeds = files_under({kSourceDir / "tests/fuzz/seeds/vpl"});
  ASSERT_GE(seeds.size(), 8u);
  for (const auto& p : seeds) {
    Diagnostics diags;
    auto project = import_bytes(read(p), "seed", diags);
    ASSERT_TRUE(project) << p << ":\n" << format_diagnostics(diags);
    ASSERT_FALSE(project->files.empty()) << p;
    EXPECT_EQ(project->files.front().first, "seed.diagram.json") << p;
    auto check = sim::check_text(project->files.front().second, "seed.diagram.json");
    EXPECT_TRUE(check.diagram.has_value()) << p << ":\n" << format_diagnostics(check.diags);
  }
}

// import_bytes is import_project's pipeline: a gzip stream gives the same files as the XML
// it holds, and a gzip file on disk the same diagnostics as its bytes in memory.
TEST(VplFuzzSeeds, ImportBytesIsImportProjectsPipeline) {
  fs::path seeds = kSourceDir / "tests/fuzz/seeds/vpl";
  Diagnostics plain_diags, packed_diags;
  auto plain = import_bytes(read(seeds / "drive-and-bumper.xml"), "drive", plain_diags);
  auto packed =
      import_bytes(read(seeds / "drive-and-bumper.xml.compressed"), "drive", packed_diags);
  ASSERT_TRUE(plain && packed) << format_diagnostics(plain_diags)
                               << format_diagnostics(packed_diags);
  EXPECT_EQ(plain->files, packed->files);

  for (const auto& p : files_under({kSourceDir / "tests/data/bad-vpl"})) {
    std::string bytes = read(p);
    if (bytes.size() < 2 || static_cast<unsigned char>(bytes[0]) != 0x1f) continue;
    Diagnostics on_disk, in_memory;
    import_project(p.string(), on_disk);
    import_bytes(bytes, p.string(), in_memory);
    std::vector<std::string> a, b;
    for (const auto& d : on_disk.items()) a.push_back(d.code);
    for (const auto& d : in_memory.items()) b.push_back(d.code);
    EXPECT_EQ(a, b) << p;
    EXPECT_FALSE(a.empty()) << p;
  }
}

}  // namespace
}  // namespace formica::vpl
