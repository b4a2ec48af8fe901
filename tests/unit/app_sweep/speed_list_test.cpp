// tunnelfly-sweep --speeds: what it accepts, and the bad input it refuses with the limit named
// before any list is built ("0.05:3:1e-9" once asked for 3e9 speeds; docs/security.md).
#include "vehicle/app/sweep/speed_list.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tunnelfly::app {
namespace {

std::string error_of(const std::string& spec) {
  try {
    parse_speed_list(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SpeedList, RangesAndLists) {
  EXPECT_EQ(parse_speed_list("0.1:2.5:0.1").size(), 25u);
  EXPECT_EQ(parse_speed_list("0.2,0.5,1"), (std::vector<double>{0.2, 0.5, 1.0}));
  EXPECT_EQ(parse_speed_list("1:1.999:0.001").size(), 1000u);  // the limit, reached
  EXPECT_NE(error_of("1:2:0.001").find("1001 speeds, over the limit of 1000"), std::string::npos);
}

TEST(SpeedList, HugeCountsAreRefusedBeforeBuildingTheList) {
  EXPECT_NE(error_of("0.05:3:1e-9").find("over the limit of 1000"), std::string::npos)
      << error_of("0.05:3:1e-9");
  EXPECT_NE(error_of("0.05:3:5e-324").find("over the limit of 1000"), std::string::npos);
  EXPECT_NE(error_of("-1e300:1e300:1e-300").find("outside [0.05, 3]"), std::string::npos);
}

// flights.csv keeps 3 decimals and the reports group by what it reads back: finer is refused.
TEST(SpeedList, SpeedsFinerThanAMillimetrePerSecondAreRefused) {
  EXPECT_EQ(parse_speed_list("1.25,0.105"), (std::vector<double>{1.25, 0.105}));
  EXPECT_NE(error_of("1.0001").find("finer than the sweep's resolution of 0.001 m/s"),
            std::string::npos);
  EXPECT_NE(error_of("0.1:0.2:0.0005").find("finer than"), std::string::npos);
}

TEST(SpeedList, NonNumbersAreRefused) {
  for (const char* bad : {"nan", "inf", "0x1", " 1", "1m/s", "1,,2", "0.1:2.5:0"}) {
    EXPECT_NE(error_of(bad).find("--speeds '"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace tunnelfly::app
