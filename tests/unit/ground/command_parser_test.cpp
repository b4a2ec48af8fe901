#include "ground/command_parser.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace tunnelfly::ground {
namespace {

const std::string kToken = "0123456789abcdef0123456789abcdef";

std::string code_of(const std::string& text) {
  const CommandParseResult r = parse_command(text, kToken);
  return r.error ? r.error->code : "ok";
}

TEST(CommandParser, AcceptsEveryKindWithTheRightToken) {
  for (const char* kind : {"confirm_entrance", "hold", "abort", "resume"}) {
    const auto r = parse_command(
        std::string(R"({"token":")") + kToken + R"(","kind":")" + kind + R"(","command_id":7})",
        kToken);
    ASSERT_TRUE(r.command) << kind << ": " << r.error->message;
    EXPECT_EQ(command_kind_name(r.command->kind), kind);
    EXPECT_EQ(r.command->client_command_id, 7u);
  }
  const auto speed = parse_command(
      R"({"token":")" + kToken + R"(","kind":"set_speed","value":1.25,"command_id":8})", kToken);
  ASSERT_TRUE(speed.command);
  EXPECT_EQ(speed.command->kind, CommandKind::kSetSpeed);
  EXPECT_DOUBLE_EQ(speed.command->value, 1.25);
}

TEST(CommandParser, RefusesMalformedInputWithAStableCode) {
  EXPECT_EQ(code_of("{not json"), "malformed_json");
  EXPECT_EQ(code_of(""), "malformed_json");
  EXPECT_EQ(code_of("[1,2]"), "not_an_object");
  EXPECT_EQ(code_of("42"), "not_an_object");
  EXPECT_EQ(code_of(std::string(kMaxCommandBytes + 1, ' ')), "too_large");
}

TEST(CommandParser, ChecksTheTokenBeforeAnythingElse) {
  EXPECT_EQ(code_of(R"({"kind":"hold","command_id":1})"), "bad_token");
  EXPECT_EQ(code_of(R"({"token":"nope","kind":"hold","command_id":1})"), "bad_token");
  EXPECT_EQ(code_of(R"({"token":5,"kind":"hold","command_id":1})"), "bad_token");
  // A wrong token is reported even when the rest is also wrong.
  EXPECT_EQ(code_of(R"({"token":"nope","kind":"fly_to_mars"})"), "bad_token");
}

TEST(CommandParser, RefusesUnknownKindsAndBadFields) {
  const std::string t = R"({"token":")" + kToken + R"(",)";
  EXPECT_EQ(code_of(t + R"("kind":"self_destruct","command_id":1})"), "unknown_kind");
  EXPECT_EQ(code_of(t + R"("kind":3,"command_id":1})"), "unknown_kind");
  EXPECT_EQ(code_of(t + R"("kind":"hold"})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"hold","command_id":0})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"hold","command_id":-3})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"hold","command_id":1.5})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"hold","command_id":"1"})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"hold","command_id":9007199254740993})"), "bad_command_id");
  EXPECT_EQ(code_of(t + R"("kind":"set_speed","command_id":1})"), "bad_value");
  EXPECT_EQ(code_of(t + R"("kind":"set_speed","value":"fast","command_id":1})"), "bad_value");
  EXPECT_EQ(code_of(t + R"("kind":"hold","value":"x","command_id":1})"), "bad_value");
  EXPECT_EQ(code_of(t + R"("kind":"hold","value":null,"command_id":1})"), "ok");
}

// The error goes back to the browser as JSON: a kind cut inside a multi-byte character made
// dump() throw and took the ground down (tests/fuzz/fuzz_ws_command's first find).
TEST(CommandParser, ShortensAnUnknownKindOnACharacterBoundary) {
  for (const std::string tail : {R"(\u00e9)", R"(\u15e9)", R"(\ud83d\ude80)"}) {  // 2, 3, 4 bytes
    const std::string kind = std::string(39, 'k') + tail + "x";
    const auto r = parse_command(
        R"({"token":")" + kToken + R"(","kind":")" + kind + R"(","command_id":2})", kToken);
    ASSERT_TRUE(r.error);
    EXPECT_EQ(r.error->code, "unknown_kind");
    const auto dump = [&] { return nlohmann::json{{"message", r.error->message}}.dump(); };
    EXPECT_NO_THROW(dump()) << tail;
    EXPECT_NE(r.error->message.find(std::string(39, 'k')), std::string::npos);
  }
}

TEST(CommandParser, ReportsTheClientCommandIdWhenReadable) {
  const auto r = parse_command(R"({"token":"nope","kind":"hold","command_id":77})", kToken);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->client_command_id, 77u);
}

TEST(TokensEqual, ComparesWholeStrings) {
  EXPECT_TRUE(tokens_equal("abc", "abc"));
  EXPECT_FALSE(tokens_equal("abc", "abd"));
  EXPECT_FALSE(tokens_equal("abc", "abcd"));
  EXPECT_FALSE(tokens_equal("", "a"));
}

TEST(RateLimiter, AllowsABurstThenTheAverageRate) {
  RateLimiter limiter(5.0, 3.0);
  EXPECT_TRUE(limiter.allow(0.0));
  EXPECT_TRUE(limiter.allow(0.0));
  EXPECT_TRUE(limiter.allow(0.0));
  EXPECT_FALSE(limiter.allow(0.0));  // burst spent
  EXPECT_FALSE(limiter.allow(0.1));  // 0.5 token back
  EXPECT_TRUE(limiter.allow(0.2));   // 1 token back
  EXPECT_FALSE(limiter.allow(0.2));
  EXPECT_TRUE(limiter.allow(10.0));  // refilled, capped at the burst
  EXPECT_TRUE(limiter.allow(10.0));
  EXPECT_TRUE(limiter.allow(10.0));
  EXPECT_FALSE(limiter.allow(10.0));
}

TEST(RateLimiter, RejectsABadConfigurationByName) {
  EXPECT_THROW(RateLimiter(0.0, 3.0), std::invalid_argument);
  EXPECT_THROW(RateLimiter(1.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::ground
