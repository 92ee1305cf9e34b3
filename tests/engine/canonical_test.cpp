// The canonical form (docs/diagram-format.md, "Canonical form") and its one formatter,
// engine/json/canonical.h: every value kept exactly, the layout a function of the values.
#include "engine/json/canonical.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "support/paths.h"

namespace formica {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string canonical(std::string_view text) {
  std::string error;
  auto out = canonical_text(text, error);
  EXPECT_TRUE(out) << error << "\n" << text;
  return out.value_or("");
}

// Every string (keys too) and every other scalar exactly as written, sorted: a lexer of its
// own, so that the formatter's scanner is not its own judge.
std::vector<std::string> scalar_texts(std::string_view s) {
  std::vector<std::string> tokens;
  for (size_t i = 0; i < s.size();) {
    if (std::string_view("{}[],: \t\r\n").find(s[i]) != std::string_view::npos) {
      ++i;
      continue;
    }
    size_t j = i + 1;
    if (s[i] == '"') {
      while (j < s.size() && s[j] != '"') j += s[j] == '\\' ? 2 : 1;
      ++j;
    } else {
      while (j < s.size() && std::string_view("{}[],: \t\r\n").find(s[j]) == std::string_view::npos)
        ++j;
    }
    tokens.emplace_back(s.substr(i, j - i));
    i = j;
  }
  std::sort(tokens.begin(), tokens.end());
  return tokens;
}

void expect_same_values(std::string_view before, std::string_view after, const std::string& what) {
  // Unordered objects (the form reorders some keys), ordered arrays, numbers by kind and value.
  EXPECT_EQ(nlohmann::json::parse(before), nlohmann::json::parse(after)) << what;
  EXPECT_EQ(scalar_texts(before), scalar_texts(after)) << what;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The line of text that holds needle (exactly one must).
std::string line_with(const std::string& text, std::string_view needle) {
  std::vector<std::string> found;
  for (const auto& line : lines(text)) {
    if (line.find(needle) != std::string::npos) found.push_back(line);
  }
  EXPECT_EQ(found.size(), 1u) << needle << "\n" << text;
  return found.empty() ? "" : found.front();
}

// The same values on one line: the form with no rules writes everything inline.
std::string one_line(std::string_view text) {
  Diagnostics diags;
  const CanonicalForm flat{"flat", {}};
  auto out = canonical_text(text, flat, "", diags);
  EXPECT_TRUE(out) << format_diagnostics(diags);
  return out.value_or("");
}

TEST(CanonicalForm, EveryShippedFileIsInCanonicalForm) {
  const auto files = testing::shipped_json_files();
  ASSERT_GT(files.size(), 30u);
  for (const auto& file : files) {
    const std::string text = read(file);
    EXPECT_EQ(canonical(text), text)
        << file.string() << " is not in canonical form: run build/cli/formica fmt "
        << file.lexically_relative(testing::source_dir()).string();
  }
}

TEST(CanonicalForm, IsIdempotentAndKeepsEveryValueOfEveryShippedFile) {
  for (const auto& file : testing::shipped_json_files()) {
    const std::string text = read(file);
    const std::string once = canonical(text);
    EXPECT_EQ(canonical(once), once) << file;
    expect_same_values(text, once, file.string());
  }
}

TEST(CanonicalForm, DependsOnTheValuesNotOnHowTheFileWasLaidOut) {
  // Every shipped file on one line, then formatted: the same bytes as the file.
  for (const auto& file : testing::shipped_json_files()) {
    const std::string text = read(file);
    const std::string flat = one_line(text);
    EXPECT_EQ(std::count(flat.begin(), flat.end(), '\n'), 1) << file;
    EXPECT_EQ(canonical(flat), canonical(text)) << file;
  }
}

TEST(CanonicalForm, NumbersKeepTheirSourceText) {
  const std::string text = R"({"format": "formica-diagram/1", "view": {"a": [0, 0.0, 1e-3, -0,
      1E+5, 2.50, 12345678901234567890123, -1.0e-300]}})";
  const std::string out = canonical(text);
  EXPECT_EQ(line_with(out, "\"a\""),
            "    \"a\": [0, 0.0, 1e-3, -0, 1E+5, 2.50, 12345678901234567890123, -1.0e-300]");
  expect_same_values(text, out, text);
}

TEST(CanonicalForm, StringsKeepTheirEscapes) {
  const std::string text =
      R"({"format":"formica-diagram/1","doc":"caf\u00e9 caf\u00C9 café \/ \"q\" \\ \t \ud83d\ude00"})";
  const std::string out = canonical(text);
  EXPECT_EQ(line_with(out, "\"doc\""),
            R"(  "doc": "caf\u00e9 caf\u00C9 café \/ \"q\" \\ \t \ud83d\ude00")");
  expect_same_values(text, out, text);
}

TEST(CanonicalForm, PutsTheTopLevelBlockAndWireKeysInOrderWithViewLast) {
  const std::string text = R"({"view": {"b": [1, 2]}, "wires": [{"doc": "w", "to": "b.in",
      "from": "a.out"}], "custom": 1, "blocks": [{"doc": "d", "x": true, "params": {"z": 1, "a": 2},
      "type": "flow.noop", "id": "b"}], "name": "n", "format": "formica-diagram/1", "later": 2})";
  const std::vector<std::string> expected = {
      "{",
      R"(  "format": "formica-diagram/1",)",
      R"(  "name": "n",)",
      R"(  "blocks": [)",
      R"(    {"id": "b", "type": "flow.noop", "params": {"z": 1, "a": 2}, "doc": "d", "x": true})",
      R"(  ],)",
      R"(  "wires": [)",
      R"(    {"from": "a.out", "to": "b.in", "doc": "w"})",
      R"(  ],)",
      R"(  "custom": 1,)",
      R"(  "later": 2,)",
      R"(  "view": {)",
      R"(    "b": [1, 2])",
      R"(  })",
      "}",
  };
  EXPECT_EQ(lines(canonical(text)), expected);
}

TEST(CanonicalForm, AKeyIsKnownByItsValueNotItsEscapes) {
  // "\u0076iew" is the key view: still last, and still written as it was.
  const std::string text = R"({"\u0076iew": {}, "format": "formica-diagram/1", "name": "n"})";
  const auto got = lines(canonical(text));
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[3], R"(  "\u0076iew": {})");
}

TEST(CanonicalForm, MovingABlockChangesExactlyOneLine) {
  const std::string file = read(testing::source_dir() / "diagrams/examples/counter.diagram.json");
  const auto before = lines(canonical(one_line(file)));
  std::string moved = file;
  const std::string at = "\"store\": [360, 40]";
  ASSERT_NE(moved.find(at), std::string::npos);
  moved.replace(moved.find(at), at.size(), "\"store\": [1360, 1040]");
  const auto after = lines(canonical(one_line(moved)));
  ASSERT_EQ(before.size(), after.size());
  int changed = 0;
  for (size_t i = 0; i < before.size(); ++i) changed += before[i] != after[i];
  EXPECT_EQ(changed, 1);
}

TEST(CanonicalForm, WritesOneDeclarationBlockWireAndViewEntryALine) {
  const std::string out =
      canonical(one_line(read(testing::source_dir() / "diagrams/follower.diagram.json")));
  const auto json = nlohmann::json::parse(out);
  for (const auto& b : json["blocks"]) {
    EXPECT_TRUE(
        line_with(out, "{\"id\": \"" + b["id"].get<std::string>() + "\"").starts_with("    {"));
  }
  for (const auto& w : json["wires"]) {
    line_with(out, "{\"from\": \"" + w["from"].get<std::string>() + "\", \"to\": \"" +
                       w["to"].get<std::string>() + "\"");
  }
  for (const auto& [id, xy] : json["view"].items()) {
    std::string line = line_with(out, "\"" + id + "\": [");
    if (line.ends_with(",")) line.pop_back();
    EXPECT_EQ(line, "    \"" + id + "\": [" + xy[0].dump() + ", " + xy[1].dump() + "]");
  }
  for (const char* section : {"params", "outputs", "variables"}) {
    for (const auto& [name, decl] : json[section].items()) {
      std::string line = line_with(out, "    \"" + name + "\": {\"type\"");
      if (line.ends_with(",")) line.pop_back();
      EXPECT_EQ(nlohmann::json::parse("{" + line + "}")[name], decl) << section << " " << name;
    }
  }
}

TEST(CanonicalForm, AScenarioPutsOneRobotObstacleStepEventAndReachALine) {
  const std::string text = R"({"expect": {"reach": [{"robot": "r1", "x": 1, "z": 2, "within": 0.1},
      {"robot": "r2", "x": 3, "z": 4, "within": 0.1}], "formations_seen": ["square", "line"],
      "max_collisions": 0}, "events": [{"at": 12, "do": "kill_robot", "robot": "r2"}],
      "operator": {"robot": "r1", "timeline": [{"at": 0, "axes": {"forward": 0.5}},
      {"at": 1, "buttons": {"line": true}}]}, "robots": [{"name": "r1", "start": {"x": 0, "z": 0}},
      {"name": "r2", "start": {"x": 1, "z": 0}}], "world": {"step": 0.01, "obstacles": [
      {"shape": "box", "pose": {"x": 1, "z": 1}}, {"shape": "cylinder", "radius": 0.2}]},
      "seed": 1, "duration": 5, "name": "s", "format": "formica-scenario/1"})";
  const std::vector<std::string> expected = {
      "{",
      R"(  "format": "formica-scenario/1",)",
      R"(  "name": "s",)",
      R"(  "duration": 5,)",
      R"(  "seed": 1,)",
      R"(  "world": {)",
      R"(    "step": 0.01,)",
      R"(    "obstacles": [)",
      R"(      {"shape": "box", "pose": {"x": 1, "z": 1}},)",
      R"(      {"shape": "cylinder", "radius": 0.2})",
      R"(    ])",
      R"(  },)",
      R"(  "robots": [)",
      R"(    {"name": "r1", "start": {"x": 0, "z": 0}},)",
      R"(    {"name": "r2", "start": {"x": 1, "z": 0}})",
      R"(  ],)",
      R"(  "operator": {)",
      R"(    "robot": "r1",)",
      R"(    "timeline": [)",
      R"(      {"at": 0, "axes": {"forward": 0.5}},)",
      R"(      {"at": 1, "buttons": {"line": true}})",
      R"(    ])",
      R"(  },)",
      R"(  "events": [)",
      R"(    {"at": 12, "do": "kill_robot", "robot": "r2"})",
      R"(  ],)",
      R"(  "expect": {)",
      R"(    "reach": [)",
      R"(      {"robot": "r1", "x": 1, "z": 2, "within": 0.1},)",
      R"(      {"robot": "r2", "x": 3, "z": 4, "within": 0.1})",
      R"(    ],)",
      R"(    "formations_seen": ["square", "line"],)",
      R"(    "max_collisions": 0)",
      R"(  })",
      "}",
  };
  EXPECT_EQ(lines(canonical(text)), expected);
}

TEST(CanonicalForm, ACaseFileExpandsItsCasesAndPutsOneStepALine) {
  const std::string text = R"({"cases": [{"name": "one", "steps": [{"at": 0, "send": {"x": 1},
      "expect": {"out": 2}}, {"at": 1, "expect": {}}]}], "diagram": {"wires": [{"to": "outputs.out",
      "from": "inputs.x"}], "format": "formica-diagram/1", "inputs": {"x": {"type": "number"}}},
      "doc": "d", "format": "formica-cases/1"})";
  const std::vector<std::string> expected = {
      "{",
      R"(  "format": "formica-cases/1",)",
      R"(  "doc": "d",)",
      R"(  "diagram": {)",
      R"(    "format": "formica-diagram/1",)",
      R"(    "inputs": {)",
      R"(      "x": {"type": "number"})",
      R"(    },)",
      R"(    "wires": [)",
      R"(      {"from": "inputs.x", "to": "outputs.out"})",
      R"(    ])",
      R"(  },)",
      R"(  "cases": [)",
      R"(    {)",
      R"(      "name": "one",)",
      R"(      "steps": [)",
      R"(        {"at": 0, "send": {"x": 1}, "expect": {"out": 2}},)",
      R"(        {"at": 1, "expect": {}})",
      R"(      ])",
      R"(    })",
      R"(  ])",
      "}",
  };
  EXPECT_EQ(lines(canonical(text)), expected);
}

TEST(CanonicalForm, EmptyContainersAreBareAndTheFileEndsWithOneNewline) {
  const std::string text =
      "\xEF\xBB\xBF{ \"format\" : \"formica-scenario/1\",\r\n \"world\": {\"obstacles\": [\r\n ]},"
      "\"robots\": [ ], \"expect\" : { } }\r\n\r\n\n";
  EXPECT_EQ(
      canonical(text),
      "{\n  \"format\": \"formica-scenario/1\",\n  \"world\": {\n    \"obstacles\": []\n  },\n"
      "  \"robots\": [],\n  \"expect\": {}\n}\n");
}

TEST(CanonicalForm, BrokenJsonIsRefusedWithItsLineAndColumn) {
  struct Broken {
    std::string text;
    std::string starts;
  };
  const std::vector<Broken> broken = {
      {"{\n  \"format\": \"formica-diagram/1\",\n  \"name\" \"x\"\n}\n", "3:10: expected ':'"},
      {"{\n  \"blocks\": [1, 2,]\n}", "2:18: trailing comma"},
      {"{\"doc\": \"unterminated\n}", "1:"},
      {"{\"a\": 1, \"a\": 2}", "1:"},
      {"", "1:1: file is empty"},
      {"  \n", "1:1: file holds only whitespace"},
  };
  for (const auto& b : broken) {
    std::string error;
    EXPECT_FALSE(canonical_text(b.text, error)) << b.text;
    EXPECT_TRUE(error.starts_with(b.starts)) << b.text << "\n" << error;
  }
  Diagnostics diags;
  EXPECT_FALSE(canonical_text("[1, }", "x.json", diags));
  ASSERT_FALSE(diags.items().empty());
  EXPECT_EQ(diags.items().front().code, "E001");
  EXPECT_EQ(diags.items().front().loc.file, "x.json");
  EXPECT_EQ(diags.items().front().loc.column, 5);
}

TEST(CanonicalForm, AFileWithoutAFormatThatHasAFormIsRefusedWithE003) {
  for (const std::string text :
       {R"({"name": "x"})", R"({"format": "formica-diagram/2"})", R"({"format": 1})", "[1]"}) {
    Diagnostics diags;
    EXPECT_FALSE(canonical_text(text, "f.json", diags)) << text;
    EXPECT_TRUE(diags.contains("E003")) << text << "\n" << format_diagnostics(diags);
  }
  // Given explicitly, a form applies whatever the file says.
  Diagnostics diags;
  auto out = canonical_text(R"({"blocks": [1], "name": "x"})", *canonical_form("formica-diagram/1"),
                            "f.json", diags);
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, "{\n  \"name\": \"x\",\n  \"blocks\": [\n    1\n  ]\n}\n");
}

TEST(CanonicalForm, RandomMutationsOfShippedFilesNeverThrowAndStayIdempotent) {
  std::mt19937 rng(11);
  const std::string chars = "{}[],:\"\\ 0.e-1atrufn\n";
  int accepted = 0;
  for (const auto& file : testing::shipped_json_files()) {
    const std::string text = read(file);
    for (int round = 0; round < 20; ++round) {
      std::string m = text;
      std::uniform_int_distribution<size_t> at(0, m.size() - 1);
      for (int k = 0; k < 3; ++k) {
        const size_t i = at(rng);
        if (rng() % 2) {
          m[i] = chars[rng() % chars.size()];
        } else {
          m.erase(i, 1);
        }
      }
      std::string error;
      std::optional<std::string> out;
      ASSERT_NO_THROW(out = canonical_text(m, error)) << file;
      if (!out) continue;
      ++accepted;
      EXPECT_EQ(canonical(*out), *out) << file;
      expect_same_values(m, *out, file.string());
    }
  }
  EXPECT_GT(accepted, 0);
}

// The editor's round trip: the browser decodes the file (JSON.parse) and writes it back
// (JSON.stringify), which spells "\u00e9" as "é" and 0.0 as 0; merged with the text as
// opened, nothing it did not change changes.
const char* const kOpened = R"({
  "format": "formica-diagram/1",
  "name": "caf\u00e9",
  "doc": "tab\tand \"quote\"",
  "params": {
    "k": {"type": "number", "default": 0.0, "unit": "m\u00b2"},
    "big": {"type": "number", "default": 1e3}
  },
  "blocks": [],
  "wires": [],
  "view": {}
}
)";
// JSON.stringify(JSON.parse(kOpened)), written out by hand.
const char* const kStringified =
    R"({"format":"formica-diagram/1","name":"café","doc":"tab\tand \"quote\"",)"
    R"("params":{"k":{"type":"number","default":0,"unit":"m²"},"big":{"type":"number",)"
    R"("default":1000}},"blocks":[],"wires":[],"view":{}})";

std::string merged(std::string_view text, std::string_view base) {
  Diagnostics diags;
  auto out = canonical_text(text, base, "test.diagram.json", diags);
  EXPECT_TRUE(out) << format_diagnostics(diags);
  return out.value_or("");
}

TEST(CanonicalMerge, ATextThroughJsonParseAndStringifyComesBackByteIdentical) {
  ASSERT_EQ(canonical(kOpened), kOpened);       // the file as opened is canonical
  EXPECT_NE(canonical(kStringified), kOpened);  // the round trip alone loses the spelling
  EXPECT_EQ(merged(kStringified, kOpened), kOpened);
}

TEST(CanonicalMerge, AChangedValueTakesTheNewTextAndTheRestKeepsTheBase) {
  std::string edited = kStringified;
  edited.replace(edited.find("café"), std::string("café").size(), "thé");
  edited.replace(edited.find("\"default\":0,"), 12, "\"default\":0.5,");
  const std::string out = merged(edited, kOpened);
  EXPECT_EQ(line_with(out, "\"name\""), "  \"name\": \"thé\",");
  EXPECT_NE(line_with(out, "\"k\"").find("\"default\": 0.5, \"unit\": \"m\\u00b2\""),
            std::string::npos)
      << out;
  EXPECT_NE(line_with(out, "\"big\"").find("1e3"), std::string::npos) << out;
  // The same value as another type is a change: "0.0" is not 0.0.
  std::string retyped = kStringified;
  retyped.replace(retyped.find("\"default\":0,"), 12, "\"default\":\"0.0\",");
  EXPECT_NE(line_with(merged(retyped, kOpened), "\"k\"").find("\"default\": \"0.0\""),
            std::string::npos);
}

TEST(CanonicalMerge, MovingABlockChangesExactlyItsViewLine) {
  const std::string file = read(testing::source_dir() / "diagrams/examples/counter.diagram.json");
  auto decoded = nlohmann::ordered_json::parse(file);
  ASSERT_TRUE(decoded["view"].contains("store"));
  decoded["view"]["store"] = {1360, 1040};
  const auto before = lines(file);
  const auto after = lines(merged(decoded.dump(), file));
  ASSERT_EQ(before.size(), after.size());
  std::vector<std::string> changed;
  for (size_t i = 0; i < before.size(); ++i) {
    if (before[i] != after[i]) changed.push_back(after[i]);
  }
  EXPECT_EQ(changed, std::vector<std::string>{"    \"store\": [1360, 1040],"});
}

TEST(CanonicalMerge, ABaseThatIsNotJsonIsIgnoredAndBrokenTextIsRefused) {
  EXPECT_EQ(merged(kStringified, "{not json"), canonical(kStringified));
  Diagnostics diags;
  EXPECT_FALSE(canonical_text("{\"format\": ", kOpened, "x.diagram.json", diags));
  EXPECT_TRUE(diags.contains("E001"));
}

}  // namespace
}  // namespace formica
