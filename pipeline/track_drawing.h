// Pictures of what the tracker did: each frame in grey with every tracked point's recent path
// (green: inlier, red: rejected by the geometric check), written as PNG by `xfeat track --draw`.
// Paths and points are drawn anti-aliased from their sub-pixel positions, so a motion of a
// fraction of a pixel shows as a shift of intensity.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat {

class TrackDrawing {
 public:
  static constexpr int kTrailLength = 12;  // positions remembered per track

  // `points` are in the frame's pixels. Draws into an RGB copy of `frame` (interleaved, rows of
  // 3 * width bytes; valid until the next call) and returns it.
  const std::vector<uint8_t>& draw(const image::GrayView& frame, const TrackFrame& tracks);
  // draw(), written to `path` as PNG.
  Status draw_and_write(const image::GrayView& frame, const TrackFrame& tracks, const std::string& path);

 private:
  struct Trail {
    float x[kTrailLength], y[kTrailLength];
    int length = 0;
    uint64_t last_frame = 0;
  };
  void blend(int x, int y, const uint8_t rgb[3], float coverage);
  void line(float x0, float y0, float x1, float y1, const uint8_t rgb[3]);
  void dot(float x, float y, const uint8_t rgb[3]);

  int w_ = 0, h_ = 0;
  std::vector<uint8_t> rgb_;
  std::unordered_map<TrackId, Trail> trails_;   // debugging output: allocation here is fine
};

}  // namespace xfeat
