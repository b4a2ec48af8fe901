// The shared strict command-line number parser (common/cli/strict_number.h): what the four tools'
// options accept and the message they print otherwise.
#include "common/cli/strict_number.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace tunnelfly::cli {
namespace {

constexpr std::uint64_t kMax64 = std::numeric_limits<std::uint64_t>::max();

std::string whole_error(const std::string& text, std::uint64_t min = 0,
                        std::uint64_t max = kMax64) {
  try {
    parse_whole_number(text, "--seed", min, max);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string real_error(const std::string& text) {
  try {
    parse_real_number(text, "--speed", 0.05, 3.0, "m/s");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(StrictNumber, WholeNumbersAreDigitsInRange) {
  EXPECT_EQ(parse_whole_number("0", "--seed", 0, kMax64), 0u);
  EXPECT_EQ(parse_whole_number("18446744073709551615", "--seed", 0, kMax64), kMax64);
  EXPECT_EQ(parse_whole_number("007", "--jobs", 1, 256), 7u);
  // "-1" used to become 18446744073709551615.
  for (const char* bad : {"-1", "1e3", "abc", "18446744073709551616", "", " 1", "1 ", "+1", "0x10",
                          "1.0", "99999999999999999999999"}) {
    EXPECT_EQ(whole_error(bad), std::string("--seed '") + bad +
                                    "': must be a whole number in 0..18446744073709551615")
        << bad;
  }
  EXPECT_NE(whole_error("0", 1, 256).find("1..256"), std::string::npos);
  EXPECT_NE(whole_error("257", 1, 256).find("1..256"), std::string::npos);
}

TEST(StrictNumber, RealNumbersAreFiniteAndInRange) {
  EXPECT_DOUBLE_EQ(parse_real_number("1.5", "--speed", 0.05, 3.0, "m/s"), 1.5);
  EXPECT_DOUBLE_EQ(parse_real_number("5e-2", "--speed", 0.05, 3.0, "m/s"), 0.05);
  for (const char* bad :
       {"nan", "NaN", "inf", "-inf", "-1", "3.01", "", "fast", " 1", "1 m/s", "0x1p0", "1e999"}) {
    EXPECT_EQ(real_error(bad),
              std::string("--speed '") + bad + "': must be a finite number in [0.05, 3] m/s")
        << bad;
  }
}

TEST(StrictNumber, EchoOfTheTypedTextIsCutAndPrintable) {
  const std::string message = whole_error(std::string(500, '9') + "\x1b[2J");
  EXPECT_LT(message.size(), 150u) << message;
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace tunnelfly::cli
