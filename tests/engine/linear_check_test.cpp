// Checking a huge broken file costs time linear in its size (issue 15): 100,000 bad items
// of each kind are all counted, the first Diagnostics::kMaxItems are shown with their
// hints, and names are searched (did-you-mean) only for those shown, and looked up on disk
// once per distinct name. Counted, not timed: bench/check_bench.cpp measures the time.
// Also the limits that bound what one file may cost: E015, E016, E017.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica {
namespace {

constexpr size_t kItems = 100'000;

// A diagram of a clock and `n` blocks, each made by `block(i)`, with the wires `wire(i)`.
template <class Block, class Wire>
std::string diagram_text(size_t n, Block block, Wire wire) {
  std::string text = R"({"format": "formica-diagram/1", "blocks": [)"
                     R"({"id": "tick", "type": "flow.clock"})";
  for (size_t i = 0; i < n; ++i) text += ",\n" + block(i);
  text += "],\n\"wires\": [";
  for (size_t i = 0; i < n; ++i) text += (i ? ",\n" : "") + wire(i);
  return text + "]}";
}

std::string abs_block(size_t i) {
  return R"({"id": "b)" + std::to_string(i) + R"(", "type": "math.abs"})";
}
std::string wire_into_b(size_t i) {
  return R"({"from": "tick.tick", "to": "b)" + std::to_string(i) + R"(.x"})";
}

struct Checked {
  Diagnostics diags;
  uint64_t searches = 0;  // closest_name searches the check made
  uint64_t lookups = 0;   // sub-diagram files looked for on disk
};

Checked check(const std::string& text) {
  Checked c;
  const uint64_t searches = name_search_count();
  const uint64_t lookups = sub_diagram_file_lookups();
  auto spec = load_diagram_text(text, "huge.diagram.json", c.diags);
  if (spec) compile(*spec, standard_library(), c.diags);
  c.searches = name_search_count() - searches;
  c.lookups = sub_diagram_file_lookups() - lookups;
  return c;
}

// The first kMaxItems are `code` with a hint, then N001; every one is counted.
void expect_shown_and_counted(const Diagnostics& diags, const std::string& code, size_t errors) {
  EXPECT_EQ(diags.error_count(), errors);
  ASSERT_EQ(diags.items().size(), Diagnostics::kMaxItems + 1);
  for (size_t i = 0; i < Diagnostics::kMaxItems; ++i) {
    ASSERT_EQ(diags.items()[i].code, code) << i;
    ASSERT_FALSE(diags.items()[i].hint.empty()) << i;
  }
  EXPECT_EQ(diags.items().back().code, "N001");
  // What `formica check` prints: the diagnostics kept, each once.
  const std::string printed = format_diagnostics(diags);
  size_t shown = 0;
  for (size_t at = printed.find("[" + code + "]"); at != std::string::npos;
       at = printed.find("[" + code + "]", at + 1)) {
    ++shown;
  }
  EXPECT_EQ(shown, Diagnostics::kMaxItems);
  EXPECT_NE(printed.find("note[N001]: too many diagnostics"), std::string::npos);
}

TEST(LinearCheck, HundredThousandUnknownTypesSearchTheCatalogOnlyForThoseShown) {
  // All different, and ids (no dot), so each is also a sub-diagram file name to look for.
  Checked c = check(diagram_text(
      kItems,
      [](size_t i) {
        return R"({"id": "b)" + std::to_string(i) + R"(", "type": "zz)" + std::to_string(i) + "\"}";
      },
      wire_into_b));
  expect_shown_and_counted(c.diags, "E010", kItems);
  EXPECT_EQ(c.diags.items()[0].message, "unknown block type 'zz0'");
  EXPECT_LE(c.searches, Diagnostics::kMaxItems);
  EXPECT_EQ(c.lookups, kItems);  // one per distinct name: every one differs
}

TEST(LinearCheck, RepeatedUnknownTypesAreLookedUpOnDiskOncePerName) {
  Checked c = check(diagram_text(
      kItems,
      [](size_t i) {
        return R"({"id": "b)" + std::to_string(i) + R"(", "type": "part)" + std::to_string(i % 10) +
               "\"}";
      },
      wire_into_b));
  expect_shown_and_counted(c.diags, "E010", kItems);
  EXPECT_EQ(c.lookups, 10u);
}

TEST(LinearCheck, HundredThousandUnknownParametersSearchOnlyForThoseShown) {
  Checked c = check(diagram_text(
      kItems,
      [](size_t i) {
        return R"({"id": "b)" + std::to_string(i) + R"(", "type": "math.clamp", "params": {"kk)" +
               std::to_string(i) + R"(": 1}})";
      },
      [](size_t i) {
        return R"({"from": "tick.tick", "to": "b)" + std::to_string(i) + R"(.x"})";
      }));
  expect_shown_and_counted(c.diags, "E030", kItems);
  EXPECT_EQ(c.diags.items()[0].message, "block type math.clamp has no parameter 'kk0'");
  EXPECT_LE(c.searches, Diagnostics::kMaxItems);
}

TEST(LinearCheck, HundredThousandWiresToUnknownBlocksSearchTheIdsOnlyForThoseShown) {
  // Wires to c0..c99999 beside blocks b0..b99999: each hint would search 100,001 ids.
  Checked c = check(diagram_text(kItems, abs_block, [](size_t i) {
    return R"({"from": "tick.tick", "to": "c)" + std::to_string(i) + R"(.x"})";
  }));
  expect_shown_and_counted(c.diags, "E020", kItems);
  EXPECT_EQ(c.diags.items()[0].hint, "did you mean 'b0'?");
  EXPECT_LE(c.searches, Diagnostics::kMaxItems);
  // The b blocks are unwired: each is warned about too (W026), past the cap as well.
  EXPECT_EQ(c.diags.warning_count(), kItems);
}

TEST(LinearCheck, AGoodFileOfHundredThousandBlocksSearchesNoNames) {
  Checked c = check(diagram_text(kItems, abs_block, wire_into_b));
  EXPECT_EQ(c.diags.error_count(), 0u);
  EXPECT_EQ(c.diags.warning_count(), 0u);
  EXPECT_EQ(c.searches, 0u);
  EXPECT_EQ(c.lookups, 0u);
}

TEST(LinearCheck, AppendKeepsTheCountsOfWhatWasNotShown) {
  Diagnostics sub;
  for (int i = 0; i < 600; ++i) sub.add("E010", SourceLoc{}, "unknown block type");
  for (int i = 0; i < 70; ++i) sub.add("W026", SourceLoc{}, "not wired");
  Diagnostics all;
  all.add("E020", SourceLoc{}, "unknown block");
  all.append(sub);
  EXPECT_EQ(all.error_count(), 601u);
  EXPECT_EQ(all.warning_count(), 70u);
  ASSERT_EQ(all.items().size(), Diagnostics::kMaxItems + 1);
  EXPECT_EQ(all.items().back().code, "N001");
}

TEST(LinearCheck, DeferredHintsAreMadeOnlyForDiagnosticsKept) {
  Diagnostics diags;
  size_t made = 0;
  for (int i = 0; i < 2000; ++i) {
    diags.add("E010", SourceRef{}, "unknown block type", [&] {
      ++made;
      return std::string("a hint");
    });
  }
  EXPECT_EQ(made, Diagnostics::kMaxItems);
  EXPECT_EQ(diags.error_count(), 2000u);
  EXPECT_EQ(diags.items().front().hint, "a hint");
}

// E015: LinearCheck.AStringPastTheLimitIsE015 (kGeneratedCodes).
TEST(LinearCheck, AStringPastTheLimitIsE015) {
  const std::string doc(JsonLimits{}.max_string + 1, 'x');
  Diagnostics diags;
  auto spec = load_diagram_text(R"({"format": "formica-diagram/1", "doc": ")" + doc + "\"}",
                                "long.diagram.json", diags);
  EXPECT_FALSE(spec);
  ASSERT_TRUE(diags.contains("E015"));
  EXPECT_EQ(diags.items()[0].loc.line, 1);
  // One byte shorter is read.
  Diagnostics fine;
  EXPECT_TRUE(
      load_diagram_text(R"({"format": "formica-diagram/1", "doc": ")" + doc.substr(1) + "\"}",
                        "long.diagram.json", fine));
  EXPECT_FALSE(fine.contains("E015"));
}

std::string many(size_t n, const std::string& item) {
  std::string text;
  text.reserve(n * (item.size() + 1));
  for (size_t i = 0; i < n; ++i) text += (i ? "," : "") + item;
  return text;
}

// E016 and E017: LinearCheck.FilesPastTheBlockOrWireLimitAreE016AndE017 (kGeneratedCodes).
TEST(LinearCheck, FilesPastTheBlockOrWireLimitAreE016AndE017) {
  Diagnostics diags;
  auto spec =
      load_diagram_text(R"({"format": "formica-diagram/1", "blocks": [)" +
                            many(kMaxBlocksPerFile + 1, R"({"id": "a", "type": "t"})") + "]}",
                        "blocks.diagram.json", diags);
  ASSERT_TRUE(spec);
  EXPECT_TRUE(spec->blocks.empty());
  EXPECT_EQ(diags.error_count(), 1u);  // one E016, not 200,000 duplicate ids
  EXPECT_TRUE(diags.contains("E016"));

  Diagnostics wires;
  spec = load_diagram_text(R"({"format": "formica-diagram/1", "wires": [)" +
                               many(kMaxWiresPerFile + 1, R"({"from": "a.b", "to": "c.d"})") + "]}",
                           "wires.diagram.json", wires);
  ASSERT_TRUE(spec);
  EXPECT_TRUE(spec->wires.empty());
  EXPECT_EQ(wires.error_count(), 1u);
  EXPECT_TRUE(wires.contains("E017"));
}

// Each level uses the next twice: 2^20 uses of the leaf, stopped at the limit (E016 once).
TEST(LinearCheck, SubDiagramsThatMultiplyPastTheLimitAreE016Once) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "formica-linear-check-not-on-disk";
  CompileOptions options;
  options.max_blocks = 1000;
  constexpr int kLevels = 20;
  for (int k = 0; k < kLevels; ++k) {
    const std::string next = "level" + std::to_string(k + 1);
    options.files[(dir / ("level" + std::to_string(k) + ".diagram.json")).string()] =
        R"({"format": "formica-diagram/1", "blocks": [{"id": "a", "type": ")" + next +
        R"("}, {"id": "b", "type": ")" + next + R"("}]})";
  }
  options.files[(dir / ("level" + std::to_string(kLevels) + ".diagram.json")).string()] =
      R"({"format": "formica-diagram/1", "blocks": [{"id": "c", "type": "flow.clock"}]})";
  Diagnostics diags;
  auto schedule =
      compile_file((dir / "level0.diagram.json").string(), standard_library(), diags, options);
  EXPECT_FALSE(schedule);
  EXPECT_EQ(diags.error_count(), 1u) << format_diagnostics(diags);
  EXPECT_TRUE(diags.contains("E016"));
  // Below the limit the same files compile: 2^9 clocks.
  options.files[(dir / "level9.diagram.json").string()] =
      options.files[(dir / ("level" + std::to_string(kLevels) + ".diagram.json")).string()];
  Diagnostics fine;
  EXPECT_TRUE(
      compile_file((dir / "level0.diagram.json").string(), standard_library(), fine, options))
      << format_diagnostics(fine);
}

}  // namespace
}  // namespace formica
