// RFC 6455 section 5 frame rules as the web server's data handler applies them.
#include "ground/ws_frame_rules.h"

#include <gtest/gtest.h>

namespace tunnelfly::ground {
namespace {

constexpr int kFin = 0x80;

TEST(FrameRules, AcceptsWellFormedFrames) {
  FrameRules r;
  EXPECT_FALSE(r.violation(kFin | 0x1, 10));    // text
  EXPECT_FALSE(r.violation(kFin | 0x2, 1000));  // binary
  EXPECT_FALSE(r.violation(0x1, 5));            // fragmented text ...
  EXPECT_FALSE(r.violation(kFin | 0x9, 125));   // ... a ping in between is allowed
  EXPECT_FALSE(r.violation(0x0, 5));
  EXPECT_FALSE(r.violation(kFin | 0x0, 5));  // ... last fragment
  EXPECT_FALSE(r.violation(kFin | 0xA, 0));  // pong
  EXPECT_FALSE(r.violation(kFin | 0x8, 2));  // close
}

TEST(FrameRules, RefusesWhatTheRfcForbids) {
  for (int opcode : {3, 4, 5, 6, 7, 0xB, 0xC, 0xD, 0xE, 0xF}) {
    FrameRules r;
    EXPECT_TRUE(r.violation(kFin | opcode, 0)) << opcode;
  }
  for (int rsv : {0x40, 0x20, 0x10}) {
    FrameRules r;
    EXPECT_TRUE(r.violation(kFin | rsv | 0x1, 2)) << rsv;
  }
  FrameRules r;
  EXPECT_TRUE(r.violation(kFin | 0x9, 126));  // control frame over 125 bytes
  EXPECT_TRUE(r.violation(0x9, 1));           // fragmented control frame
  EXPECT_TRUE(r.violation(0x8, 0));
  EXPECT_TRUE(r.violation(kFin | 0x0, 3));  // continuation with nothing to continue
  FrameRules open;
  EXPECT_FALSE(open.violation(0x1, 3));
  EXPECT_TRUE(open.violation(kFin | 0x1, 3));  // a new message inside the fragmented one
}

}  // namespace
}  // namespace tunnelfly::ground
