// A source of grey frames at the graph's size: image files, raw video from a pipe, a V4L2 camera
// or a libcamera camera. open_frame_source() (open_frame_source.h) makes one from a URI.
//
//   std::unique_ptr<FrameSource> source;
//   Status s = open_frame_source("v4l2:/dev/video0", 480, 360, &source);
//   if (s) s = source->start();
//   CapturedFrame frame;
//   while (s && (s = source->next(&frame, 2000)) && !frame.end_of_stream) use(frame.image);
//   source->stop();
//
// End of stream is not an error: next() returns ok with frame.end_of_stream set (a directory or
// file has no more frames). Errors (device removed, timeout, unreadable file) are a failed Status
// whose message names the source; after one, call stop().
#pragma once

#include <cstdint>

#include "xfeat/frame_fit.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::capture {

struct CapturedFrame {
  // frame_width() x frame_height() grey pixels, borrowed from the source (or CaptureThread ring):
  // valid until the next call to next() or stop() (or until release()).
  image::GrayView image;
  // Capture time in microseconds, in the source's clock: the driver's CLOCK_MONOTONIC buffer
  // timestamp for cameras, the file name's time for TUM-style image names, else the monotonic
  // time the frame was read. Only differences within one stream are meaningful.
  int64_t t_capture_us = 0;
  // Frame counter of the source. Cameras use the driver's counter, which skips frames the
  // driver dropped, so a gap means lost frames.
  uint64_t sequence = 0;
  // Where `image` lies in the picture the camera or file delivered: source_x = source.x0 + x *
  // source.to_source_x. Results go out in source pixels.
  SourceGeometry source;
  // Set (with an ok Status) when the source has no more frames; `image` is then empty.
  bool end_of_stream = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Opens the device or files and allocates every buffer the source needs. A failed start leaves
  // nothing open. start() after stop() starts over.
  virtual Status start() = 0;

  // Waits at most timeout_ms (negative: no limit) for the next frame. No heap allocation in
  // steady state for camera and raw sources (image files are decoded, which allocates).
  virtual Status next(CapturedFrame* out, int timeout_ms) = 0;

  // Releases everything start() acquired. Safe to call twice or without start().
  virtual void stop() = 0;

  // One line for logs, e.g. "v4l2:/dev/video0 (uvcvideo, HD Webcam) 640x480 YUYV 30 fps -> 480x360
  // resize". Before start(): the URI. Valid until the next start()/stop().
  virtual const char* describe() const = 0;

  // Size of every frame next() returns (the graph's frame size).
  virtual int frame_width() const = 0;
  virtual int frame_height() const = 0;
};

}  // namespace xfeat::capture
