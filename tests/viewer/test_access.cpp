// Who may open the viewer's socket.
#include <gtest/gtest.h>

#include <set>

#include "access.hpp"

namespace fsw::viewer {
namespace {

TEST(ViewerAccess, QueryAndPath) {
    EXPECT_EQ(queryValue("/ws?token=abc", "token"), "abc");
    EXPECT_EQ(queryValue("/ws?x=1&token=abc&y=2", "token"), "abc");
    EXPECT_EQ(queryValue("/ws?tokens=abc", "token"), "");
    EXPECT_EQ(queryValue("/ws", "token"), "");
    EXPECT_EQ(targetPath("/ws?token=abc"), "/ws");
    EXPECT_EQ(targetPath("/"), "/");
}

TEST(ViewerAccess, TokenOriginAndHostAreAllRequired) {
    const AccessRules local{"s3cret", "127.0.0.1"};
    EXPECT_EQ(refusal(local, "/ws?token=s3cret", "127.0.0.1:8000", "http://127.0.0.1:8000"), "");
    EXPECT_EQ(refusal(local, "/ws?token=s3cret", "localhost:9000", "http://localhost:9000"), "");
    EXPECT_NE(refusal(local, "/ws", "127.0.0.1:8000", "http://127.0.0.1:8000"), "");
    EXPECT_NE(refusal(local, "/ws?token=s3cre", "127.0.0.1:8000", "http://127.0.0.1:8000"), "");
    EXPECT_NE(refusal(local, "/ws?token=s3cret", "127.0.0.1:8000", "http://evil.example"), "");
    EXPECT_NE(refusal(local, "/ws?token=s3cret", "127.0.0.1:8000", ""), "");
    // DNS rebinding: a foreign name that resolves to this machine, with its own Origin.
    EXPECT_NE(refusal(local, "/ws?token=s3cret", "evil.example:8000", "http://evil.example:8000"),
              "");
    EXPECT_NE(refusal(local, "/other?token=s3cret", "127.0.0.1:8000", "http://127.0.0.1:8000"), "");
    const AccessRules any{"s3cret", "0.0.0.0"};
    EXPECT_EQ(refusal(any, "/ws?token=s3cret", "myhost:8000", "http://myhost:8000"), "");
    EXPECT_NE(refusal(any, "/ws?token=wrong", "myhost:8000", "http://myhost:8000"), "");
}

TEST(ViewerAccess, TokensAreRandomHex) {
    std::set<std::string> seen;
    for (int i = 0; i < 8; ++i) {
        const std::string t = randomToken();
        EXPECT_EQ(t.size(), 32u);
        EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos);
        seen.insert(t);
    }
    EXPECT_EQ(seen.size(), 8u);
    EXPECT_TRUE(sameSecret("abc", "abc"));
    EXPECT_FALSE(sameSecret("abc", "abd"));
    EXPECT_FALSE(sameSecret("abc", "abcd"));
}

}  // namespace
}  // namespace fsw::viewer
