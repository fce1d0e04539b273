#include "runtime/postprocess/peak_candidates.h"

#include <algorithm>
#include <cassert>
#if defined(__aarch64__)
#include <arm_neon.h>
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
// the threshold: on aarch64, 16 at a time are tested first, in assembly (GCC's code for the block
// test, and the scalar compare-and-branch per pixel, estimate 2-3x slower on the A53 model).
int next_above(const float* row, int x, int w, float threshold) {
#if defined(__aarch64__)
  if (int blocks = (w - x) / 16; blocks > 0) {
    const float* p = row + x;
    const float32x4_t t = vdupq_n_f32(threshold);
    asm volatile(
        "1:\n"
        "ldp q0, q1, [%[p]]\n ldp q2, q3, [%[p], #32]\n"
        "fcmgt v0.4s, v0.4s, %[t].4s\n fcmgt v1.4s, v1.4s, %[t].4s\n"
        "fcmgt v2.4s, v2.4s, %[t].4s\n fcmgt v3.4s, v3.4s, %[t].4s\n"
        "orr v0.16b, v0.16b, v1.16b\n orr v2.16b, v2.16b, v3.16b\n orr v0.16b, v0.16b, v2.16b\n"
        "umaxv s0, v0.4s\n fmov w9, s0\n cbnz w9, 2f\n"
        "add %[p], %[p], #64\n subs %w[blocks], %w[blocks], #1\n b.ne 1b\n"
        "2:\n"
        : [p] "+r"(p), [blocks] "+r"(blocks)
        : [t] "w"(t)
        : "cc", "memory", "x9", "v0", "v1", "v2", "v3");
    x = static_cast<int>(p - row);
  }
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
