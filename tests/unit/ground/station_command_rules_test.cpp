// Ground command checks that no other unit test pinned (found by tests/mutation/check_rules.py:
// with the check removed every test stayed green). Each test here fails without its check.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ground/station_core.h"

namespace tunnelfly::ground {
namespace {

using nlohmann::json;
const std::string kToken = "0123456789abcdef0123456789abcdef";

std::string cmd(const std::string& kind, uint64_t id) {
  return json{{"token", kToken}, {"kind", kind}, {"command_id", id}}.dump();
}

// The codes of the error messages queued for one browser.
std::vector<std::string> error_codes(const std::vector<Outgoing>& out, int client) {
  std::vector<std::string> codes;
  for (const Outgoing& o : out) {
    if (o.binary || o.client_id != client) continue;
    const json j = json::parse(o.data);
    if (j.value("type", "") == "error") codes.push_back(j.value("code", ""));
  }
  return codes;
}

int count_type(const std::vector<Outgoing>& out, const std::string& type) {
  int n = 0;
  for (const Outgoing& o : out) n += !o.binary && json::parse(o.data).value("type", "") == type;
  return n;
}

// GIVEN a connection that has spent its burst WHEN it sends one more command at once THEN it is
// refused as rate_limited, to that browser only, and nothing goes to the vehicle; a command after
// the refill (1 / rate) goes out again.
TEST(StationCommandRules, CommandsBeyondTheBurstAreRateLimitedPerConnection) {
  StationConfig c;
  c.command_rate_per_s = 5.0;
  c.command_burst = 3.0;
  StationCore core(c, kToken, 1, 100);
  core.on_client_open(1);
  core.on_client_open(2);
  for (uint64_t id = 1; id <= 3; ++id) ASSERT_TRUE(core.on_client_text(1, cmd("hold", id), 0.0));
  core.take_outgoing();

  EXPECT_FALSE(core.on_client_text(1, cmd("hold", 4), 0.0));
  const auto out = core.take_outgoing();
  EXPECT_EQ(error_codes(out, 1), std::vector<std::string>{"rate_limited"});
  EXPECT_TRUE(error_codes(out, 2).empty());
  EXPECT_TRUE(core.on_client_text(2, cmd("hold", 1), 0.0));  // another connection's own bucket
  EXPECT_TRUE(core.on_client_text(1, cmd("hold", 5), 0.2));  // one token back after 1 / 5 s
}

// GIVEN a command pending for vehicle tf1 WHEN an ack with its id arrives from another vehicle
// THEN it is ignored: the command stays pending and later times out.
TEST(StationCommandRules, AnAckFromAnotherVehicleIsIgnored) {
  StationCore core(StationConfig{}, kToken, 1, 100);
  core.on_client_open(1);
  ASSERT_TRUE(core.on_client_text(1, cmd("abort", 9), 0.0));
  core.take_outgoing();
  core.on_ack({"tf2", 0.1, {100, CommandResult::kAccepted, "not mine"}}, 0.2);
  EXPECT_EQ(count_type(core.take_outgoing(), "ack"), 0);
  core.tick(3.5);  // past ack_timeout_s
  const auto out = core.take_outgoing();
  ASSERT_EQ(count_type(out, "ack"), 1);
  for (const Outgoing& o : out) {
    const json j = json::parse(o.data);
    if (j.value("type", "") == "ack") {
      EXPECT_EQ(j["result"], "timeout");
    }
  }
}

// GIVEN a command token shorter than 16 characters THEN the station refuses to start (a short
// token is guessable).
TEST(StationCommandRules, AShortTokenIsRefused) {
  EXPECT_THROW(StationCore(StationConfig{}, "0123456789abcde", 1, 100), std::invalid_argument);
  EXPECT_NO_THROW(StationCore(StationConfig{}, "0123456789abcdef", 1, 100));
}

// The token compare is over the whole strings: the right token with trailing NUL bytes (a
// zero-padded compare would pass it) is not the right token.
TEST(StationCommandRules, TokenWithTrailingNulIsNotTheToken) {
  EXPECT_FALSE(tokens_equal(kToken, kToken + std::string(1, '\0')));
  EXPECT_FALSE(tokens_equal(kToken + std::string(2, '\0'), kToken));
}

}  // namespace
}  // namespace tunnelfly::ground
