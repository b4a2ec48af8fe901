#include <gtest/gtest.h>

#include <sstream>

#include "vehicle/sim/worldgen/reason_tally.h"

namespace tunnelfly::sim {
namespace {

TEST(ReasonTally, NumbersBecomeHashesNamesKeepTheirDigits) {
  EXPECT_EQ(normalise_reason("stuck at s = 3.25 m for 5 s"), "stuck at s = # m for # s");
  EXPECT_EQ(normalise_reason("offset -0.12 m, 1e-05 rad, +3"), "offset # m, # rad, #");
  EXPECT_EQ(normalise_reason("DICT_4X4_50 in gen_5_3 v1.2"), "DICT_4X4_50 in gen_5_3 v1.2");
  EXPECT_EQ(normalise_reason("a - b, s=-0.5"), "a - b, s=#");
  EXPECT_EQ(normalise_reason("took 12ms"), "took #ms");
  EXPECT_EQ(normalise_reason(""), "");
}

TEST(ReasonTally, SimilarReasonsGroupWithOneExample) {
  ReasonTally t;
  t.add("aborted: horizon 0.31 m below 0.50 m");
  t.add("aborted: horizon 0.12 m below 0.50 m");
  t.add("contact: left wall at s = 2.0 m");
  t.add("aborted: horizon 0.2 m below 0.6 m");
  ASSERT_EQ(t.total(), 4);
  const auto groups = t.groups();
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].pattern, "aborted: horizon # m below # m");
  EXPECT_EQ(groups[0].count, 3);
  EXPECT_EQ(groups[0].example, "aborted: horizon 0.31 m below 0.50 m");
  EXPECT_EQ(groups[1].count, 1);
  std::ostringstream md;
  write_reason_table(md, t);
  EXPECT_NE(md.str().find("| 3 | aborted: horizon # m below # m | aborted: horizon 0.31"),
            std::string::npos)
      << md.str();
}

TEST(ReasonTally, MarkdownCellsEscapePipes) { EXPECT_EQ(markdown_cell("a|b\nc"), "a\\|b c"); }

}  // namespace
}  // namespace tunnelfly::sim
