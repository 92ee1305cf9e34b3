// VPL's List and List Functions activities (docs/vpl-import.md, "Lists"): the hand-written
// programs of tests/fuzz/seeds/vpl that use them import with no error, become expressions of
// the list functions, and run headless to the lists VPL would have made.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "vpl/import.h"

namespace formica::vpl {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kSourceDir = FORMICA_SOURCE_DIR;

struct Imported {
  fs::path dir;
  json diagram;  // the root diagram
  Diagnostics diags;
};

// A seed imported into a fresh folder.
Imported import_seed(const std::string& seed) {
  std::ifstream in(kSourceDir / "tests/fuzz/seeds/vpl" / (seed + ".xml"), std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), {}};
  Imported r;
  r.dir =
      fs::temp_directory_path() / ("formica-vpllist-" + seed + "-" + std::to_string(::getpid()));
  fs::remove_all(r.dir);
  auto p = import_bytes(bytes, "lists", r.diags);
  EXPECT_TRUE(p.has_value()) << format_diagnostics(r.diags);
  if (!p) return r;
  for (const auto& [path, text] : p->files) {
    fs::create_directories((r.dir / path).parent_path());
    std::ofstream(r.dir / path, std::ios::binary) << text;
  }
  r.diagram = json::parse(std::ifstream(r.dir / "lists.diagram.json"));
  return r;
}

std::vector<std::string> expressions(const json& diagram) {
  std::vector<std::string> out;
  for (const auto& b : diagram["blocks"]) {
    if (b["type"] == "flow.calculate") out.push_back(b["params"]["expression"]);
  }
  return out;
}

bool has(const std::vector<std::string>& all, const std::string& e) {
  return std::find(all.begin(), all.end(), e) != all.end();
}

std::string run(const Imported& r) {
  std::ostringstream out, err;
  int code = cli::run_command_line({"run", (r.dir / "lists.diagram.json").string()}, out, err);
  EXPECT_EQ(code, cli::kExitOk) << err.str() << out.str();
  return out.str();
}

// List and List Functions as nodes of their own, each function's inputs from VPL's data
// connection: [] -> append 5 -> append 1.5 -> insert 7.25 at 0 -> remove at 1 -> sort, count.
TEST(VplLists, ListFunctionNodesBuildAppendInsertRemoveSortAndCount) {
  Imported r = import_seed("list-functions");
  EXPECT_FALSE(r.diags.has_errors()) << format_diagnostics(r.diags);
  EXPECT_FALSE(r.diags.contains("W310")) << format_diagnostics(r.diags);
  auto e = expressions(r.diagram);
  EXPECT_TRUE(has(e, "list<number>()")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "append(value, 5.0)")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "insert(value, 0, 7.25)")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "remove_at(value, 1)")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "sort(value)")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "value.Count")) << r.diagram.dump(1);
  std::string out = run(r);
  EXPECT_NE(out.find("Sorted = [1.5, 7.25]\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Count = 2\n"), std::string::npos) << out;
  EXPECT_NE(out.find(", 0 unhandled faults"), std::string::npos) << out;
}

// A List as a Calculate in a List box, and List Functions called like a service box: [] ->
// append 4 -> append 9 -> concatenate with itself -> reverse; its item 1; and a remove past
// the end, whose fault goes out of the call's fault pin.
TEST(VplLists, ListFunctionCallsConcatenateReverseGetAnItemAndFaultPastTheEnd) {
  Imported r = import_seed("list-service-calls");
  EXPECT_FALSE(r.diags.has_errors()) << format_diagnostics(r.diags);
  EXPECT_FALSE(r.diags.contains("W310")) << format_diagnostics(r.diags);
  auto e = expressions(r.diagram);
  EXPECT_TRUE(has(e, "list<int>()")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "concat(value, value)")) << r.diagram.dump(1);
  EXPECT_TRUE(has(e, "value[1]")) << r.diagram.dump(1);
  std::string out = run(r);
  EXPECT_NE(out.find("Reversed = [9, 4, 9, 4]\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Second = 4\n"), std::string::npos) << out;
  size_t failed = out.find("Failed = {");
  ASSERT_NE(failed, std::string::npos) << out;
  EXPECT_NE(out.find("index.range", failed), std::string::npos) << out;
  EXPECT_NE(out.find("index 4 is out of range for a list of 4", failed), std::string::npos) << out;
}

// A List that nothing feeds makes its list once at start, as a Data is sent.
TEST(VplLists, AListWithNoConnectionInMakesItsListAtStart) {
  Imported r = import_seed("list-functions");
  std::string from = "<Connection><From>program.activity.Start.request</From>";
  std::string text;
  {
    std::ifstream in(kSourceDir / "tests/fuzz/seeds/vpl/list-functions.xml", std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find("</Connection>", at) + 13 - at);
  Diagnostics diags;
  auto p = import_bytes(text, "lists", diags);
  ASSERT_TRUE(p) << format_diagnostics(diags);
  for (const auto& [path, body] : p->files) {
    std::ofstream(r.dir / path, std::ios::binary) << body;
  }
  json d = json::parse(std::ifstream(r.dir / "lists.diagram.json"));
  int starts = 0;
  for (const auto& b : d["blocks"]) starts += b["type"] == "flow.start";
  EXPECT_EQ(starts, 1) << d.dump(1);
  EXPECT_NE(run(r).find("Sorted = [1.5, 7.25]\n"), std::string::npos);
}

// A function the importer does not know is W310, and the program still imports.
TEST(VplLists, AnUnknownListFunctionIsW310) {
  std::ifstream in(kSourceDir / "tests/fuzz/seeds/vpl/list-functions.xml", std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), {}};
  std::string from = "<Function>Sort</Function>";
  bytes.replace(bytes.find(from), from.size(), "<Function>Shuffle</Function>");
  Diagnostics diags;
  auto p = import_bytes(bytes, "lists", diags);
  ASSERT_TRUE(p) << format_diagnostics(diags);
  ASSERT_TRUE(diags.contains("W310")) << format_diagnostics(diags);
  bool named = false;
  for (const auto& d : diags.items()) named |= d.message.find("'Shuffle'") != std::string::npos;
  EXPECT_TRUE(named) << format_diagnostics(diags);
}

}  // namespace
}  // namespace formica::vpl
