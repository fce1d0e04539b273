#include "pipeline/track_drawing.h"

#include <cmath>
#include <cstdlib>

#include "platform/io/image_file.h"

namespace xfeat {
namespace {

constexpr uint8_t kInlier[3] = {40, 230, 60};
constexpr uint8_t kOutlier[3] = {235, 50, 40};
constexpr uint8_t kTrail[3] = {250, 200, 40};

}  // namespace

void TrackDrawing::dot(int x, int y, const uint8_t rgb[3]) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int px = x + dx, py = y + dy;
      if (px < 0 || py < 0 || px >= w_ || py >= h_) continue;
      uint8_t* p = &rgb_[3 * (static_cast<size_t>(py) * w_ + px)];
      p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
    }
}

void TrackDrawing::line(int x0, int y0, int x1, int y1, const uint8_t rgb[3]) {
  // Bresenham; segments are short (one frame of motion), so clipping per pixel is cheap enough.
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (int guard = 0; guard < 4 * (w_ + h_); ++guard) {
    if (x0 >= 0 && y0 >= 0 && x0 < w_ && y0 < h_) {
      uint8_t* p = &rgb_[3 * (static_cast<size_t>(y0) * w_ + x0)];
      p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
    }
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

Status TrackDrawing::draw_and_write(const image::GrayView& frame, const TrackFrame& tracks, const std::string& path) {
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
    for (int k = 1; k < trail.length; ++k)
      line(std::lround(trail.x[k - 1]), std::lround(trail.y[k - 1]), std::lround(trail.x[k]), std::lround(trail.y[k]),
           kTrail);
    dot(std::lround(t.x), std::lround(t.y), t.inlier ? kInlier : kOutlier);
  }
  // Forget tracks that were not matched this frame: their ids never come back.
  for (auto it = trails_.begin(); it != trails_.end();)
    it = it->second.last_frame == tracks.frame ? std::next(it) : trails_.erase(it);

  return io::write_png_rgb(path, rgb_.data(), w_, h_);
}

}  // namespace xfeat
