#include "runtime/postprocess/peak_candidates.h"

#include <algorithm>
#include <cassert>

#if defined(XFEAT_POSTPROCESS_NEON)
#include "runtime/postprocess/arm/peak_scan_neon.h"
#endif

namespace xfeat {

namespace {

// heat == max over the clipped 5x5 window is the same as heat >= every pixel in it. Only the
// few pixels above the threshold get here, so no separable max plane is needed.
bool is_window_maximum(const float* heat, int w, int h, int x, int y) {
  const float centre = heat[y * w + x];
  const int y0 = std::max(y - kNmsRadius, 0), y1 = std::min(y + kNmsRadius, h - 1);
  const int x0 = std::max(x - kNmsRadius, 0), x1 = std::min(x + kNmsRadius, w - 1);
  for (int yy = y0; yy <= y1; ++yy) {
    const float* row = heat + yy * w;
    for (int xx = x0; xx <= x1; ++xx) {
      if (!(row[xx] <= centre)) return false;  // a NaN neighbour poisons max_pool2d too
    }
  }
  return true;
}

// The first x' >= x with row[x'] > threshold, else w. Most pixels of a softmax heatmap are below
// the threshold: on aarch64 the NEON scan skips them 16 at a time first.
int next_above(const float* row, int x, int w, float threshold) {
#if defined(XFEAT_POSTPROCESS_NEON)
  x = skip_blocks_below__neon(row, x, w, threshold);
#endif
  while (x < w && !(row[x] > threshold)) ++x;  // NaN is not above: skipped, as a NaN pixel
  return x;
}

}  // namespace

PeakCandidates find_peak_candidates(const float* heat, int w, int h, float threshold, int y_begin, int y_end,
                                    int* pixel_index, int capacity) {
  assert(heat && w > 0 && h > 0 && capacity >= 0 && 0 <= y_begin && y_begin <= y_end && y_end <= h);
  PeakCandidates result;
  for (int y = y_begin; y < y_end; ++y) {
    const float* row = heat + y * w;
    for (int x = next_above(row, 0, w, threshold); x < w; x = next_above(row, x + 1, w, threshold)) {
      if (!is_window_maximum(heat, w, h, x, y)) continue;
      if (result.stored < capacity) pixel_index[result.stored++] = y * w + x;
      ++result.found;
    }
  }
  return result;
}

}  // namespace xfeat
