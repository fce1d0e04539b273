// 3x3 convolution, stride 2, zero padding 1, bias and clamp fused. The specification for every
// optimised conv3x3s2p1 kernel.
//
// Layout: in is in_c x h x w, out is out_c x ((h+1)/2) x ((w+1)/2) (CHW, batch 1); weights OIHW.
// Output (y, x) reads input rows 2y-1..2y+1 and columns 2x-1..2x+1. Same loop order as the stride 1
// kernel: a block of output channels shares each input row load, output rows accumulate in place,
// kernel rows in the padding are skipped, and the x range is clipped at the borders so the hot
// loop (every other input column) has no per-pixel branch.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>
#include <climits>

namespace xfeat::kernels {
namespace {

constexpr int kOutputBlock = 4;

// One output row y for `block` output channels.
template <int block>
void conv_row_block(int in_c, int h, int w, const float* __restrict in, const float* __restrict weights,
                    const float* __restrict bias, float* __restrict out, int y, float out_min, float out_max) {
  const int out_h = (h + 1) / 2;
  const int out_w = (w + 1) / 2;
  const int out_plane = out_h * out_w;
  const int weights_per_output = in_c * 9;
  // Columns 1 .. full_end-1 have all three taps inside the image (2x+1 <= w-1).
  const int full_end = w / 2;
  // For odd w the last output column's right tap reads padding.
  const bool last_column_clipped = out_w > full_end && out_w - 1 >= 1;

  float* __restrict row[block];
  for (int j = 0; j < block; ++j) {
    row[j] = out + j * out_plane + y * out_w;
    for (int x = 0; x < out_w; ++x) row[j][x] = bias[j];
  }
  const int ky_begin = y == 0 ? 1 : 0;
  const int ky_end = 2 * y + 1 <= h - 1 ? 3 : 2;
  for (int ic = 0; ic < in_c; ++ic) {
    for (int ky = ky_begin; ky < ky_end; ++ky) {
      const float* __restrict src = in + (ic * h + 2 * y + ky - 1) * w;
      float left[block], center[block], right[block];
      for (int j = 0; j < block; ++j) {
        const float* k = weights + j * weights_per_output + ic * 9 + ky * 3;
        left[j] = k[0];
        center[j] = k[1];
        right[j] = k[2];
      }
      // x = 0: the left tap reads padding (and the right one too when w == 1).
      for (int j = 0; j < block; ++j) row[j][0] += center[j] * src[0] + (w > 1 ? right[j] * src[1] : 0.0f);
      for (int x = 1; x < full_end; ++x) {
        for (int j = 0; j < block; ++j) {
          row[j][x] += left[j] * src[2 * x - 1] + center[j] * src[2 * x] + right[j] * src[2 * x + 1];
        }
      }
      if (last_column_clipped) {
        const int x = out_w - 1;
        for (int j = 0; j < block; ++j) row[j][x] += left[j] * src[2 * x - 1] + center[j] * src[2 * x];
      }
    }
  }
  for (int j = 0; j < block; ++j) {
    for (int x = 0; x < out_w; ++x) row[j][x] = std::min(std::max(row[j][x], out_min), out_max);
  }
}

}  // namespace

void f32_conv3x3s2p1__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                              const float* bias, float* out, float out_min, float out_max, int row_begin,
                              int row_end) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  // Row offsets are int: the largest XFeat tensor (4 x 352 x 480) is far below INT_MAX.
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  const size_t out_plane = static_cast<size_t>((h + 1) / 2) * ((w + 1) / 2);
  // out accumulates in place, so it must not overlap the input it reads.
  assert(out + out_c * out_plane <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  const int out_h = (h + 1) / 2;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  (void)out_h;
  const size_t weights_per_output = static_cast<size_t>(in_c) * 9;
  int oc = 0;
  for (; oc + kOutputBlock <= out_c; oc += kOutputBlock) {
    for (int y = row_begin; y < row_end; ++y) {
      conv_row_block<kOutputBlock>(in_c, h, w, in, weights + oc * weights_per_output, bias + oc,
                                   out + oc * out_plane, y, out_min, out_max);
    }
  }
  for (; oc < out_c; ++oc) {
    for (int y = row_begin; y < row_end; ++y) {
      conv_row_block<1>(in_c, h, w, in, weights + oc * weights_per_output, bias + oc, out + oc * out_plane, y,
                        out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
