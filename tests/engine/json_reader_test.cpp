// The JSON member reader both loaders share: the kind a member must have, unknown keys, and
// the two wordings of a member of the wrong kind.
#include "engine/json/json_reader.h"

#include <gtest/gtest.h>

namespace formica {
namespace {

std::vector<std::string> texts(const Diagnostics& diags) {
  std::vector<std::string> out;
  for (const auto& d : diags.items()) {
    out.push_back(d.code + " " + d.loc.pointer + ": " + d.message + (d.hint.empty() ? "" : " | ") +
                  d.hint);
  }
  return out;
}

TEST(JsonReader, ReadsMembersOfTheirKindAndReportsTheOthers) {
  Diagnostics diags;
  auto doc = parse_json(R"({"name": "n", "size": 2, "on": true, "bad": [1], "nmae": 1})", "t.json",
                        diags, {}, JsonTree::Skip);
  ASSERT_TRUE(doc);
  JsonReader r(*doc, diags);
  const JsonNode root = doc->node();
  const auto [name, size, on, bad] =
      r.check_keys(root, "", {"name", "size", "on", "bad"}, "a thing");
  EXPECT_EQ(r.string(name, "", "name"), "n");
  EXPECT_EQ(r.number(size, "", "size"), 2.0);
  EXPECT_EQ(r.boolean(on, "", "on"), true);
  EXPECT_EQ(r.string(
                bad, [] { return std::string(); }, "bad", "fallback"),
            "fallback");
  EXPECT_EQ(r.number(root, "", "missing"), std::nullopt);
  EXPECT_FALSE(r.expect(root, JsonKind::List, "", "a thing"));
  EXPECT_EQ(texts(diags), (std::vector<std::string>{
                              "E009 /nmae: unknown key 'nmae' in a thing | did you mean 'name'?",
                              "E008 /bad: 'bad' must be a string, not a list",
                              "E008 : a thing must be a list, not an object",
                          }));
}

TEST(JsonReader, ShortWordingLeavesOutWhatTheValueIs) {
  Diagnostics diags;
  auto doc = parse_json(R"({"on": 1, "size": "2"})", "t.json", diags, {}, JsonTree::Skip);
  ASSERT_TRUE(doc);
  JsonReader r(*doc, diags, JsonReader::Wording::Short);
  EXPECT_EQ(r.boolean(doc->node(), "", "on"), std::nullopt);
  EXPECT_EQ(r.number(doc->node(), "", "size"), std::nullopt);
  EXPECT_EQ(texts(diags), (std::vector<std::string>{
                              "E008 /on: 'on' must be true or false",
                              "E008 /size: 'size' must be a number",
                          }));
}

}  // namespace
}  // namespace formica
