// The source taps of a bilinear resize (align_corners=False), shared by the generic specification
// (generic/f32_resize_bilinear_scaled.cc, which documents the rule) and its SIMD variants, so every
// kernel reads the same two indices with the same weights. Host and device code: no intrinsics.
//
// src = ratio * (dst + 0.5) - 0.5 is exact in double before its one rounding (a float ratio times a
// half-integer below 2^24 needs under 53 bits), so fusing it into one fma or not gives the same taps.
#pragma once

#include <algorithm>

namespace xfeat::kernels {

// The contract of every resize kernel, asserted at its top: a non-empty c x in_h x in_w source, a
// non-empty c x out_h x out_w destination (not overlapping it) and positive ratios.
inline bool resize_bilinear_args_valid(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                       float ratio_y, float ratio_x, const float* out) {
  return c > 0 && in_h > 0 && in_w > 0 && out_h > 0 && out_w > 0 && ratio_y > 0.0f && ratio_x > 0.0f &&
         in != nullptr && out != nullptr;
}

// Where one output coordinate reads: two source indices and their weights.
struct ResizeTap {
  int i0, i1;
  float l0, l1;
};

inline ResizeTap resize_bilinear_tap(int dst, int in_size, float ratio) {
  double src = static_cast<double>(ratio) * (dst + 0.5) - 0.5;
  if (src < 0.0) src = 0.0;
  ResizeTap tap;
  tap.i0 = std::min(static_cast<int>(src), in_size - 1);
  tap.i1 = std::min(tap.i0 + 1, in_size - 1);
  tap.l1 = static_cast<float>(src - tap.i0);
  tap.l0 = 1.0f - tap.l1;
  return tap;
}

}  // namespace xfeat::kernels
