// CaptureThread: the consumer always gets the newest frame, drops are counted, the end and errors
// arrive after the last frame, and stop() joins.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "platform/capture/capture_thread.h"
#include "tests/capture/scripted_frame_source.h"

namespace xfeat::capture {
namespace {

using testing::ScriptedFrameSource;

// Waits (bounded) until the thread has captured `n` frames.
bool wait_captured(const CaptureThread& capture, uint64_t n) {
  for (int i = 0; i < 2000; ++i) {
    if (capture.stats().captured >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(CaptureThread, ConsumerGetsTheNewestFrameAndOlderOnesCountAsDropped) {
  ScriptedFrameSource source(16, 8, 1000);
  source.gated = true;
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());

  source.allow(5);
  ASSERT_TRUE(wait_captured(capture, 5));
  CapturedFrame frame;
  ASSERT_TRUE(capture.acquire(&frame, 1000));
  EXPECT_EQ(frame.sequence, 4u);  // frames 0-3 were replaced before anyone looked
  EXPECT_EQ(frame.image.row(7)[15], 4);
  EXPECT_EQ(capture.stats().dropped, 4u);

  // While the consumer holds frame 4, three more arrive; the newest (7) is next.
  source.allow(3);
  ASSERT_TRUE(wait_captured(capture, 8));
  EXPECT_EQ(frame.image.row(0)[0], 4) << "a held frame must not be overwritten";
  capture.release(frame);
  ASSERT_TRUE(capture.acquire(&frame, 1000));
  EXPECT_EQ(frame.sequence, 7u);
  capture.release(frame);

  // Nothing new yet: acquire waits, then times out.
  Status s = capture.acquire(&frame, 20);
  ASSERT_FALSE(s);
  EXPECT_NE(std::string(s.message()).find("timed out"), std::string::npos) << s.message();

  const CaptureStats st = capture.stats();
  EXPECT_EQ(st.captured, 8u);
  EXPECT_EQ(st.delivered, 2u);
  EXPECT_EQ(st.dropped, 6u);
  EXPECT_EQ(st.source_gaps, 0u);
  source.finish();
  capture.stop();
  EXPECT_EQ(source.stop_calls, 1);
}

TEST(CaptureThread, FastSourceSlowConsumer) {
  constexpr uint64_t kFrames = 200;
  ScriptedFrameSource source(64, 48, kFrames);
  source.interval_us = 500;  // 2000 fps
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());
  CapturedFrame frame;
  uint64_t last = 0;
  int taken = 0;
  for (;;) {
    Status s = capture.acquire(&frame, 2000);
    ASSERT_TRUE(s) << s.message();
    if (frame.end_of_stream) break;
    if (taken > 0) {
      EXPECT_GT(frame.sequence, last);
    }
    EXPECT_EQ(frame.image.row(47)[63], static_cast<uint8_t>(frame.sequence & 0xff));
    last = frame.sequence;
    ++taken;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // slow network
    capture.release(frame);
  }
  const CaptureStats st = capture.stats();
  EXPECT_EQ(st.captured, kFrames);
  EXPECT_EQ(st.delivered, static_cast<uint64_t>(taken));
  EXPECT_EQ(st.delivered + st.dropped, st.captured);
  EXPECT_GT(st.dropped, 0u);
  EXPECT_EQ(last, kFrames - 1);  // the final frame is never lost
  capture.stop();
}

TEST(CaptureThread, SourceErrorReachesTheConsumerAfterTheLastFrame) {
  ScriptedFrameSource source(8, 8, 3);
  source.fail_at_end = true;
  source.gated = true;
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());
  source.allow(3);
  ASSERT_TRUE(wait_captured(capture, 3));
  source.allow(1);  // the failing call
  CapturedFrame frame;
  ASSERT_TRUE(capture.acquire(&frame, 1000));
  EXPECT_EQ(frame.sequence, 2u);
  capture.release(frame);
  Status s = capture.acquire(&frame, 1000);
  ASSERT_FALSE(s);
  EXPECT_STREQ(s.message(), "scripted: device removed after 3 frames");
  s = capture.acquire(&frame, 10);  // stays failed
  EXPECT_FALSE(s);
  capture.stop();
}

TEST(CaptureThread, HoldingLimitAndRelease) {
  ScriptedFrameSource source(8, 8, 1000);
  source.gated = true;
  CaptureThread::Options options;
  options.max_held_frames = 2;
  CaptureThread capture(source, options);
  ASSERT_TRUE(capture.start());
  CapturedFrame a, b, c;
  source.allow(1);
  ASSERT_TRUE(capture.acquire(&a, 1000));
  source.allow(1);
  ASSERT_TRUE(capture.acquire(&b, 1000));
  EXPECT_EQ(a.sequence, 0u);
  EXPECT_EQ(b.sequence, 1u);
  EXPECT_NE(a.image.data, b.image.data);
  source.allow(5);  // the ring keeps turning with two frames held
  ASSERT_TRUE(wait_captured(capture, 7));
  EXPECT_EQ(a.image.row(0)[0], 0);
  EXPECT_EQ(b.image.row(0)[0], 1);
  Status s = capture.acquire(&c, 100);
  ASSERT_FALSE(s);
  EXPECT_NE(std::string(s.message()).find("release one first"), std::string::npos) << s.message();
  capture.release(a);
  ASSERT_TRUE(capture.acquire(&c, 1000));
  EXPECT_EQ(c.sequence, 6u);
  source.finish();
  capture.stop();
}

TEST(CaptureThread, FailedSourceStartIsReturnedAndNothingRuns) {
  ScriptedFrameSource source(8, 8, 10);
  source.fail_start = true;
  CaptureThread capture(source);
  Status s = capture.start();
  ASSERT_FALSE(s);
  EXPECT_STREQ(s.message(), "scripted: start refused");
  CapturedFrame frame;
  EXPECT_FALSE(capture.acquire(&frame, 10));
  capture.stop();
  EXPECT_EQ(source.stop_calls, 0);
}

TEST(CaptureThread, StopJoinsAWhileStreaming) {
  ScriptedFrameSource source(32, 32, ~0ull);  // endless
  source.interval_us = 1000;
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());
  CapturedFrame frame;
  ASSERT_TRUE(capture.acquire(&frame, 1000));
  const auto t0 = std::chrono::steady_clock::now();
  capture.stop();  // while holding a frame
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // a hang, not a speed
  EXPECT_EQ(source.stop_calls, 1);
  // And starts again.
  ASSERT_TRUE(capture.start());
  ASSERT_TRUE(capture.acquire(&frame, 1000));
  capture.stop();
}

// Sources write into the ring slot the consumer then reads (FrameSource::next_into): the thread
// copies nothing, and next() is never called.
class SlotWritingSource final : public FrameSource {
 public:
  Status start() override { return Status::ok(); }
  Status next(CapturedFrame*, int) override { return Status::error("next() called: a copy was made"); }
  Status next_into(CapturedFrame* out, uint8_t* dst, int stride_bytes, int) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (frames_ == 3) {
      *out = CapturedFrame{};
      out->end_of_stream = true;
      return Status::ok();
    }
    for (int y = 0; y < 4; ++y) std::memset(dst + y * stride_bytes, 10 + frames_, 8);
    out->image = image::GrayView{dst, 8, 4, stride_bytes};
    out->sequence = frames_++;
    std::lock_guard<std::mutex> lock(mutex_);
    written_.push_back(dst);
    return Status::ok();
  }
  void stop() override {}
  const char* describe() const override { return "slot-writing"; }
  int frame_width() const override { return 8; }
  int frame_height() const override { return 4; }
  bool wrote_to(const uint8_t* p) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const uint8_t* w : written_)
      if (w == p) return true;
    return false;
  }

 private:
  int frames_ = 0;
  std::mutex mutex_;
  std::vector<const uint8_t*> written_;
};

TEST(CaptureThread, HandsOutTheSlotTheSourceWroteWithoutACopy) {
  SlotWritingSource source;
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());
  CapturedFrame frame;
  int frames = 0;
  Status s;
  while ((s = capture.acquire(&frame, 1000)) && !frame.end_of_stream) {
    EXPECT_TRUE(source.wrote_to(frame.image.data)) << "the frame handed out is not the source's slot";
    EXPECT_EQ(frame.image.row(3)[7], 10 + frame.sequence);
    capture.release(frame);
    ++frames;
  }
  EXPECT_TRUE(s) << s.message();
  EXPECT_GT(frames, 0);
  capture.stop();
}

}  // namespace
}  // namespace xfeat::capture
