// Frames from a V4L2 capture device (USB webcams via uvcvideo, the Pi's legacy bcm2835-v4l2
// camera, any single-planar capture node), through the kernel UAPI only:
//
//   start: open -> QUERYCAP (capture + streaming) -> ENUM_FMT/ENUM_FRAMESIZES -> S_FMT
//          -> S_PARM (frame rate, where supported) -> REQBUFS (>= 3 mmap buffers) -> QUERYBUF
//          + mmap -> QBUF all -> STREAMON. Any failure unwinds what was done.
//   next:  poll (timeout) -> DQBUF -> grey + fit to the graph size -> QBUF.
//
// The device is opened non-blocking: EAGAIN from DQBUF means "poll again", EINTR means "retry".
// ENODEV (camera unplugged) is a final error; a poll timeout is an error that may be retried.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "platform/capture/frame_converter.h"
#include "xfeat/frame_fit.h"
#include "xfeat/frame_source.h"
#include "platform/capture/pixel_format.h"
#include "platform/capture/v4l2_device.h"

namespace xfeat::capture {

struct V4l2SourceConfig {
  std::string path = "/dev/video0";
  int capture_w = 0, capture_h = 0;  // 0: choose from the device's sizes (v4l2_format_choice.h)
  int fps = 0;                       // 0: the driver's default rate
  int frame_w = 0, frame_h = 0;      // the graph's frame size
  FitMode fit = FitMode::kResize;
  int buffer_count = 4;              // asked of the driver; fewer than kMinBuffers granted is an error
};

class V4l2Source final : public FrameSource {
 public:
  // One buffer being filled, one being converted, one spare, or the driver drops frames.
  static constexpr int kMinBuffers = 3;

  V4l2Source(V4l2Device& device, V4l2SourceConfig config);
  ~V4l2Source() override;
  V4l2Source(const V4l2Source&) = delete;
  V4l2Source& operator=(const V4l2Source&) = delete;

  Status start() override;
  Status next(CapturedFrame* out, int timeout_ms) override;
  void stop() override;
  const char* describe() const override { return description_.c_str(); }
  int frame_width() const override { return config_.frame_w; }
  int frame_height() const override { return config_.frame_h; }

  // What was negotiated (valid after a successful start()).
  const FrameLayout& capture_layout() const { return layout_; }
  int buffer_count() const { return static_cast<int>(buffers_.size()); }
  // Frames the driver flagged as corrupt (V4L2_BUF_FLAG_ERROR) and that were skipped.
  uint64_t corrupt_frames() const { return corrupt_frames_; }

 private:
  struct MappedBuffer {
    void* data = nullptr;
    size_t length = 0;
  };

  Status open_device();
  Status negotiate_format();
  void negotiate_frame_rate();
  Status map_buffers();
  Status start_streaming();
  Status requeue(uint32_t index);
  Status error(const char* format, ...) const __attribute__((format(printf, 2, 3)));

  V4l2Device& device_;
  V4l2SourceConfig config_;
  const std::string name_;  // "v4l2:/dev/videoN", the prefix of every message

  int fd_ = -1;
  bool buffers_requested_ = false;
  bool streaming_ = false;
  std::vector<MappedBuffer> buffers_;
  std::string card_, driver_;
  FrameLayout layout_;
  double fps_ = 0;          // as the driver reports it; 0 when unknown
  bool fps_settable_ = false;
  FrameConverter converter_;
  image::GrayImage frame_;  // the frame handed out by next()
  Status failure_;          // sticky once the device is gone
  uint64_t corrupt_frames_ = 0;
  std::string description_;
};

}  // namespace xfeat::capture
