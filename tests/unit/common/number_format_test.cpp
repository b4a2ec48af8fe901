// The one number formatter: the forms every message relies on.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "common/text/number_format.h"

namespace tunnelfly::text {
namespace {

TEST(NumberFormat, ThreeSignificantDigitsAsEveryMessagePrintsThem) {
  EXPECT_EQ(significant3(0.05), "0.05");
  EXPECT_EQ(significant3(0.001), "0.001");
  EXPECT_EQ(significant3(5.05e-05), "5.05e-05");
  EXPECT_EQ(significant3(1234.5), "1.23e+03");
  EXPECT_EQ(significant3(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(NumberFormat, AVectorPrintsRoundingNoiseAsZero) {
  EXPECT_EQ(vec3(Vec3(1.0, -2e-7, 0.125)), "(1, 0, 0.125)");
  EXPECT_EQ(format_vec3("[%g, %g, %g]", Vec3(0.5, 2, -3)), "[0.5, 2, -3]");
}

TEST(NumberFormat, TheLargestDoubleInFixedNotationIsNotCut) {
  const std::string s = format_number("%f", std::numeric_limits<double>::max());
  EXPECT_EQ(s.size(), 316u);
  EXPECT_EQ(s.substr(s.size() - 7), ".000000");
}

}  // namespace
}  // namespace tunnelfly::text
