// V4l2Source against the scripted fake kernel: negotiation, buffer cycling, every errno path, and
// that a failed start releases what it took. Plus one test on the real kernel: no /dev/video0.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstring>
#include <string>
#include <vector>

#include "xfeat/open_frame_source.h"
#include "platform/capture/v4l2_format_choice.h"
#include "platform/capture/v4l2_source.h"
#include "tests/capture/fake_v4l2_device.h"
#include "tests/capture/test_frames.h"

namespace xfeat::capture {
namespace {

using testing::FakeEvent;
using testing::FakeV4l2Device;
using testing::FakeV4l2Node;

constexpr uint32_t kMjpg = V4L2_PIX_FMT_MJPEG;
constexpr uint32_t kYuyv = V4L2_PIX_FMT_YUYV;
constexpr uint32_t kGrey = V4L2_PIX_FMT_GREY;
constexpr uint32_t kNv12 = V4L2_PIX_FMT_NV12;
constexpr int kTimeoutMs = 100;

bool contains(const Status& s, const std::string& text) {
  return std::string(s.message()).find(text) != std::string::npos;
}

V4l2SourceConfig config_for(const std::string& path, int frame_w = 64, int frame_h = 48) {
  V4l2SourceConfig c;
  c.path = path;
  c.frame_w = frame_w;
  c.frame_h = frame_h;
  return c;
}

// A webcam offering MJPG and YUYV at three sizes.
FakeV4l2Node& add_webcam(FakeV4l2Device& device, const std::string& path = "/dev/video0") {
  FakeV4l2Node& n = device.add_node(path);
  n.formats = {{kMjpg, "Motion-JPEG", {{64, 48}, {128, 96}}}, {kYuyv, "YUYV 4:2:2", {{32, 24}, {64, 48}, {128, 96}}}};
  return n;
}

// Everything start() took is back: fd closed, buffers unmapped and freed, stream off.
void expect_released(const FakeV4l2Device& device, const FakeV4l2Node& n) {
  EXPECT_EQ(device.open_fds(), 0);
  EXPECT_EQ(n.mapped, 0);
  EXPECT_FALSE(n.streaming);
  EXPECT_EQ(n.open_count, n.close_count);
}

TEST(V4l2Source, OnlyMjpgIsAnErrorListingTheDevicesFormats) {
  FakeV4l2Device device;
  FakeV4l2Node& n = device.add_node("/dev/video0");
  n.formats = {{kMjpg, "Motion-JPEG", {{640, 480}}}};
  V4l2Source source(device, config_for("/dev/video0"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "v4l2:/dev/video0")) << s.message();
  EXPECT_TRUE(contains(s, "MJPG (Motion-JPEG)")) << s.message();
  EXPECT_TRUE(contains(s, "GREY, YUYV, UYVY or NV12")) << s.message();
  expect_released(device, n);
}

TEST(V4l2Source, ChoosesYuyvOverMjpgAndTheSmallestCoveringSize) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  V4l2Source source(device, config_for("/dev/video0", 60, 45));  // 64x48 covers 60x45 at 4:3
  ASSERT_TRUE(source.start()) << source.describe();
  EXPECT_EQ(n.fourcc, kYuyv);
  EXPECT_EQ(n.width, 64u);
  EXPECT_EQ(n.height, 48u);
  EXPECT_EQ(source.capture_layout().format, PixelFormat::kYuyv);
  EXPECT_GE(source.buffer_count(), V4l2Source::kMinBuffers);
  EXPECT_TRUE(n.streaming);
  const std::string d = source.describe();
  EXPECT_NE(d.find("64x48 YUYV"), std::string::npos) << d;
  EXPECT_NE(d.find("Fake Camera"), std::string::npos) << d;
  source.stop();
  expect_released(device, n);
  EXPECT_EQ(n.buffers_allocated, 0u);  // REQBUFS(0) freed them
}

TEST(V4l2Source, PrefersGreyAndHonoursAnExplicitSizeAndRate) {
  FakeV4l2Device device;
  FakeV4l2Node& n = device.add_node("/dev/video0");
  n.formats = {{kNv12, "Y/CbCr 4:2:0", {{32, 24}, {128, 96}}}, {kGrey, "8-bit Greyscale", {{32, 24}, {128, 96}}}};
  V4l2SourceConfig c = config_for("/dev/video0");
  c.capture_w = 128;
  c.capture_h = 96;
  c.fps = 15;
  V4l2Source source(device, c);
  ASSERT_TRUE(source.start());
  EXPECT_EQ(n.fourcc, kGrey);
  EXPECT_EQ(n.width, 128u);
  EXPECT_EQ(n.fps_denominator, 15u);
  EXPECT_NE(std::string(source.describe()).find("15 fps"), std::string::npos) << source.describe();
}

TEST(V4l2FormatChoice, SizeRules) {
  auto discrete = [](int w, int h) {
    V4l2FrameSize s;
    s.min_w = s.max_w = w;
    s.min_h = s.max_h = h;
    return s;
  };
  int w, h;
  // 1280x720 and 640x480 both cover 480x360; 640x480 has its aspect ratio.
  choose_capture_size({discrete(1280, 720), discrete(640, 480), discrete(320, 240)}, 480, 360, &w, &h);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  // Nothing with the aspect covers: the smallest that covers.
  choose_capture_size({discrete(1920, 1080), discrete(800, 448), discrete(320, 240)}, 480, 360, &w, &h);
  EXPECT_EQ(w, 800);
  // Nothing covers: the largest.
  choose_capture_size({discrete(160, 120), discrete(320, 240)}, 480, 360, &w, &h);
  EXPECT_EQ(w, 320);
  // Not enumerated: ask for the frame size.
  choose_capture_size({}, 480, 360, &w, &h);
  EXPECT_EQ(w, 480);
  EXPECT_EQ(h, 360);
}

TEST(V4l2Source, CyclesBuffersInQueueOrderAndDeliversExactLuma) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.row_padding = 16;  // bytesperline > 2 * width: the stride must be honoured
  V4l2SourceConfig c = config_for("/dev/video0", 64, 48);
  c.buffer_count = 4;
  V4l2Source source(device, c);
  ASSERT_TRUE(source.start());
  ASSERT_EQ(source.buffer_count(), 4);
  ASSERT_EQ(n.queued.size(), 4u);  // all queued before STREAMON
  constexpr int kFrames = 40;
  CapturedFrame frame;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(source.next(&frame, kTimeoutMs)) << i;
    ASSERT_FALSE(frame.end_of_stream);
    EXPECT_EQ(frame.sequence, static_cast<uint64_t>(i));
    EXPECT_EQ(frame.t_capture_us, 1000000 + i * 33333);
    ASSERT_EQ(frame.image.width, 64);
    ASSERT_EQ(frame.image.height, 48);
    const std::vector<uint8_t> want = testing::expected_luma(64, 48, static_cast<uint64_t>(i));
    for (int y = 0; y < 48; ++y) {
      ASSERT_EQ(0, std::memcmp(frame.image.row(y), &want[static_cast<size_t>(y) * 64], 64)) << "frame " << i << " row " << y;
    }
  }
  // Round robin 0 1 2 3 0 1 ...; every dequeued buffer is queued again straight after.
  ASSERT_EQ(n.dequeued.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(n.queued.size(), static_cast<size_t>(kFrames) + 4);
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(n.dequeued[i], static_cast<uint32_t>(i % 4)) << i;
    EXPECT_EQ(n.queued[i + 4], n.dequeued[i]) << i;
  }
}

TEST(V4l2Source, EagainAndEintrAreRetried) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.script = {FakeEvent::kDqbufEagain, FakeEvent::kFrame, FakeEvent::kPollEintr, FakeEvent::kDqbufEintr,
              FakeEvent::kDqbufEagain, FakeEvent::kPollEintr, FakeEvent::kFrame};
  V4l2Source source(device, config_for("/dev/video0"));
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  ASSERT_TRUE(source.next(&frame, kTimeoutMs));
  EXPECT_EQ(frame.sequence, 0u);
  Status s = source.next(&frame, kTimeoutMs);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(frame.sequence, 1u);
  EXPECT_EQ(n.script_pos, n.script.size());
}

TEST(V4l2Source, PollTimeoutIsReportedAsATimeoutAndCanBeRetried) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.script = {FakeEvent::kPollTimeout};
  V4l2Source source(device, config_for("/dev/video0"));
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  Status s = source.next(&frame, 250);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "v4l2:/dev/video0")) << s.message();
  EXPECT_TRUE(contains(s, "timed out")) << s.message();
  EXPECT_TRUE(contains(s, "250 ms")) << s.message();
  EXPECT_TRUE(source.next(&frame, kTimeoutMs));
}

TEST(V4l2Source, UnpluggedMidStreamEndsWithAClearError) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.script = {FakeEvent::kFrame, FakeEvent::kFrame, FakeEvent::kUnplug};
  V4l2Source source(device, config_for("/dev/video0"));
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  ASSERT_TRUE(source.next(&frame, kTimeoutMs));
  ASSERT_TRUE(source.next(&frame, kTimeoutMs));
  Status s = source.next(&frame, kTimeoutMs);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "v4l2:/dev/video0: device removed")) << s.message();
  EXPECT_TRUE(contains(s, "No such device")) << s.message();  // strerror(ENODEV)
  Status again = source.next(&frame, kTimeoutMs);  // final: the same error again
  EXPECT_STREQ(again.message(), s.message());
  source.stop();
  expect_released(device, n);
}

TEST(V4l2Source, CorruptFramesAreSkipped) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.script = {FakeEvent::kCorruptFrame, FakeEvent::kCorruptFrame, FakeEvent::kFrame};
  V4l2Source source(device, config_for("/dev/video0"));
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  ASSERT_TRUE(source.next(&frame, kTimeoutMs));
  EXPECT_EQ(frame.sequence, 2u);  // the driver's counter: two frames lost
  EXPECT_EQ(source.corrupt_frames(), 2u);
}

TEST(V4l2Source, NotACaptureDevice) {
  FakeV4l2Device device;
  FakeV4l2Node& n = device.add_node("/dev/video1");
  n.card = "uvcvideo metadata";
  n.caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
  V4l2Source source(device, config_for("/dev/video1"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "v4l2:/dev/video1")) << s.message();
  EXPECT_TRUE(contains(s, "is not a video capture device")) << s.message();
  EXPECT_TRUE(contains(s, "metadata-capture")) << s.message();
  expect_released(device, n);
}

TEST(V4l2Source, NoStreamingIsAnError) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
  V4l2Source source(device, config_for("/dev/video0"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "streaming")) << s.message();
  expect_released(device, n);
}

TEST(V4l2Source, NoSuchDeviceNamesIt) {
  FakeV4l2Device device;
  add_webcam(device, "/dev/video0");
  V4l2Source source(device, config_for("/dev/video7"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "cannot open /dev/video7")) << s.message();
  EXPECT_TRUE(contains(s, "No such file or directory")) << s.message();
  EXPECT_EQ(device.open_fds(), 0);
}

TEST(V4l2Source, PermissionDeniedSuggestsTheVideoGroup) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.open_errno = EACCES;
  V4l2Source source(device, config_for("/dev/video0"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "'video' group")) << s.message();
}

TEST(V4l2Source, TooFewBuffersIsAnErrorAndUnwinds) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.max_buffers = 2;
  V4l2Source source(device, config_for("/dev/video0"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "granted 2 buffers")) << s.message();
  expect_released(device, n);
}

TEST(V4l2Source, FailedStreamonUnwindsEverything) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  n.fail_streamon_errno = EIO;
  V4l2Source source(device, config_for("/dev/video0"));
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "VIDIOC_STREAMON")) << s.message();
  expect_released(device, n);
  EXPECT_EQ(n.buffers_allocated, 0u);
  // The device is usable again afterwards.
  n.fail_streamon_errno = 0;
  EXPECT_TRUE(source.start());
}

TEST(V4l2Source, RestartsAfterStop) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device);
  V4l2Source source(device, config_for("/dev/video0"));
  CapturedFrame frame;
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(source.start()) << round;
    ASSERT_TRUE(source.next(&frame, kTimeoutMs));
    source.stop();
    expect_released(device, n);
  }
}

TEST(V4l2Source, FactoryUsesTheSeam) {
  FakeV4l2Device device;
  FakeV4l2Node& n = add_webcam(device, "/dev/video3");
  SourceOptions options;
  options.v4l2 = &device;
  options.fit = FitMode::kCentreCrop;
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("v4l2:/dev/video3:128x96@30", 32, 32, &source, options));
  ASSERT_TRUE(source->start());
  EXPECT_EQ(n.width, 128u);
  CapturedFrame frame;
  ASSERT_TRUE(source->next(&frame, kTimeoutMs));
  EXPECT_EQ(frame.image.width, 32);
  EXPECT_EQ(frame.image.height, 32);
  EXPECT_NE(std::string(source->describe()).find("crop"), std::string::npos) << source->describe();
  // 128x96 cropped to its centre 96x96, then a third: source x = 16 + 3 x.
  EXPECT_EQ(frame.source.source_width, 128);
  EXPECT_EQ(frame.source.source_height, 96);
  EXPECT_FLOAT_EQ(frame.source.x0, 16.0f);
  EXPECT_FLOAT_EQ(frame.source.y0, 0.0f);
  EXPECT_FLOAT_EQ(frame.source.to_source_x, 3.0f);
  EXPECT_FLOAT_EQ(frame.source.to_source_y, 3.0f);
}

// The real kernel: this machine has no camera, so /dev/video0 cannot be opened.
TEST(V4l2SourceOnLinux, MissingDeviceNamesIt) {
  struct stat st;
  if (::stat("/dev/video0", &st) == 0) GTEST_SKIP() << "/dev/video0 exists here";
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("v4l2:/dev/video0", 480, 360, &source));
  Status s = source->start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "v4l2:/dev/video0: cannot open /dev/video0")) << s.message();
}

}  // namespace
}  // namespace xfeat::capture
