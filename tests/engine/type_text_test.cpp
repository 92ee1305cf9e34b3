// Types as text: Type::parse reads what str() and short_str() write, so that a type a
// diagram view or the catalog names can be read back (the studio's /api/assignable).
#include <gtest/gtest.h>

#include "engine/core/types.h"

namespace formica {
namespace {

TEST(TypeText, ParseReadsWhatStrAndShortStrWrite) {
  const std::vector<Type> types = {
      Type::number(),
      Type::pose(),
      Type::list(Type::vec2()),
      Type::record("", {{"master", Type::pose()}, {"L", Type::number()}}),
      Type::record("hit", {{"at", Type::vec2()}, {"ranges", Type::list(Type::integer())}}),
      Type::record("", {{"inner", Type::record("", {{"p", Type::pose()}})}}),
  };
  for (const Type& t : types) {
    EXPECT_EQ(Type::parse(t.str()), t) << t.str();
    if (t.kind() != Kind::Record || t.record_name().empty()) {
      EXPECT_EQ(Type::parse(t.short_str()), t) << t.short_str();
    }
  }
  EXPECT_EQ(Type::parse("pose{x: number, z: number, heading: number}")->record_name(), "pose");
  EXPECT_FALSE(Type::parse("pose{"));
  EXPECT_FALSE(Type::parse("list{x: int}"));
}

}  // namespace
}  // namespace formica
