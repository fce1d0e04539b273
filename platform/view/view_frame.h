// One tracked frame as the live view sees it: the grey frame the tracker ran on, its tracks (source
// pixels), and the figures the page shows. Storage is reserved at construction; filling one copies.
#pragma once

#include <cstdint>
#include <memory>

#include "xfeat/frame_fit.h"
#include "xfeat/gray_image.h"
#include "xfeat/track_frame.h"

namespace xfeat::view {

// What the tracking thread knows about a frame besides pixels and tracks.
struct FrameFacts {
  capture::SourceGeometry source;  // frame pixels -> the source pixels the tracks are in
  float extract_ms = 0;            // time in the pipeline's track() (extraction and matching)
  uint64_t frames_tracked = 0;     // frames tracked so far, this one included
  uint64_t points_tracked = 0;     // tracked points so far, over all frames
  uint64_t track_ids = 0;          // track ids handed out so far
  bool reference_mode = false;     // tracks are matches to a reference frame (homography too)
};

struct ViewFrame {
  ViewFrame(int max_width, int max_height, int capacity)
      : pixels(new uint8_t[static_cast<size_t>(max_width) * max_height]), tracks(capacity) {}

  image::GrayView image() const { return image::GrayView{pixels.get(), width, height, width}; }

  std::unique_ptr<uint8_t[]> pixels;  // width x height, stride = width
  int width = 0, height = 0;
  TrackFrame tracks;
  FrameFacts facts;
  int64_t published_us = 0;  // monotonic time of publish()
};

}  // namespace xfeat::view
