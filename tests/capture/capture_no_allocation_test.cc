// Steady-state capture must not touch the heap: this binary replaces the global allocation
// functions with counting versions (tests/support/allocation_counter.h) and counts over
// 50 frames of (1) a V4L2 source on the fake kernel, (2) the same through a CaptureThread with
// acquire/release, (3) a raw YUYV file. Expected: 0.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "platform/capture/capture_thread.h"
#include "xfeat/open_frame_source.h"
#include "platform/capture/v4l2_source.h"
#include "tests/capture/fake_v4l2_device.h"
#include "tests/capture/temp_dir.h"
#include "tests/capture/test_frames.h"
#include "tests/support/allocation_counter.h"

namespace xfeat::capture {
namespace {

using xfeat::testing::AllocationCounter;

constexpr int kFrames = 50;
constexpr int kWarmupFrames = 3;

testing::FakeV4l2Node& add_camera(testing::FakeV4l2Device& device) {
  testing::FakeV4l2Node& n = device.add_node("/dev/video0");
  n.formats = {{V4L2_PIX_FMT_YUYV, "YUYV 4:2:2", {{640, 480}}}};
  return n;
}

V4l2SourceConfig camera_config() {
  V4l2SourceConfig c;
  c.path = "/dev/video0";
  c.frame_w = 480;  // 640x480 -> 480x360: the fractional area resize, the costliest path
  c.frame_h = 360;
  return c;
}

TEST(CaptureNoAllocation, CounterWorks) {
  ASSERT_EQ(AllocationCounter::probe(), 2) << "allocation counting does not work in this binary";
}

TEST(CaptureNoAllocation, V4l2SourceNext) {
  testing::FakeV4l2Device device;
  add_camera(device);
  V4l2Source source(device, camera_config());
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  for (int i = 0; i < kWarmupFrames; ++i) ASSERT_TRUE(source.next(&frame, 100));
  AllocationCounter::start();
  bool ok = true;
  for (int i = 0; i < kFrames; ++i) ok = ok && source.next(&frame, 100).is_ok();
  AllocationCounter::stop();
  ASSERT_TRUE(ok);
  EXPECT_EQ(AllocationCounter::count(), 0) << "heap allocations over " << kFrames << " V4L2 frames";
}

TEST(CaptureNoAllocation, CaptureThreadAcquireRelease) {
  testing::FakeV4l2Device device;
  add_camera(device);
  V4l2Source source(device, camera_config());
  CaptureThread capture(source);
  ASSERT_TRUE(capture.start());
  CapturedFrame frame;
  for (int i = 0; i < kWarmupFrames; ++i) {
    ASSERT_TRUE(capture.acquire(&frame, 1000));
    capture.release(frame);
  }
  // Counts both threads: the capture thread keeps converting while the consumer acquires.
  AllocationCounter::start();
  bool ok = true;
  for (int i = 0; i < kFrames && ok; ++i) {
    ok = capture.acquire(&frame, 1000).is_ok() && !frame.end_of_stream;
    if (ok) capture.release(frame);
  }
  AllocationCounter::stop();
  capture.stop();
  ASSERT_TRUE(ok);
  EXPECT_EQ(AllocationCounter::count(), 0) << "heap allocations over " << kFrames << " captured frames";
}

TEST(CaptureNoAllocation, RawStreamNext) {
  testing::TempDir tmp;
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kYuyv, 640, 480, &l));
  std::vector<uint8_t> bytes(l.frame_bytes * (kFrames + kWarmupFrames));
  for (int i = 0; i < kFrames + kWarmupFrames; ++i) {
    testing::write_frame(PixelFormat::kYuyv, 640, 480, l.stride_bytes, static_cast<uint64_t>(i),
                         bytes.data() + l.frame_bytes * static_cast<size_t>(i));
  }
  ASSERT_TRUE(tmp.write("clip.yuyv", bytes.data(), bytes.size()));
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:" + tmp.file("clip.yuyv") + ":640x480:YUYV", 480, 360, &source));
  ASSERT_TRUE(source->start());
  CapturedFrame frame;
  for (int i = 0; i < kWarmupFrames; ++i) ASSERT_TRUE(source->next(&frame, 100));
  AllocationCounter::start();
  bool ok = true;
  for (int i = 0; i < kFrames; ++i) ok = ok && source->next(&frame, 100).is_ok() && !frame.end_of_stream;
  AllocationCounter::stop();
  ASSERT_TRUE(ok);
  EXPECT_EQ(AllocationCounter::count(), 0) << "heap allocations over " << kFrames << " raw frames";
}

}  // namespace
}  // namespace xfeat::capture
