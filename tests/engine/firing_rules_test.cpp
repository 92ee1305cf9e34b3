// The firing rules of docs/semantics.md, table-driven: each tests/data/rules/*.cases.json
// file is a diagram with steps (inputs per wave in, expected outputs per wave out).
#include <gtest/gtest.h>

#include "blocks/library.h"
#include "engine/run/cases.h"
#include "support/paths.h"

namespace formica {
namespace {

class FiringRules : public ::testing::TestWithParam<std::string> {};

TEST_P(FiringRules, CasesPass) {
  auto path = formica::testing::data_dir() / "rules" / GetParam();
  Diagnostics diags;
  auto results = run_case_file(path.string(), standard_library(), diags);
  ASSERT_FALSE(diags.has_errors()) << format_diagnostics(diags);
  ASSERT_FALSE(results.empty()) << "no cases in " << path;
  for (const auto& r : results) {
    std::string failures;
    for (const auto& f : r.failures) failures += "\n  " + f;
    EXPECT_TRUE(r.passed) << r.name << failures;
  }
}

std::vector<std::string> case_files() {
  std::vector<std::string> names;
  for (const auto& p :
       formica::testing::files_in(formica::testing::data_dir() / "rules", ".cases.json")) {
    names.push_back(p.filename().string());
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(Table, FiringRules, ::testing::ValuesIn(case_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(0, info.param.find('.'));
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

// The case runner itself must notice a wrong expectation, or the table proves nothing.
TEST(FiringRulesRunner, ReportsAMismatch) {
  auto path = formica::testing::data_dir() / "rules-selftest" / "wrong.cases.json";
  Diagnostics diags;
  auto results = run_case_file(path.string(), standard_library(), diags);
  ASSERT_FALSE(diags.has_errors()) << format_diagnostics(diags);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_FALSE(results[0].passed);
  ASSERT_FALSE(results[0].failures.empty());
  EXPECT_NE(results[0].failures[0].find("expected [3]"), std::string::npos)
      << results[0].failures[0];
  EXPECT_FALSE(results[1].passed) << "an unexpected output must fail the step";
}

}  // namespace
}  // namespace formica
