// Parameters and records in the expressions of whole diagrams: which parameters count as
// used (W036), checks of blocks that never fire, and record types carried from block to
// block.
#include <gtest/gtest.h>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"
#include "support/paths.h"

namespace formica {
namespace {

Diagnostics compile_text(const std::string& text) {
  Diagnostics diags;
  auto spec = load_diagram_text(text, "test.diagram.json", diags);
  EXPECT_TRUE(spec.has_value());
  if (spec) compile(*spec, standard_library(), diags);
  return diags;
}

std::vector<std::string> codes(const Diagnostics& diags) {
  std::vector<std::string> out;
  for (const auto& d : diags.items()) out.push_back(d.code);
  return out;
}

// One parameter read by an If, one by an unwired Calculate, one by nothing at all.
const char* const kThreeParams = R"({
  "format": "formica-diagram/1",
  "name": "three_params",
  "params": {
    "limit": { "type": "number", "default": 2.0 },
    "gain": { "type": "number", "default": 3.0 },
    "leftover": { "type": "number", "default": 1.0 }
  },
  "outputs": { "big": { "type": "number" } },
  "blocks": [
    { "id": "tick", "type": "flow.clock" },
    { "id": "test", "type": "flow.if", "params": { "condition": ["value > param.limit"] } },
    { "id": "never", "type": "flow.calculate", "params": { "expression": "value * param.gain" } }
  ],
  "wires": [
    { "from": "tick.tick", "to": "test.in" },
    { "from": "test.case1", "to": "outputs.big" }
  ]
})";

TEST(ExprInDiagrams, AParameterReadOnlyByExpressionsIsUsed) {
  Diagnostics diags = compile_text(kThreeParams);
  EXPECT_FALSE(diags.has_errors()) << format_diagnostics(diags);
  // `never` is unwired (W026), but it reads gain; only leftover is unused.
  EXPECT_EQ(codes(diags), (std::vector<std::string>{"W036", "W026"})) << format_diagnostics(diags);
  for (const auto& d : diags.items()) {
    if (d.code == "W036") {
      EXPECT_NE(d.message.find("'leftover'"), std::string::npos) << d.message;
      EXPECT_NE(d.hint.find("param.leftover"), std::string::npos) << d.hint;
    }
  }
}

TEST(ExprInDiagrams, ABlockThatNeverFiresStillChecksItsParameterNames) {
  std::string text = kThreeParams;
  text.replace(text.find("param.gain"), 10, "param.gian");
  Diagnostics diags = compile_text(text);
  ASSERT_TRUE(diags.contains("E051")) << format_diagnostics(diags);
  for (const auto& d : diags.items()) {
    if (d.code == "E051") {
      EXPECT_EQ(d.block, "never");
      EXPECT_EQ(d.hint, "did you mean 'gain'?");
    }
  }
}

// The column inside the expression's text, for an editor that marks it there: an unknown
// name in a Calculate, a syntax error in an If's condition, a name after an escaped quote.
TEST(ExprInDiagrams, AnExpressionsDiagnosticsKnowTheirColumnInsideTheExpression) {
  struct Case {
    const char* from;
    const char* to;
    const char* code;
    const char* at;  // where in `to` the diagnostic points (a name after "param.")
  };
  for (const Case& c :
       {Case{"value * param.gain", "value * param.gian", "E051", "gian"},
        Case{"value > param.limit", "value > > param.limit", "E050", "> param"},
        Case{"value * param.gain", "value * \\\"x\\\" + param.gian", "E051", "gian"}}) {
    std::string text = kThreeParams;
    text.replace(text.find(c.from), std::string(c.from).size(), c.to);
    Diagnostics diags = compile_text(text);
    ASSERT_TRUE(diags.contains(c.code)) << c.to << "\n" << format_diagnostics(diags);
    std::string expression = c.to;  // as it decodes: an escaped quote loses its backslash
    for (size_t at; (at = expression.find("\\\"")) != std::string::npos;) {
      expression.erase(at, 1);
    }
    for (const auto& d : diags.items()) {
      if (d.code != c.code) continue;
      EXPECT_EQ(d.expr_column, int(expression.rfind(c.at)) + 1) << c.to << ": " << d.message;
    }
  }
  Diagnostics plain = compile_text(kThreeParams);
  for (const auto& d : plain.items()) EXPECT_EQ(d.expr_column, 0) << d.code;
}

TEST(ExprInDiagrams, ASubDiagramUsedTwiceFoldsEachUsesValues) {
  Diagnostics diags;
  auto schedule =
      compile_file((formica::testing::data_dir() / "sub" / "two_scales.diagram.json").string(),
                   standard_library(), diags);
  ASSERT_TRUE(schedule) << format_diagnostics(diags);
  EXPECT_TRUE(diags.items().empty()) << format_diagnostics(diags);
  // The values per use are checked by tests/data/rules/expressions.cases.json; here, that
  // no expression is left reading a parameter at run time: each use is its own block.
  EXPECT_GE(schedule->find_block("double/both"), 0);
  EXPECT_GE(schedule->find_block("negative_half/both"), 0);
}

TEST(ExprInDiagrams, ARecordCarriesItsFieldTypesToTheNextBlock) {
  const char* text = R"({
    "format": "formica-diagram/1",
    "name": "polar",
    "outputs": { "flag": { "type": "bool" } },
    "blocks": [
      { "id": "tick", "type": "flow.clock" },
      { "id": "polar", "type": "flow.calculate", "params": { "expression": "{d: hypot(value, 1.0), n: 3}" } },
      { "id": "pair", "type": "flow.join", "params": { "inputs": ["r", "t"] } },
      { "id": "use", "type": "flow.calculate", "params": { "expression": "r.d > t && r.n == 3" } }
    ],
    "wires": [
      { "from": "tick.tick", "to": "polar.in" },
      { "from": "polar.out", "to": "pair.r" },
      { "from": "tick.tick", "to": "pair.t" },
      { "from": "pair.out", "to": "use.in" },
      { "from": "use.out", "to": "outputs.flag" }
    ]
  })";
  Diagnostics ok = compile_text(text);
  EXPECT_TRUE(ok.items().empty()) << format_diagnostics(ok);

  std::string wrong = text;
  wrong.replace(wrong.find("r.n == 3"), 8, "r.n == \\\"3\\\"");  // a string in the JSON
  Diagnostics mismatch = compile_text(wrong);
  EXPECT_EQ(codes(mismatch), std::vector<std::string>{"E052"}) << format_diagnostics(mismatch);

  wrong = text;
  wrong.replace(wrong.find("r.d > t"), 7, "r.e > t");
  Diagnostics missing = compile_text(wrong);
  ASSERT_EQ(codes(missing), std::vector<std::string>{"E055"}) << format_diagnostics(missing);
  EXPECT_NE(missing.items()[0].message.find("(its fields: d, n)"), std::string::npos)
      << missing.items()[0].message;

  // Into an output of another type: the wire's own check (E040) sees the record's type.
  wrong = text;
  wrong.replace(wrong.find("\"bool\""), 6, "\"{d: number}\"");
  wrong.replace(wrong.find("\"use.out\""), 9, "\"polar.out\"");
  wrong.replace(wrong.find("{ \"from\": \"pair.out\", \"to\": \"use.in\" },"), 40, "");
  Diagnostics type = compile_text(wrong);
  EXPECT_TRUE(type.contains("E040")) << format_diagnostics(type);
}

}  // namespace
}  // namespace formica
