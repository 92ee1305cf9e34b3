// What Formica says about a file whose "format" it does not read (docs/format-versions.md):
// a newer version of the format, a file of another kind, or a tag it never wrote.
#include "engine/core/format_version.h"

#include <gtest/gtest.h>

#include "engine/load/loader.h"

namespace formica {
namespace {

TEST(FormatVersion, ANewerVersionSaysSoAndHowToGoOn) {
  FormatProblem p = format_problem("formica-diagram/2", "formica-diagram/1");
  EXPECT_EQ(p.message,
            "the file is formica-diagram/2, a newer format than this Formica reads "
            "(formica-diagram/1)");
  EXPECT_NE(p.hint.find("upgrade Formica"), std::string::npos) << p.hint;
  EXPECT_NE(format_problem("formica-scenario/12", "formica-scenario/1").message.find("newer"),
            std::string::npos);
}

TEST(FormatVersion, AFileOfAnotherKindIsNamed) {
  FormatProblem p = format_problem("formica-scenario/1", "formica-diagram/1");
  EXPECT_EQ(p.message, "this is a scenario file (formica-scenario/1), not a diagram");
}

TEST(FormatVersion, AnythingElseIsUnsupported) {
  for (const char* tag : {"formica-diagram/0", "formica-diagram/x", "vpl", "formica-diagram/",
                          "formica-diagram/1.5", ""}) {
    EXPECT_EQ(format_problem(tag, "formica-diagram/1").message,
              "unsupported format \"" + std::string(tag) + "\"")
        << tag;
  }
}

TEST(FormatVersion, TheLoaderReportsItAsE003AtTheFormat) {
  Diagnostics diags;
  load_diagram_text(R"({"format": "formica-diagram/3", "blocks": []})", "new.diagram.json", diags);
  ASSERT_EQ(diags.items().size(), 1u) << format_diagnostics(diags);
  EXPECT_EQ(diags.items()[0].code, "E003");
  EXPECT_EQ(diags.items()[0].loc.pointer, "/format");
  EXPECT_NE(diags.items()[0].message.find("newer"), std::string::npos);
}

}  // namespace
}  // namespace formica
