// `raw:FILE:WxH:FORMAT`: headerless frames of one size and pixel format back to back, from a file,
// a FIFO or stdin (`-`), so any program can feed xfeat:
//
//   ffmpeg -i clip.mp4 -f rawvideo -pix_fmt gray -s 480x360 - | xfeat track --source raw:-:480x360:GREY
//   gst-launch-1.0 ... ! video/x-raw,format=YUY2,width=640,height=480 ! fdsink | ... raw:-:640x480:YUYV
//
// Frames are tightly packed (no row padding): GREY w*h bytes, YUYV/UYVY 2*w*h, NV12 w*h*3/2.
// End of input exactly at a frame boundary is the end of the stream; end of input inside a frame
// is an error saying how many bytes of which frame arrived. Reads use read(2) into a buffer
// allocated by start(), so steady state does not allocate.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "platform/capture/frame_converter.h"
#include "xfeat/frame_fit.h"
#include "xfeat/frame_source.h"
#include "platform/capture/pixel_format.h"

namespace xfeat::capture {

class RawStreamSource final : public FrameSource {
 public:
  // The name that reads standard input.
  static constexpr const char* kStdin = "-";

  RawStreamSource(std::string path, int width, int height, PixelFormat format, int frame_w, int frame_h,
                  FitMode fit);
  ~RawStreamSource() override;
  RawStreamSource(const RawStreamSource&) = delete;
  RawStreamSource& operator=(const RawStreamSource&) = delete;

  Status start() override;
  Status next(CapturedFrame* out, int timeout_ms) override;
  void stop() override;
  const char* describe() const override { return description_.c_str(); }
  int frame_width() const override { return frame_w_; }
  int frame_height() const override { return frame_h_; }

 private:
  const std::string path_;
  const int width_, height_;
  const PixelFormat format_;
  const int frame_w_, frame_h_;
  const FitMode fit_;
  std::string name_;  // "raw:PATH"

  int fd_ = -1;
  bool owns_fd_ = false;  // stdin is borrowed, never closed
  bool ended_ = false;
  Status failure_;
  uint64_t frames_read_ = 0;
  FrameLayout layout_;
  std::vector<uint8_t> raw_;  // one input frame
  size_t raw_filled_ = 0;     // bytes of the current frame read so far (kept across a timeout)
  image::GrayImage frame_;
  FrameConverter converter_;
  std::string description_;
};

}  // namespace xfeat::capture
