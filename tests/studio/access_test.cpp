#include "studio/server/access.h"

#include <gtest/gtest.h>

namespace formica::studio {
namespace {

TEST(StudioAccess, TokensAreLongRandomAndDiffer) {
  std::string a = random_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, random_token());
}

TEST(StudioAccess, TheTokenComesFromTheQueryTheHeaderOrTheCookie) {
  Access access("secret", {"127.0.0.1:8765"});
  EXPECT_TRUE(access.token_ok("secret", "", ""));
  EXPECT_TRUE(access.token_ok("", "secret", ""));
  EXPECT_TRUE(access.token_ok("", "", "theme=dark; formica_token=secret"));
  EXPECT_FALSE(access.token_ok("", "", ""));
  EXPECT_FALSE(access.token_ok("secre", "secrets", "formica_token=Secret"));
  EXPECT_FALSE(access.token_ok("", "", "other_formica_token=secret"));
}

TEST(StudioAccess, OnlyTheServersOwnHostAndOriginPass) {
  Access access("secret", {"127.0.0.1:8765", "localhost:8765"});
  EXPECT_TRUE(access.host_ok("127.0.0.1:8765"));
  EXPECT_TRUE(access.host_ok("localhost:8765"));
  EXPECT_FALSE(access.host_ok("evil.example:8765"));  // a rebound name
  EXPECT_FALSE(access.host_ok("127.0.0.1:9999"));
  EXPECT_FALSE(access.host_ok(""));
  EXPECT_TRUE(access.origin_ok(""));
  EXPECT_TRUE(access.origin_ok("http://127.0.0.1:8765"));
  EXPECT_FALSE(access.origin_ok("http://evil.example"));
  EXPECT_FALSE(access.origin_ok("https://127.0.0.1:8765"));
  EXPECT_FALSE(access.origin_ok("null"));
}

TEST(StudioAccess, CookieValuesAreFoundByExactName) {
  EXPECT_EQ(cookie_value("a=1; b=2", "b"), "2");
  EXPECT_EQ(cookie_value("ab=1; b=2", "b"), "2");
  EXPECT_EQ(cookie_value("a=1", "b"), "");
  EXPECT_EQ(cookie_value("", "b"), "");
}

}  // namespace
}  // namespace formica::studio
