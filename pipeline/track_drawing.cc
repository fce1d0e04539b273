#include "pipeline/track_drawing.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "platform/io/image_file.h"

namespace xfeat {
namespace {

constexpr uint8_t kInlier[3] = {40, 230, 60};
constexpr uint8_t kOutlier[3] = {235, 50, 40};
constexpr uint8_t kTrail[3] = {250, 200, 40};

}  // namespace

void TrackDrawing::blend(int x, int y, const uint8_t rgb[3], float coverage) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_ || !(coverage > 0)) return;
  const float a = std::min(coverage, 1.0f);
  uint8_t* p = &rgb_[3 * (static_cast<size_t>(y) * w_ + x)];
  for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(p[c] + a * (rgb[c] - p[c])));
}

// A disc of radius 1.5 px about (x, y), its edge ramped over one pixel.
void TrackDrawing::dot(float x, float y, const uint8_t rgb[3]) {
  for (int py = static_cast<int>(std::floor(y)) - 2; py <= static_cast<int>(std::floor(y)) + 3; ++py)
    for (int px = static_cast<int>(std::floor(x)) - 2; px <= static_cast<int>(std::floor(x)) + 3; ++px)
      blend(px, py, rgb, 2.0f - std::hypot(px - x, py - y));
}

// Xiaolin Wu's line between sub-pixel endpoints: one step per pixel along the major axis, each
// step's intensity split between the two pixels the line passes between.
void TrackDrawing::line(float x0, float y0, float x1, float y1, const uint8_t rgb[3]) {
  const bool steep = std::fabs(y1 - y0) > std::fabs(x1 - x0);
  if (steep) std::swap(x0, y0), std::swap(x1, y1);
  if (x0 > x1) std::swap(x0, x1), std::swap(y0, y1);
  const float gradient = x1 - x0 > 1e-6f ? (y1 - y0) / (x1 - x0) : 0.0f;
  const auto plot = [&](int major, int minor, float coverage) {
    steep ? blend(minor, major, rgb, coverage) : blend(major, minor, rgb, coverage);
  };
  // Segments are one frame of motion; a long one (a jump) is bounded by the frame.
  const float first = std::max(std::ceil(x0), -1.0f), last = std::min(std::floor(x1), static_cast<float>(w_ + h_));
  for (float x = first; x <= last; ++x) {
    const float y = y0 + gradient * (x - x0), floor_y = std::floor(y);
    const int major = static_cast<int>(x), minor = static_cast<int>(floor_y);
    plot(major, minor, 1.0f - (y - floor_y));
    plot(major, minor + 1, y - floor_y);
  }
}

const std::vector<uint8_t>& TrackDrawing::draw(const image::GrayView& frame, const TrackFrame& tracks) {
  w_ = frame.width;
  h_ = frame.height;
  rgb_.resize(static_cast<size_t>(w_) * h_ * 3);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const uint8_t v = frame.data[static_cast<size_t>(y) * frame.stride_bytes + x];
      uint8_t* p = &rgb_[3 * (static_cast<size_t>(y) * w_ + x)];
      p[0] = p[1] = p[2] = static_cast<uint8_t>(v * 3 / 4);  // dimmed, so the tracks stand out
    }

  for (int i = 0; i < tracks.count; ++i) {
    const TrackedPoint& t = tracks.points[i];
    Trail& trail = trails_[t.track_id];
    if (trail.length == 0) {
      trail.x[0] = t.prev_x, trail.y[0] = t.prev_y, trail.length = 1;
    }
    if (trail.length == kTrailLength) {
      for (int k = 1; k < kTrailLength; ++k) trail.x[k - 1] = trail.x[k], trail.y[k - 1] = trail.y[k];
      --trail.length;
    }
    trail.x[trail.length] = t.x, trail.y[trail.length] = t.y, ++trail.length;
    trail.last_frame = tracks.frame;
    for (int k = 1; k < trail.length; ++k) line(trail.x[k - 1], trail.y[k - 1], trail.x[k], trail.y[k], kTrail);
    dot(t.x, t.y, t.inlier ? kInlier : kOutlier);
  }
  // Forget tracks that were not matched this frame: their ids never come back.
  for (auto it = trails_.begin(); it != trails_.end();)
    it = it->second.last_frame == tracks.frame ? std::next(it) : trails_.erase(it);

  return rgb_;
}

Status TrackDrawing::draw_and_write(const image::GrayView& frame, const TrackFrame& tracks, const std::string& path) {
  draw(frame, tracks);
  return io::write_png_rgb(path, rgb_.data(), w_, h_);
}

}  // namespace xfeat
