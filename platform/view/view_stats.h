// The live figures of the view's panel, kept on the server thread from the frames it takes:
// tracking FPS over the last seconds (from the tracker's own frame counter, so frames the view
// never saw still count), extraction and end-to-end latency, tracks per frame, mean track length,
// and the view's own counters. format_stats_json() writes them as one JSON object (the /stats
// route and the "stats" events of /tracks):
//
//   {"frame":812,"fps":14.93,"extract_ms":52.10,"latency_ms":60.42,"tracks":1688,
//    "mean_track_length":7.31,"frames_tracked":813,"view_frames":270,"view_lost":12,"viewers":2,
//    "jpeg_ms":1.21,"jpeg_bytes":27811,"publish_us":38.2,"width":480,"height":360,
//    "source":{"x0":0,"y0":0,"sx":1.3333,"sy":1.3333},"reference_mode":false}
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/view/view_frame.h"

namespace xfeat::view {

// The view server's counters, for the panel and the command's summary.
struct ViewCounters {
  uint64_t view_frames = 0;      // frames encoded and offered to the streams
  uint64_t frames_sent = 0;      // MJPEG parts and track events handed to clients, over all clients
  uint64_t frames_lost = 0;      // ... not handed over because that client had not taken the last one
  uint64_t viewers_served = 0;   // stream connections accepted, over the run
  uint64_t refused = 0;          // connections refused: all slots taken (503) or bad requests
  int viewers = 0;               // stream connections now
  double jpeg_seconds = 0;       // time spent encoding JPEGs (server thread)
  uint64_t jpeg_bytes = 0;       // their total size
  double publish_seconds = 0;    // time publish() took on the tracking thread
  uint64_t published = 0;        // frames published by the tracker
};

class ViewStats {
 public:
  // A frame the server took from the feed.
  void add(const ViewFrame& frame);
  bool empty() const { return samples_ == 0; }

  // One JSON object, NUL-terminated, into buf[0, cap); returns its length, 0 if it does not fit.
  size_t format_json(const ViewCounters& counters, char* buf, size_t cap) const;

 private:
  struct Sample {
    int64_t published_us;
    uint64_t frames_tracked;
  };
  static constexpr int kFpsWindow = 32;  // samples (about 3 s at the default view rate)
  Sample window_[kFpsWindow] = {};
  int next_ = 0;
  int samples_ = 0;
  // The latest frame's figures.
  uint64_t frame_ = 0;
  float extract_ms_ = 0, latency_ms_ = 0;
  int tracks_ = 0;
  int width_ = 0, height_ = 0;
  FrameFacts facts_;
};

}  // namespace xfeat::view
