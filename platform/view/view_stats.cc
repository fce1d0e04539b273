#include "platform/view/view_stats.h"

#include <algorithm>
#include <cstdio>

namespace xfeat::view {

void ViewStats::add(const ViewFrame& frame) {
  window_[next_] = Sample{frame.published_us, frame.facts.frames_tracked};
  next_ = (next_ + 1) % kFpsWindow;
  samples_ = std::min(samples_ + 1, kFpsWindow);
  frame_ = frame.tracks.frame;
  extract_ms_ = frame.facts.extract_ms;
  latency_ms_ = frame.tracks.latency_ms;
  tracks_ = frame.tracks.count;
  width_ = frame.width;
  height_ = frame.height;
  facts_ = frame.facts;
}

size_t ViewStats::format_json(const ViewCounters& c, char* buf, size_t cap) const {
  double fps = 0;
  if (samples_ >= 2) {
    const Sample& newest = window_[(next_ + kFpsWindow - 1) % kFpsWindow];
    const Sample& oldest = window_[samples_ < kFpsWindow ? 0 : next_];
    const double seconds = (newest.published_us - oldest.published_us) * 1e-6;
    if (seconds > 0) fps = (newest.frames_tracked - oldest.frames_tracked) / seconds;
  }
  const double mean_length = facts_.track_ids ? double(facts_.points_tracked) / facts_.track_ids : 0.0;
  const double jpeg_ms = c.view_frames ? c.jpeg_seconds * 1e3 / c.view_frames : 0.0;
  const unsigned long long jpeg_bytes = c.view_frames ? c.jpeg_bytes / c.view_frames : 0;
  const double publish_us = c.published ? c.publish_seconds * 1e6 / c.published : 0.0;
  const capture::SourceGeometry& g = facts_.source;
  const int n = std::snprintf(
      buf, cap,
      "{\"frame\":%llu,\"fps\":%.2f,\"extract_ms\":%.2f,\"latency_ms\":%.2f,\"tracks\":%d,"
      "\"mean_track_length\":%.2f,\"frames_tracked\":%llu,\"view_frames\":%llu,\"view_lost\":%llu,"
      "\"viewers\":%d,\"jpeg_ms\":%.2f,\"jpeg_bytes\":%llu,\"publish_us\":%.1f,\"width\":%d,\"height\":%d,"
      "\"source\":{\"x0\":%.4f,\"y0\":%.4f,\"sx\":%.6f,\"sy\":%.6f},\"reference_mode\":%s}",
      static_cast<unsigned long long>(frame_), fps, extract_ms_, latency_ms_, tracks_, mean_length,
      static_cast<unsigned long long>(facts_.frames_tracked), static_cast<unsigned long long>(c.view_frames),
      static_cast<unsigned long long>(c.frames_lost), c.viewers, jpeg_ms, jpeg_bytes, publish_us, width_, height_,
      g.x0, g.y0, g.to_source_x, g.to_source_y, facts_.reference_mode ? "true" : "false");
  return n > 0 && static_cast<size_t>(n) < cap ? static_cast<size_t>(n) : 0;
}

}  // namespace xfeat::view
