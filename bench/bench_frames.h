// What the `xfeat bench` parts share about their frames and timings.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cli/image_frame.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::cli {

// `src` moved by (dx, dy) pixels, edges replicated: a camera panning over the bench frame.
inline image::GrayImage shifted_frame(const image::GrayImage& src, int dx, int dy) {
  image::GrayImage out = src;
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x) {
      const int sx = std::clamp(x - dx, 0, src.width - 1), sy = std::clamp(y - dy, 0, src.height - 1);
      out.pixels[static_cast<size_t>(y) * src.width + x] = src.pixels[static_cast<size_t>(sy) * src.width + sx];
    }
  return out;
}

// The second frame of a pair bench: the image at `path` fitted to w x h, or (path empty) `frame`
// moved by (5, 3) pixels. `name` says which, for the report.
inline Status partner_frame(const image::GrayImage& frame, const std::string& path, int w, int h,
                            image::GrayImage* out, std::string* name) {
  *name = path;
  if (path.empty()) {
    *out = shifted_frame(frame, 5, 3);
    *name = "shifted copy";
    return Status::ok();
  }
  ImageFrame loaded;
  Status s = load_image_frame(path, w, h, &loaded);
  if (s) *out = std::move(loaded.frame);
  return s;
}

// The p-quantile (0..1) of v, nearest rank: percentile(v, 0.5) is the median.
inline double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace xfeat::cli
