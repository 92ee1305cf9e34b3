// Suggestions for misspelt names: typos, swapped letters and case, but not unrelated words.
#include <gtest/gtest.h>

#include "engine/core/diagnostics.h"

namespace formica {
namespace {

TEST(DidYouMean, SwappedLettersAreOneEdit) {
  EXPECT_EQ(closest_name("cuont", {"count", "total"}), "count");
  EXPECT_EQ(closest_name("mastr", {"master", "self"}), "master");
  EXPECT_EQ(closest_name("Period", {"period", "phase"}), "period");
}

TEST(DidYouMean, UnrelatedNamesGetTheListInstead) {
  EXPECT_EQ(closest_name("banana", {"count", "total"}), "");
  EXPECT_EQ(did_you_mean("banana", {"count", "total"}, "a variable"),
            "expected a variable: count, total");
  EXPECT_EQ(did_you_mean("cuont", {"count", "total"}), "did you mean 'count'?");
}

}  // namespace
}  // namespace formica
