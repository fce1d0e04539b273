// Frames for a tracking loop, from any source URI. Files (image directories, raw pipes) give every
// frame, in order; cameras go through a capture thread that always offers the newest frame and
// counts the ones dropped, so a slow tracker never backs up the driver.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "platform/capture/capture_thread.h"
#include "platform/capture/frame_source.h"
#include "runtime/status.h"

namespace xfeat {

class FrameFeed {
 public:
  // Opens `uri` for frames fitted to w x h and starts it.
  Status open(const std::string& uri, int w, int h);
  // The next frame; end_of_stream is set at the end of a file source.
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
};

}  // namespace xfeat
