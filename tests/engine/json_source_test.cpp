#include "engine/json/json_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

namespace formica {

// Internal linkage, found by argument-dependent lookup: gtest prints "3:9", not raw bytes.
static void PrintTo(const JsonPos& p, std::ostream* os) {
  *os << p.line << ":" << p.column;
}

namespace {

using Json = nlohmann::ordered_json;

// Parses text that must fail, and returns its one diagnostic (or the first of several).
Diagnostic parse_error(std::string_view text, const JsonLimits& limits = {}) {
  Diagnostics diags;
  auto doc = parse_json(text, "t.json", diags, limits);
  EXPECT_FALSE(doc.has_value()) << text.substr(0, 80);
  EXPECT_FALSE(diags.items().empty()) << text.substr(0, 80);
  return diags.items().empty() ? Diagnostic{} : diags.items().front();
}

JsonDocument parse_ok(std::string_view text) {
  Diagnostics diags;
  auto doc = parse_json(text, "t.json", diags);
  EXPECT_TRUE(doc.has_value()) << format_diagnostics(diags);
  return doc ? std::move(*doc) : JsonDocument{};
}

#define EXPECT_AT(diag, code_, line_, column_)       \
  do {                                               \
    const Diagnostic& d_ = (diag);                   \
    EXPECT_EQ(d_.code, code_) << d_.message;         \
    EXPECT_EQ(d_.loc.line, line_) << d_.message;     \
    EXPECT_EQ(d_.loc.column, column_) << d_.message; \
  } while (0)

const char* const kDiagram = R"({
  "format": "formica-diagram/1",
  "name": "follower",
  "params": { "L": { "type": "number", "default": 1.0, "unit": "m" } },
  "blocks": [
    { "id": "tick", "type": "flow.clock", "params": { "period": 0.1 } },
    { "id": "me", "type": "sensor.gps" },
    {
      "id": "target",
      "type": "formation.follower_target",
      "params": { "L": "$L", "a/b~c": [1, 2, -3] }
    }
  ],
  "wires": [],
  "view": { "tick": [40, 60], "me": [200, 60] }
}
)";

TEST(JsonSourceTest, PositionsOfNestedValuesAndKeys) {
  const JsonDocument doc = parse_ok(kDiagram);
  EXPECT_EQ(doc.position(""), (JsonPos{1, 1}));
  EXPECT_EQ(doc.key_position(""), (JsonPos{1, 1}));
  EXPECT_EQ(doc.key_position("/format"), (JsonPos{2, 3}));
  EXPECT_EQ(doc.position("/format"), (JsonPos{2, 13}));
  EXPECT_EQ(doc.position("/params/L/default"), (JsonPos{4, 51}));
  EXPECT_EQ(doc.key_position("/params/L/default"), (JsonPos{4, 40}));
  EXPECT_EQ(doc.position("/blocks"), (JsonPos{5, 13}));
  EXPECT_EQ(doc.position("/blocks/0"), (JsonPos{6, 5}));
  EXPECT_EQ(doc.key_position("/blocks/0"), (JsonPos{6, 5}));  // an element has no key
  EXPECT_EQ(doc.position("/blocks/0/params/period"), (JsonPos{6, 65}));
  EXPECT_EQ(doc.position("/blocks/2"), (JsonPos{8, 5}));
  EXPECT_EQ(doc.key_position("/blocks/2/params/L"), (JsonPos{11, 19}));
  EXPECT_EQ(doc.position("/blocks/2/params/L"), (JsonPos{11, 24}));
  EXPECT_EQ(doc.key_position("/blocks/2/params/a~1b~0c"), (JsonPos{11, 30}));
  EXPECT_EQ(doc.position("/blocks/2/params/a~1b~0c/2"), (JsonPos{11, 46}));
  EXPECT_EQ(doc.position("/wires"), (JsonPos{14, 12}));
  EXPECT_EQ(doc.position("/view/me/1"), (JsonPos{15, 43}));

  const SourceLoc loc = doc.key_loc("/blocks/2/params/L");
  EXPECT_EQ(loc.file, "t.json");
  EXPECT_EQ(loc.line, 11);
  EXPECT_EQ(loc.column, 19);
  EXPECT_EQ(loc.pointer, "/blocks/2/params/L");
  EXPECT_EQ(doc.loc("/name").column, 11);
}

// A SourceRef is resolved later, from the position tree: it must give what loc() and
// key_loc() give for the same value, pointer included (escaped keys, array indexes).
TEST(JsonSourceTest, SourceRefGivesWhatLocGives) {
  const JsonDocument doc = parse_ok(kDiagram);
  const auto same = [](const SourceLoc& a, const SourceLoc& b) {
    EXPECT_EQ(a.file, b.file);
    EXPECT_EQ(a.line, b.line);
    EXPECT_EQ(a.column, b.column);
    EXPECT_EQ(a.pointer, b.pointer);
  };
  const SourceRef params = doc.ref("/blocks").element(2).member("params");
  same(params.loc(), doc.loc("/blocks/2/params"));
  same(params.member("L"), doc.loc("/blocks/2/params/L"));
  same(params.member("L").key(), doc.key_loc("/blocks/2/params/L"));
  same(params.member("a/b~c").element(2), doc.loc("/blocks/2/params/a~1b~0c/2"));
  same(doc.ref("/view/me/1"), doc.loc("/view/me/1"));
  same(doc.ref("/blocks/0").key(), doc.key_loc("/blocks/0"));  // an element has no key
  same(doc.ref(""), doc.loc(""));
  same(SourceRef().loc(), SourceLoc{});
  EXPECT_THROW(doc.ref("/blocks/7"), std::logic_error);
  EXPECT_THROW(params.member("nope"), std::logic_error);
}

TEST(JsonSourceTest, UnknownPointerGivesNearestAncestor) {
  const JsonDocument doc = parse_ok(kDiagram);
  EXPECT_EQ(doc.position("/blocks/1/params"), doc.position("/blocks/1"));
  EXPECT_EQ(doc.key_position("/blocks/1/id2"), doc.position("/blocks/1"));
  EXPECT_EQ(doc.position("/blocks/7/id"), doc.position("/blocks"));
  EXPECT_EQ(doc.position("/blocks/01"), doc.position("/blocks"));  // not a canonical index
  EXPECT_EQ(doc.position("/blocks/-"), doc.position("/blocks"));
  EXPECT_EQ(doc.position("/format/x"), doc.position("/format"));  // into a scalar
  EXPECT_EQ(doc.position("/nope~2"), doc.position(""));           // a malformed escape
  EXPECT_EQ(doc.position("no-slash"), doc.position(""));
  EXPECT_EQ(doc.loc("/blocks/1/params").pointer, "/blocks/1/params");  // the pointer asked
  EXPECT_EQ(JsonDocument{}.position("/x"), (JsonPos{}));
}

TEST(JsonSourceTest, EmptyKeyAndPointerEscape) {
  const JsonDocument doc = parse_ok(R"({"": 1, "~": {"/": 2}})");
  EXPECT_EQ(doc.position("/"), (JsonPos{1, 6}));
  EXPECT_EQ(doc.position("/" + json_pointer_escape("~") + "/" + json_pointer_escape("/")),
            (JsonPos{1, 20}));
  EXPECT_EQ(json_pointer_escape("a/b~c"), "a~1b~0c");
  EXPECT_EQ(json_pointer_escape("plain"), "plain");
}

TEST(JsonSourceTest, ColumnsCountCodePointsNotBytes) {
  // "é" is two bytes and "🤖" four, each one column; a tab is one column.
  const JsonDocument doc = parse_ok("{\"doc\": \"é🤖\", \"x\":\t1}");
  EXPECT_EQ(doc.key_position("/x"), (JsonPos{1, 15}));
  EXPECT_EQ(doc.position("/x"), (JsonPos{1, 20}));
  EXPECT_EQ(doc.root["doc"], "é🤖");
}

TEST(JsonSourceTest, CrLfLineEnds) {
  const JsonDocument doc = parse_ok("{\r\n  \"a\": 1,\r\n  \"b\": 2\r\n}\r\n");
  EXPECT_EQ(doc.position("/b"), (JsonPos{3, 8}));
}

TEST(JsonSourceTest, BomIsSkipped) {
  const JsonDocument doc = parse_ok("\xEF\xBB\xBF{\"a\": true}");
  EXPECT_EQ(doc.root, Json::parse(R"({"a": true})"));
  EXPECT_EQ(doc.position("/a"), (JsonPos{1, 7}));  // the BOM takes no column
  EXPECT_AT(parse_error("\xEF\xBB\xBF  "), "E002", 1, 1);
}

TEST(JsonSourceTest, MissingCommaSaysWhatWasExpected) {
  const Diagnostic d = parse_error("{\n  \"a\": 1\n  \"b\": 2\n}");
  EXPECT_AT(d, "E001", 3, 3);
  EXPECT_EQ(d.message, "expected ',' or '}' after object member, found '\"'");
  EXPECT_EQ(d.hint, "a ',' is probably missing between members");
  EXPECT_EQ(parse_error("[1 2]").message, "expected ',' or ']' after array element, found '2'");
  EXPECT_EQ(parse_error("{\"a\" 1}").message, "expected ':' after member name, found '1'");
}

TEST(JsonSourceTest, UnclosedAndMismatchedBrackets) {
  Diagnostic d = parse_error("{\n  \"a\": [1, 2}\n");
  EXPECT_AT(d, "E001", 2, 13);
  EXPECT_EQ(d.hint, "brackets do not match: the array opened at line 2, column 8 is not closed");
  EXPECT_EQ(d.loc.pointer, "/a");
  d = parse_error("{\"a\": 1");
  EXPECT_AT(d, "E001", 1, 8);
  EXPECT_EQ(d.message, "expected ',' or '}' after object member, found the end of the file");
  EXPECT_EQ(d.hint, "the object opened at line 1, column 1 is never closed");
}

TEST(JsonSourceTest, TrailingCommaPointsAtTheComma) {
  Diagnostic d = parse_error("{\n  \"a\": 1,\n}");
  EXPECT_AT(d, "E001", 2, 9);
  EXPECT_EQ(d.message, "trailing comma: JSON allows no ',' before '}'");
  d = parse_error("[1, 2, ]");
  EXPECT_AT(d, "E001", 1, 6);
  EXPECT_EQ(d.message, "trailing comma: JSON allows no ',' before ']'");
}

TEST(JsonSourceTest, DuplicateKeyReportsTheSecond) {
  Diagnostics diags;
  const auto doc = parse_json(
      "{\n  \"blocks\": [{\"id\": \"a\", \"type\": \"x\", \"id\": \"b\"}],\n  \"name\": 1,\n"
      "  \"name\": 2\n}",
      "t.json", diags);
  EXPECT_FALSE(doc);
  ASSERT_EQ(diags.items().size(), 2u);
  // Reported in file order although the inner object closes first.
  EXPECT_AT(diags.items()[0], "E001", 2, 39);
  EXPECT_EQ(diags.items()[0].message, "duplicate key \"id\"");
  EXPECT_EQ(diags.items()[0].hint,
            "the first \"id\" is at line 2, column 15; an object takes each key once");
  EXPECT_EQ(diags.items()[0].loc.pointer, "/blocks/0/id");
  EXPECT_AT(diags.items()[1], "E001", 4, 3);
  EXPECT_EQ(diags.items()[1].loc.pointer, "/name");
}

TEST(JsonSourceTest, DuplicateKeysInALargeObject) {
  std::string text = "{";
  for (int i = 0; i < 2000; ++i)
    text += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ",";
  text += "\"k1999\": 0, \"k7\": 0, \"k7\": 1}";
  Diagnostics diags;
  EXPECT_FALSE(parse_json(text, "t.json", diags));
  ASSERT_EQ(diags.items().size(), 3u);
  EXPECT_EQ(diags.items()[0].message, "duplicate key \"k1999\"");
  EXPECT_EQ(diags.items()[1].message, "duplicate key \"k7\"");
  EXPECT_EQ(diags.items()[2].message, "duplicate key \"k7\"");
  EXPECT_NE(diags.items()[2].hint.find("\"k7\" is at line 1, column "), std::string::npos);
}

TEST(JsonSourceTest, DuplicateKeysComeBeforeALaterSyntaxError) {
  Diagnostics diags;
  EXPECT_FALSE(parse_json("[{\"a\": 1, \"a\": 2}, ]", "t.json", diags));
  ASSERT_EQ(diags.items().size(), 2u);
  EXPECT_EQ(diags.items()[0].message, "duplicate key \"a\"");
  EXPECT_EQ(diags.items()[1].message, "trailing comma: JSON allows no ',' before ']'");
}

TEST(JsonSourceTest, UnterminatedString) {
  Diagnostic d = parse_error("{\"name\": \"follow");
  EXPECT_AT(d, "E001", 1, 10);  // where the string opened, not the end of the file
  EXPECT_EQ(d.message, "unterminated string: no closing '\"' before the end of the file");
  EXPECT_EQ(d.loc.pointer, "/name");
  EXPECT_AT(parse_error("[\"ab\\"), "E001", 1, 2);
  d = parse_error("{\"name\": \"follow,\n \"x\": 1}");
  EXPECT_AT(d, "E001", 1, 18);
  EXPECT_EQ(d.message, "line break in a string (a missing closing '\"'?)");
  d = parse_error("[\"a\tb\"]");
  EXPECT_EQ(d.message, "control character U+0009 in a string");
  EXPECT_EQ(d.hint, "write a tab as \\t");
}

TEST(JsonSourceTest, Escapes) {
  const JsonDocument doc = parse_ok(R"(["\"\\\/\b\f\n\r\t", "\u0041\u00e9\u20AC", "\u0000"])");
  EXPECT_EQ(doc.root[0], "\"\\/\b\f\n\r\t");
  EXPECT_EQ(doc.root[1], "Aé€");
  EXPECT_EQ(doc.root[2].get<std::string>(), std::string(1, '\0'));
}

TEST(JsonSourceTest, BadEscape) {
  Diagnostic d = parse_error(R"({"path": "C:\diagrams"})");  // Windows paths
  EXPECT_AT(d, "E001", 1, 13);
  EXPECT_EQ(d.message, "invalid escape '\\d' in a string");
  EXPECT_EQ(d.loc.pointer, "/path");
  EXPECT_EQ(parse_error("[\"\\\t\"]").message,
            "invalid escape: '\\' followed by a control character (U+0009)");
  EXPECT_AT(parse_error(R"(["\x41"])"), "E001", 1, 3);
  EXPECT_EQ(parse_error(R"(["\u12G4"])").message, "invalid \\u escape: expected four hex digits");
  EXPECT_EQ(parse_error(R"(["\u12"])").message, "invalid \\u escape: expected four hex digits");
}

TEST(JsonSourceTest, SurrogatePairs) {
  const JsonDocument doc = parse_ok(R"(["\uD83E\uDD16", "\ud834\udd1e"])");
  EXPECT_EQ(doc.root[0], "🤖");
  EXPECT_EQ(doc.root[1], "𝄞");
  EXPECT_EQ(doc.root, Json::parse(R"(["\uD83E\uDD16", "\ud834\udd1e"])"));
  Diagnostic d = parse_error(R"(["ab\uD83E"])");
  EXPECT_AT(d, "E001", 1, 5);
  EXPECT_EQ(d.message, "invalid \\u escape: lone high surrogate \\uD83E");
  EXPECT_EQ(parse_error(R"(["\uD83E\u0041"])").message,
            "invalid \\u escape: lone high surrogate \\uD83E");
  EXPECT_EQ(parse_error(R"(["\uDD16"])").message, "invalid \\u escape: lone low surrogate \\uDD16");
}

TEST(JsonSourceTest, InvalidUtf8IsNotText) {
  Diagnostic d = parse_error("{\n  \"doc\": \"caf\xE9\"\n}");  // Latin-1 é
  EXPECT_AT(d, "E004", 2, 14);
  EXPECT_EQ(d.message, "invalid UTF-8 at byte offset 15 (line 2, column 14)");
  EXPECT_AT(parse_error("[\"\xC0\xAF\"]"), "E004", 1, 3);          // overlong '/'
  EXPECT_AT(parse_error("[\"\xED\xA0\x80\"]"), "E004", 1, 3);      // a surrogate
  EXPECT_AT(parse_error("[\"\xF4\x90\x80\x80\"]"), "E004", 1, 3);  // above U+10FFFF
  EXPECT_AT(parse_error("[\"\xE2\x82\"]"), "E004", 1, 3);          // truncated
  EXPECT_AT(parse_error("[\"é\xFF\"]"), "E004", 1, 4);             // after a good é
  EXPECT_AT(parse_error("[1, 2]\xE2"), "E004", 1, 7);              // cut at the end
}

TEST(JsonSourceTest, NulByteIsNotText) {
  Diagnostic d = parse_error(std::string_view("{\"a\":\n 1234567890\0}", 19));
  EXPECT_AT(d, "E004", 2, 12);
  EXPECT_EQ(d.message, "NUL byte at byte offset 17 (line 2, column 12)");
  d = parse_error(std::string_view("{\0\"\0a\0\"\0", 8));  // UTF-16
  EXPECT_EQ(d.hint, "the file looks like UTF-16 text; save it as UTF-8");
}

TEST(JsonSourceTest, EmptyFile) {
  Diagnostic d = parse_error("");
  EXPECT_AT(d, "E002", 1, 1);
  EXPECT_EQ(d.message, "file is empty");
  EXPECT_EQ(parse_error(" \n\t\r\n ").message, "file holds only whitespace");
}

TEST(JsonSourceTest, TooLarge) {
  JsonLimits limits;
  limits.max_bytes = 10;
  Diagnostic d = parse_error("[1, 2, 3, 4]", limits);
  EXPECT_AT(d, "E006", 0, 0);
  EXPECT_EQ(d.message, "file is 12 bytes; the limit is 10 bytes");
}

TEST(JsonSourceTest, DeepNestingStopsAtTheLimit) {
  // A million brackets: the parser keeps no C++ stack per level, and stops at level 257.
  Diagnostic d = parse_error(std::string(1'000'000, '['));
  EXPECT_AT(d, "E005", 1, 257);
  EXPECT_EQ(d.message, "nesting deeper than 256 levels of arrays and objects");
  std::string objects;
  for (int i = 0; i < 100'000; ++i) objects += "{\"a\":";
  d = parse_error(objects);
  EXPECT_AT(d, "E005", 1, 256 * 5 + 1);
  EXPECT_EQ(d.loc.pointer.size(), 256u * 2);  // "/a" per level

  const std::string ok = std::string(256, '[') + std::string(256, ']');
  EXPECT_TRUE(parse_ok(ok).root.is_array());
  JsonLimits limits;
  limits.max_depth = 3;
  EXPECT_AT(parse_error("[[[[]]]]", limits), "E005", 1, 4);
}

TEST(JsonSourceTest, Numbers) {
  const JsonDocument doc = parse_ok(
      "[0, -0, 9223372036854775807, -9223372036854775808, 9223372036854775808, 1.5, -2.5e-3, "
      "1E2, 1e308, 1e-400, 12345678901234567890123]");
  const Json& r = doc.root;
  EXPECT_TRUE(r[0].is_number_integer() && !r[0].is_number_unsigned());
  EXPECT_EQ(r[0].get<int64_t>(), 0);
  EXPECT_TRUE(r[1].is_number_integer());  // -0 is the integer 0, as nlohmann reads it
  EXPECT_EQ(r[1].get<int64_t>(), 0);
  EXPECT_EQ(r[2].get<int64_t>(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(r[3].get<int64_t>(), std::numeric_limits<int64_t>::min());
  EXPECT_TRUE(r[4].is_number_float());  // past int64: a double
  EXPECT_EQ(r[4].get<double>(), 9223372036854775808.0);
  EXPECT_EQ(r[5].get<double>(), 1.5);
  EXPECT_EQ(r[6].get<double>(), -2.5e-3);
  EXPECT_TRUE(r[7].is_number_float());
  EXPECT_EQ(r[7].get<double>(), 100.0);
  EXPECT_EQ(r[8].get<double>(), 1e308);
  EXPECT_EQ(r[9].get<double>(), 0.0);  // underflow rounds to zero, as strtod does
  EXPECT_EQ(r[10].get<double>(), 12345678901234567890123.0);
  EXPECT_EQ(doc.position("/10"), (JsonPos{1, 107}));
}

TEST(JsonSourceTest, NumberOutOfRange) {
  Diagnostic d = parse_error("{\"x\": [1, 1e400]}");
  EXPECT_AT(d, "E001", 1, 11);
  EXPECT_EQ(d.message, "number out of range: 1e400");
  EXPECT_EQ(d.loc.pointer, "/x/1");
  EXPECT_EQ(parse_error("-1.5e309").message, "number out of range: -1.5e309");
  EXPECT_EQ(parse_error("[" + std::string(400, '9') + ".0]").code, "E001");
  EXPECT_TRUE(parse_ok("[0.0000000000000000000001e-300, 0.01e310]").root.is_array());
}

TEST(JsonSourceTest, MalformedNumbersAndLiterals) {
  struct Case {
    const char* text;
    int column;
    const char* message;
    const char* hint;
  };
  const Case cases[] = {
      {"[01]", 2, "leading zeros are not allowed in numbers",
       "write 7, not 07 (JSON numbers are decimal)"},
      {"[-01]", 2, "leading zeros are not allowed in numbers", nullptr},
      {"[1.]", 4, "expected a digit after the decimal point, found ']'", nullptr},
      {"[1e+]", 5, "expected a digit in the exponent, found ']'", nullptr},
      {"[-]", 3, "expected a digit after '-', found ']'", nullptr},
      {"[-Infinity]", 3, "expected a digit after '-', found 'Infinity'",
       "JSON has no NaN or Infinity"},
      {"[NaN]", 2, "expected a value, found 'NaN'", "JSON has no NaN or Infinity"},
      {"[+1]", 2, "expected a value, found '+'", "JSON numbers have no leading '+'"},
      {"[.5]", 2, "expected a value, found '.'", "write 0.5, not .5"},
      {"[tru]", 2, "expected a value, found 'tru'", nullptr},
      {"[nulls]", 2, "expected a value, found 'nulls'", nullptr},
      {"[True]", 2, "expected a value, found 'True'",
       "JSON writes true, false and null in lower case"},
      {"{\"type\": flow.clock}", 10, "expected a value, found 'flow.clock'",
       "text needs double quotes: \"flow.clock\""},
      {"{'a': 1}", 2, "expected a member name in double quotes or '}', found '''",
       "JSON strings use double quotes"},
      {"{id: 1}", 2, "expected a member name in double quotes or '}', found 'id'",
       "member names need double quotes: \"id\""},
      {"{\"a\": 1, b: 2}", 10, "expected a member name in double quotes, found 'b'", nullptr},
      {"{\"a\": }", 7, "expected a value, found '}'", "a value is missing here"},
      {"[1] [2]", 5, "expected the end of the file after the JSON value, found '['", nullptr},
      {"[1, 2", 6, "expected ',' or ']' after array element, found the end of the file", nullptr},
      {"{\"a\":", 6, "expected a value, found the end of the file", nullptr},
      {"[1]\n// done", 1, "expected the end of the file after the JSON value, found '/'",
       "JSON has no comments"},
      {"{\"a\": 1 // one\n}", 9, "expected ',' or '}' after object member, found '/'",
       "JSON has no comments"},
      {"[1 /* one */]", 4, "expected ',' or ']' after array element, found '/'",
       "JSON has no comments"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Diagnostic d = parse_error(c.text);
    EXPECT_EQ(d.code, "E001");
    EXPECT_EQ(d.loc.column, c.column);
    EXPECT_EQ(d.message, c.message);
    if (c.hint) {
      EXPECT_EQ(d.hint, c.hint);
    }
  }
}

TEST(JsonSourceTest, ScalarsAtTheRoot) {
  EXPECT_EQ(parse_ok(" 42 ").root, 42);
  EXPECT_EQ(parse_ok("\"x\"").root, "x");
  EXPECT_EQ(parse_ok("null").root, nullptr);
  EXPECT_EQ(parse_ok("\n\n  false").position(""), (JsonPos{3, 3}));
}

TEST(JsonSourceTest, RoundTripOfADiagramMatchesNlohmann) {
  const JsonDocument doc = parse_ok(kDiagram);
  const Json expected = Json::parse(kDiagram);
  EXPECT_EQ(doc.root, expected);
  EXPECT_EQ(doc.root.dump(2), expected.dump(2));  // same key order, same number types
  const JsonDocument again = parse_ok(doc.root.dump(2));
  EXPECT_EQ(again.root.dump(), expected.dump());
  EXPECT_EQ(doc.root.begin().key(), "format");
}

// A document read without a tree has the same values, read through its nodes.
TEST(JsonSourceTest, NodesWithoutATreeReadTheSameValues) {
  Diagnostics diags;
  const auto doc = parse_json(kDiagram, "t.json", diags, {}, JsonTree::Skip);
  ASSERT_TRUE(doc) << format_diagnostics(diags);
  EXPECT_TRUE(doc->root.is_null());
  const Json expected = Json::parse(kDiagram);
  EXPECT_EQ(doc->node().to_json().dump(), expected.dump());
  const JsonNode root = doc->node();
  ASSERT_TRUE(root.is_object());
  EXPECT_EQ(root.size(), expected.size());
  EXPECT_EQ(root[0].key(), "format");
  EXPECT_EQ(root.find("format")->string(), expected["format"].get<std::string>());
  EXPECT_FALSE(root.find("paramz"));
  const JsonNode blocks = doc->node("/blocks");
  ASSERT_TRUE(blocks.is_array());
  EXPECT_EQ(blocks.size(), expected["blocks"].size());
  EXPECT_EQ(blocks[1].find("id")->string(), expected["blocks"][1]["id"].get<std::string>());
  EXPECT_EQ(SourceLoc(blocks[1].ref()).pointer, "/blocks/1");
  EXPECT_EQ(SourceLoc(blocks[1].ref()).line, doc->position("/blocks/1").line);
  EXPECT_THROW(doc->node("/nothing"), std::logic_error);
}

// Both readers must accept and reject the same texts, and agree on the values, apart from
// duplicate keys (nlohmann keeps the last). Mutations of a diagram with a fixed seed cover
// the error paths without a fuzzer.
TEST(JsonSourceTest, AgreesWithNlohmannOnMutatedDiagrams) {
  const std::string base = kDiagram;
  const std::string alphabet = "{}[]:,\"\\/ \n0123456789-+.eEtfnu\x01\xC3\xA9\xFF";
  uint64_t seed = 12345;
  const auto next = [&](uint64_t n) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return (seed >> 33) % n;
  };
  int accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string text = base;
    for (uint64_t m = 0, k = 1 + next(3); m < k; ++m) {
      const size_t at = next(text.size());
      const char c = alphabet[next(alphabet.size())];
      switch (next(3)) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(text.begin() + static_cast<ptrdiff_t>(at), c);
          break;
        default:
          text.erase(at, 1);
          break;
      }
    }
    Diagnostics diags;
    const auto doc = parse_json(text, "t.json", diags);
    Json expected;
    bool ok = true;
    try {
      expected = Json::parse(text);
    } catch (const Json::parse_error&) {
      ok = false;
    }
    SCOPED_TRACE(text);
    if (doc) {
      ++accepted;
      ASSERT_TRUE(ok) << "nlohmann rejects what parse_json accepts";
      ASSERT_EQ(doc->root.dump(), expected.dump());
      ASSERT_EQ(doc->node().to_json().dump(), expected.dump());
    } else {
      ASSERT_FALSE(diags.items().empty());
      const bool duplicate = diags.items()[0].message.rfind("duplicate key", 0) == 0;
      ASSERT_TRUE(!ok || duplicate) << format_diagnostics(diags);
      for (const Diagnostic& d : diags.items()) {
        ASSERT_GE(d.loc.line, 1);
        ASSERT_GE(d.loc.column, 1);
      }
    }
  }
  EXPECT_GT(accepted, 100);  // the mutations do not only produce garbage
}

// Many blocks on one line: positions must be counted on from the last one, not from the
// start of the line each time (which would be quadratic).
TEST(JsonSourceTest, LongSingleLineIsLinear) {
  Json blocks = Json::array();
  for (int i = 0; i < 10'000; ++i) {
    blocks.push_back({{"id", "b" + std::to_string(i)},
                      {"type", "math.add"},
                      {"doc", "ünïcödé"},
                      {"params", {{"k", i * 0.5}, {"on", i % 2 == 0}}}});
  }
  const std::string text = Json{{"blocks", blocks}}.dump();
  ASSERT_GT(text.size(), 750'000u);
  const JsonDocument doc = parse_ok(text);
  EXPECT_EQ(doc.root["blocks"], blocks);
  const std::string last = R"({"id":"b9999")";
  const size_t off = text.rfind(last);
  // Every block before the last has four two-byte characters.
  EXPECT_EQ(doc.position("/blocks/9999"), (JsonPos{1, static_cast<int>(off - 9999 * 4 + 1)}));
  EXPECT_EQ(doc.key_position("/blocks/9999/params/on").line, 1);
}

TEST(JsonSourceTest, ReadsAFile) {
  const auto path = std::filesystem::temp_directory_path() / "formica_json_source_test.json";
  {
    std::ofstream out(path, std::ios::binary);
    out << kDiagram;
  }
  Diagnostics diags;
  const auto doc = read_json_file(path.string(), diags);
  ASSERT_TRUE(doc) << format_diagnostics(diags);
  EXPECT_EQ(doc->file, path.string());
  EXPECT_EQ(doc->loc("/name").file, path.string());
  EXPECT_EQ(doc->position("/name"), (JsonPos{3, 11}));

  JsonLimits limits;
  limits.max_bytes = 100;
  EXPECT_FALSE(read_json_file(path.string(), diags, limits));
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].code, "E006");
  EXPECT_EQ(diags.items()[0].loc.file, path.string());
  std::filesystem::remove(path);
}

TEST(JsonSourceTest, MissingFileCannotBeRead) {
  Diagnostics diags;
  EXPECT_FALSE(read_json_file("/nonexistent/formica/x.diagram.json", diags));
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].code, "E007");
  EXPECT_EQ(diags.items()[0].loc.file, "/nonexistent/formica/x.diagram.json");
  EXPECT_EQ(diags.items()[0].message,
            "cannot read '/nonexistent/formica/x.diagram.json': no such file");
}

TEST(JsonSourceTest, DirectoryCannotBeRead) {
  Diagnostics diags;
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_FALSE(read_json_file(dir, diags));
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].code, "E007");
  EXPECT_EQ(diags.items()[0].message, "cannot read '" + dir + "': it is a directory");
}

// Not a test of correctness: run with --gtest_also_run_disabled_tests to time parsing a
// diagram of about 200 KB.
TEST(JsonSourceTest, DISABLED_Timing) {
  Json blocks = Json::array();
  Json wires = Json::array();
  Json view = Json::object();
  for (int i = 0; i < 1000; ++i) {
    const std::string id = "block_" + std::to_string(i);
    blocks.push_back({{"id", id},
                      {"type", "formation.follower_target"},
                      {"params", {{"L", 1.0 + i}, {"theta", "$theta"}}}});
    wires.push_back(
        {{"from", id + ".target"}, {"to", "block_" + std::to_string(i + 1) + ".master"}});
    view[id] = {40 * i, 60};
  }
  const std::string text = Json{
      {"format", "formica-diagram/1"},
      {"blocks", blocks},
      {"wires", wires},
      {"view", view}}.dump(2);
  constexpr int kRuns = 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) {
    Diagnostics diags;
    ASSERT_TRUE(parse_json(text, "t.json", diags));
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) ASSERT_FALSE(Json::parse(text).is_null());
  const auto t2 = std::chrono::steady_clock::now();
  const auto us = [](auto d) {
    return std::chrono::duration<double, std::micro>(d).count() / kRuns;
  };
  std::printf("%zu bytes: parse_json %.0f us, nlohmann::ordered_json::parse %.0f us\n", text.size(),
              us(t1 - t0), us(t2 - t1));
}

}  // namespace
}  // namespace formica
