// Pictures of what the tracker did: each frame in grey with every tracked point's recent path
// (green: inlier, red: rejected by the geometric check), written as PNG by `xfeat track --draw`.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "runtime/image/gray_image.h"
#include "runtime/status.h"
#include "runtime/track/track_frame.h"

namespace xfeat {

class TrackDrawing {
 public:
  static constexpr int kTrailLength = 12;  // positions remembered per track

  // `points` are in the frame's pixels. Draws into an RGB copy of `frame` and writes it to `path`.
  Status draw_and_write(const image::GrayView& frame, const TrackFrame& tracks, const std::string& path);

 private:
  struct Trail {
    float x[kTrailLength], y[kTrailLength];
    int length = 0;
    uint64_t last_frame = 0;
  };
  void line(int x0, int y0, int x1, int y1, const uint8_t rgb[3]);
  void dot(int x, int y, const uint8_t rgb[3]);

  int w_ = 0, h_ = 0;
  std::vector<uint8_t> rgb_;
  std::unordered_map<uint32_t, Trail> trails_;  // debugging output: allocation here is fine
};

}  // namespace xfeat
