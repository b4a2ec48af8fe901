// FrameReader: client frames byte by byte or in one piece, the mask bit, length fields, and a
// payload over the cap skipped without buffering while the next frame still parses.
#include "ground/ws_frame_reader.h"

#include <gtest/gtest.h>

#include "tests/integration/ws_frame.h"

namespace tunnelfly::ground {
namespace {

using tunnelfly::testing::ws_frame;

TEST(FrameReader, ParsesFramesFedByteByByte) {
  FrameReader r(1000);
  const std::string bytes =
      ws_frame(0x81, "hello") + ws_frame(0x89, "") + ws_frame(0x82, std::string(300, 'b'));
  std::vector<WsFrame> got;
  for (char c : bytes) {
    r.feed(&c, 1);
    while (auto f = r.next()) got.push_back(*f);
  }
  ASSERT_EQ(got.size(), 3u) << r.error();
  EXPECT_EQ(got[0].bits, 0x81);
  EXPECT_EQ(got[0].payload, "hello");
  EXPECT_EQ(got[1].bits, 0x89);
  EXPECT_EQ(got[2].payload, std::string(300, 'b'));
  EXPECT_TRUE(r.error().empty());
}

TEST(FrameReader, SkipsAPayloadOverTheCapAndGoesOn) {
  FrameReader r(100);
  const std::string big = ws_frame(0x81, std::string(70000, 'x'));
  const std::string bytes = big + ws_frame(0x81, "after");
  std::vector<WsFrame> got;
  for (std::size_t i = 0; i < bytes.size(); i += 4096) {
    r.feed(bytes.data() + i, std::min<std::size_t>(4096, bytes.size() - i));
    while (auto f = r.next()) got.push_back(*f);
  }
  ASSERT_EQ(got.size(), 2u) << r.error();
  EXPECT_TRUE(got[0].skipped);
  EXPECT_EQ(got[0].length, 70000u);
  EXPECT_TRUE(got[0].payload.empty());
  EXPECT_EQ(got[1].payload, "after");
}

TEST(FrameReader, RefusesUnmaskedFramesAndBadLengthFields) {
  const auto error_of = [](const std::string& bytes) {
    FrameReader r(1 << 20);
    r.feed(bytes.data(), bytes.size());
    while (r.next()) {
    }
    return r.error();
  };
  EXPECT_NE(error_of(ws_frame(0x81, "hi", false)).find("unmasked"), std::string::npos);
  EXPECT_FALSE(error_of(std::string("\x81\xfe\x00\x05", 4) + "abcdhello").empty());  // 5 in 16 bits
  EXPECT_FALSE(error_of(std::string("\x81\xff\x00\x00\x00\x00\x00\x00\x01\x00", 10) + "abcd")
                   .empty());  // 256 in 64 bits
  EXPECT_FALSE(error_of(std::string("\x81\xff\x80\x00\x00\x00\x00\x00\x00\x00", 10) + "abcd")
                   .empty());  // top bit set
  EXPECT_TRUE(error_of(ws_frame(0x81, "fine")).empty());
}

}  // namespace
}  // namespace tunnelfly::ground
