// raw:FILE:WxH:FORMAT from generated files and a pipe.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "xfeat/open_frame_source.h"
#include "platform/capture/pixel_format.h"
#include "runtime/image/resize_area.h"
#include "tests/capture/temp_dir.h"
#include "tests/capture/test_frames.h"

namespace xfeat::capture {
namespace {

bool contains(const Status& s, const std::string& text) {
  return std::string(s.message()).find(text) != std::string::npos;
}

// `frames` YUYV frames of w x h (test_frames.h pattern), back to back, then `tail` bytes of one more.
std::vector<uint8_t> yuyv_stream(int w, int h, int frames, size_t tail) {
  FrameLayout l;
  EXPECT_TRUE(packed_frame_layout(PixelFormat::kYuyv, w, h, &l));
  std::vector<uint8_t> bytes(l.frame_bytes * static_cast<size_t>(frames + 1));
  for (int i = 0; i <= frames; ++i) {
    testing::write_frame(PixelFormat::kYuyv, w, h, l.stride_bytes, static_cast<uint64_t>(i),
                         bytes.data() + l.frame_bytes * static_cast<size_t>(i));
  }
  bytes.resize(l.frame_bytes * static_cast<size_t>(frames) + tail);
  return bytes;
}

TEST(RawStreamSource, YuyvFileFramesThenEndOfStream) {
  testing::TempDir tmp;
  const std::vector<uint8_t> bytes = yuyv_stream(64, 48, 3, 0);
  ASSERT_TRUE(tmp.write("clip.yuyv", bytes.data(), bytes.size()));
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:" + tmp.file("clip.yuyv") + ":64x48:YUYV", 32, 24, &source));
  ASSERT_TRUE(source->start());
  EXPECT_NE(std::string(source->describe()).find("64x48 YUYV (6144 bytes/frame) -> 32x24"), std::string::npos)
      << source->describe();
  CapturedFrame frame;
  for (int i = 0; i < 3; ++i) {
    Status s = source->next(&frame, 100);
    ASSERT_TRUE(s) << s.message();
    ASSERT_FALSE(frame.end_of_stream);
    EXPECT_EQ(frame.sequence, static_cast<uint64_t>(i));
    // Luma of frame i, halved with OpenCV's area rule.
    const std::vector<uint8_t> luma = testing::expected_luma(64, 48, static_cast<uint64_t>(i));
    std::vector<uint8_t> want(32 * 24);
    ASSERT_TRUE(image::resize_area_u8(image::GrayView{luma.data(), 64, 48, 64}, want.data(), 32, 24, 32));
    for (int y = 0; y < 24; ++y) {
      ASSERT_EQ(0, std::memcmp(frame.image.row(y), &want[static_cast<size_t>(y) * 32], 32)) << i << " row " << y;
    }
  }
  ASSERT_TRUE(source->next(&frame, 100));
  EXPECT_TRUE(frame.end_of_stream);
}

TEST(RawStreamSource, TruncatedTailIsAnErrorAfterTheWholeFrames) {
  testing::TempDir tmp;
  const std::vector<uint8_t> bytes = yuyv_stream(64, 48, 2, 1000);
  ASSERT_TRUE(tmp.write("cut.yuyv", bytes.data(), bytes.size()));
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:" + tmp.file("cut.yuyv") + ":64x48:YUYV", 64, 48, &source));
  ASSERT_TRUE(source->start());
  CapturedFrame frame;
  ASSERT_TRUE(source->next(&frame, 100));
  ASSERT_TRUE(source->next(&frame, 100));
  EXPECT_EQ(frame.image.row(5)[7], testing::luma_at(7, 5, 1));
  Status s = source->next(&frame, 100);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "ends mid-frame")) << s.message();
  EXPECT_TRUE(contains(s, "frame 2 has 1000 of 6144 bytes")) << s.message();
  EXPECT_TRUE(contains(s, "cut.yuyv")) << s.message();
}

TEST(RawStreamSource, EmptyFileIsAnEmptyStream) {
  testing::TempDir tmp;
  ASSERT_TRUE(tmp.write("empty.grey", "", 0));
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:" + tmp.file("empty.grey") + ":8x8:GREY", 8, 8, &source));
  ASSERT_TRUE(source->start());
  CapturedFrame frame;
  ASSERT_TRUE(source->next(&frame, 100));
  EXPECT_TRUE(frame.end_of_stream);
}

TEST(RawStreamSource, MissingFileIsNamed) {
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:/nonexistent/clip.raw:64x48:GREY", 32, 24, &source));
  Status s = source->start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "cannot open /nonexistent/clip.raw: No such file or directory")) << s.message();
}

TEST(RawStreamSource, OddWidthYuyvIsRejectedAtStart) {
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:-:63x48:YUYV", 32, 24, &source));
  Status s = source->start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "even width")) << s.message();
}

TEST(RawStreamSource, PipeTimesOutThenContinuesThePartialFrame) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:/dev/fd/" + std::to_string(fds[0]) + ":4x2:GREY", 4, 2, &source));
  ASSERT_TRUE(source->start());
  CapturedFrame frame;
  const uint8_t first_half[4] = {1, 2, 3, 4};
  ASSERT_EQ(::write(fds[1], first_half, 4), 4);
  Status s = source->next(&frame, 30);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "timed out")) << s.message();
  EXPECT_TRUE(contains(s, "4 of 8 bytes")) << s.message();
  const uint8_t second_half[4] = {5, 6, 7, 8};
  ASSERT_EQ(::write(fds[1], second_half, 4), 4);
  ASSERT_TRUE(source->next(&frame, 1000));
  EXPECT_EQ(frame.image.row(0)[0], 1);
  EXPECT_EQ(frame.image.row(1)[3], 8);
  ::close(fds[1]);  // writer gone at a frame boundary: end of stream
  ASSERT_TRUE(source->next(&frame, 1000));
  EXPECT_TRUE(frame.end_of_stream);
  source->stop();
  ::close(fds[0]);
}

}  // namespace
}  // namespace xfeat::capture
