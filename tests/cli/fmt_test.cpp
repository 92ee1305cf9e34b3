// `formica fmt`, end to end: the program itself on copies of shipped files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "engine/json/canonical.h"
#include "formica_process.h"

namespace formica::cli {
namespace {

namespace fs = std::filesystem;
using formica::testing::Ran;
using formica::testing::read_text;
using formica::testing::run_formica;
using formica::testing::scratch_dir;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

const fs::path kCounter = formica::testing::source_dir() / "diagrams/examples/counter.diagram.json";

// The shipped counter as no one would lay it out: on one line (the form without rules),
// with blank lines after. The same values, so its canonical form is the shipped file.
std::string messy(const std::string& canonical) {
  Diagnostics diags;
  auto flat = canonical_text(canonical, CanonicalForm{"flat", {}}, "", diags);
  EXPECT_TRUE(flat) << format_diagnostics(diags);
  return flat.value_or("") + "\n\n";
}

ino_t inode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_ino;
}

TEST(CliFmt, CheckNamesTheFileThatWouldChangeExitsOneAndChangesNothing) {
  const fs::path dir = scratch_dir("fmt-check");
  const fs::path file = dir / "counter.diagram.json";
  const std::string before = messy(read_text(kCounter));
  write_text(file, before);
  write_text(dir / "ok.diagram.json", read_text(kCounter));
  Ran r = run_formica({"fmt", "--check", file.string(), (dir / "ok.diagram.json").string()});
  EXPECT_EQ(r.code, kExitFailed) << r.out << r.err;
  EXPECT_EQ(r.out, "would reformat " + file.string() +
                       "\n2 files: 1 would be reformatted, 1 already canonical\n");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_text(file), before);
}

TEST(CliFmt, RewritesAFileInItsCanonicalForm) {
  const fs::path dir = scratch_dir("fmt-rewrite");
  const fs::path file = dir / "counter.diagram.json";
  write_text(file, messy(read_text(kCounter)));
  Ran r = run_formica({"fmt", file.string()});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out,
            "reformatted " + file.string() + "\n1 file: 1 reformatted, 0 already canonical\n");
  EXPECT_EQ(read_text(file), read_text(kCounter));
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  // And now it is canonical.
  EXPECT_EQ(run_formica({"fmt", "--check", file.string()}).code, kExitOk);
}

TEST(CliFmt, ACanonicalFileIsNotTouched) {
  const fs::path dir = scratch_dir("fmt-untouched");
  const fs::path file = dir / "counter.diagram.json";
  write_text(file, read_text(kCounter));
  const auto long_ago = fs::file_time_type::clock::now() - std::chrono::hours(24 * 365);
  fs::last_write_time(file, long_ago);
  const ino_t inode_before = inode(file);
  Ran r = run_formica({"fmt", file.string()});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, "1 file: 0 reformatted, 1 already canonical\n");
  EXPECT_EQ(fs::last_write_time(file), long_ago);
  EXPECT_EQ(inode(file), inode_before);  // not replaced by a rewrite
  EXPECT_EQ(read_text(file), read_text(kCounter));
}

TEST(CliFmt, BrokenJsonExitsOneWithItsLineAndColumnAndIsLeftAsItIs) {
  const fs::path dir = scratch_dir("fmt-broken");
  const fs::path bad = dir / "bad.diagram.json";
  const std::string text = "{\n  \"format\": \"formica-diagram/1\",\n  \"blocks\": [1,]\n}\n";
  write_text(bad, text);
  const fs::path good = dir / "good.diagram.json";
  write_text(good, messy(read_text(kCounter)));
  Ran r = run_formica({"fmt", bad.string(), (dir / "missing.json").string(), good.string()});
  EXPECT_EQ(r.code, kExitFailed);
  EXPECT_NE(r.err.find(bad.string() + ":3:15: error[E001]: trailing comma"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("error[E007]: cannot read"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(bad), text);
  // The other files are formatted all the same.
  EXPECT_EQ(read_text(good), read_text(kCounter));
  EXPECT_NE(r.out.find("3 files: 1 reformatted, 0 already canonical, 2 with errors"),
            std::string::npos)
      << r.out;
}

TEST(CliFmt, AFileWithoutAFormatItKnowsIsRefused) {
  const fs::path dir = scratch_dir("fmt-format");
  const fs::path file = dir / "x.diagram.json";
  write_text(file, "{\"format\": \"formica-diagram/9\"}");
  Ran r = run_formica({"fmt", file.string()});
  EXPECT_EQ(r.code, kExitFailed);
  EXPECT_NE(r.err.find(file.string() + ":1:12: error[E003]: no canonical form for format "
                                       "'formica-diagram/9'"),
            std::string::npos)
      << r.err;
}

TEST(CliFmt, StdoutPrintsTheCanonicalTextAndWritesNothing) {
  const fs::path dir = scratch_dir("fmt-stdout");
  const fs::path file = dir / "counter.diagram.json";
  const std::string before = messy(read_text(kCounter));
  write_text(file, before);
  Ran r = run_formica({"fmt", "--stdout", file.string()});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, read_text(kCounter));
  EXPECT_EQ(read_text(file), before);
}

TEST(CliFmt, ADashReadsStdinAndPrintsItsCanonicalText) {
  std::istringstream in(messy(read_text(kCounter)));
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(fmt(FmtOptions{{"-"}, false, false}, in, out, err), kExitOk) << err.str();
  EXPECT_EQ(out.str(), read_text(kCounter));
  std::istringstream broken("{\"format\": ");
  std::ostringstream out2;
  EXPECT_EQ(fmt(FmtOptions{{"-"}, true, false}, broken, out2, err), kExitFailed);
  EXPECT_NE(err.str().find("<stdin>:1:12: error[E001]"), std::string::npos) << err.str();
}

TEST(CliFmt, BadUsageExitsTwo) {
  for (const std::vector<std::string>& line : std::vector<std::vector<std::string>>{
           {"fmt"}, {"fmt", "--check", "--stdout", kCounter.string()}, {"fmt", "--wrap", "x"}}) {
    Ran r = run_formica(line);
    EXPECT_EQ(r.code, kExitUsage) << line.back() << "\n" << r.err;
    EXPECT_NE(r.err.find("see 'formica fmt --help'"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(CliFmt, EveryShippedFileIsAlreadyCanonical) {
  std::vector<std::string> line = {"fmt", "--check"};
  for (const auto& f : formica::testing::shipped_json_files()) {
    line.push_back(f.lexically_relative(formica::testing::source_dir()).string());
  }
  Ran r = run_formica(line);
  EXPECT_EQ(r.code, kExitOk) << r.out << r.err;
  EXPECT_EQ(r.out, std::to_string(line.size() - 2) + " files: 0 would be reformatted, " +
                       std::to_string(line.size() - 2) + " already canonical\n");
}

}  // namespace
}  // namespace formica::cli
