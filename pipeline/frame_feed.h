// Frames for a tracking loop, from any source URI. Files (image directories, raw pipes) give every
// frame, in order; cameras go through a capture thread that always offers the newest frame and
// counts the ones dropped, so a slow tracker never backs up the driver.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "platform/capture/capture_thread.h"
#include "xfeat/frame_source.h"
#include "xfeat/open_frame_source.h"
#include "xfeat/status.h"

namespace xfeat {

class FrameFeed {
 public:
  // Opens `uri` for frames fitted to w x h and starts it with `options` (fit, camera buffers,
  // image limits). No frame for timeout_ms is an error (the source has stalled).
  Status open(const std::string& uri, int w, int h, const capture::SourceOptions& options = {},
              int timeout_ms = capture::kDefaultSourceTimeoutMs);
  // The next frame; end_of_stream is set at the end of a file source, and once a stop was
  // requested (platform/capture/wait_interrupt.h).
  Status next(capture::CapturedFrame* frame);
  // Gives a frame from next() back (cameras reuse its slot).
  void release(const capture::CapturedFrame& frame);
  void stop();

  bool live() const { return live_; }       // a camera: frames carry capture timestamps
  uint64_t dropped() const;                 // camera frames dropped because tracking was busy
  const char* describe() const;

 private:
  std::unique_ptr<capture::FrameSource> source_;
  std::unique_ptr<capture::CaptureThread> thread_;
  bool live_ = false;
  int timeout_ms_ = capture::kDefaultSourceTimeoutMs;
};

}  // namespace xfeat
