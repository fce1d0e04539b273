// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused. The specification for every
// optimised conv3x3s1p1 kernel.
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW, batch 1); weights OIHW.
// Loop order: a block of kOutputBlock output channels shares each input row load; every output row
// of the block accumulates in place in `out` (it stays in L1), over input channels and the three
// kernel rows that lie inside the image. Within a row the three taps run over a contiguous x range
// clipped at the borders, so the hot loop has no per-pixel branch and GCC -O3 vectorises it.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>
#include <climits>

namespace xfeat::kernels {
namespace {

// 4 output channels: enough reuse of each input load; more exceeds the vectoriser's alias checks.
constexpr int kOutputBlock = 4;

// One output row y for `block` output channels (out rows are `plane` floats apart).
template <int block>
void conv_row_block(int in_c, int h, int w, const float* __restrict in, const float* __restrict weights,
                    const float* __restrict bias, float* __restrict out, int y, float out_min, float out_max) {
  const int plane = h * w;
  const int weights_per_output = in_c * 9;
  float* __restrict row[block];
  for (int j = 0; j < block; ++j) {
    row[j] = out + j * plane + y * w;
    for (int x = 0; x < w; ++x) row[j][x] = bias[j];
  }
  // Kernel rows that read padding contribute nothing: skip them instead of testing each pixel.
  const int ky_begin = y == 0 ? 1 : 0;
  const int ky_end = y == h - 1 ? 2 : 3;
  for (int ic = 0; ic < in_c; ++ic) {
    for (int ky = ky_begin; ky < ky_end; ++ky) {
      const float* __restrict src = in + (ic * h + y + ky - 1) * w;
      float left[block], center[block], right[block];
      for (int j = 0; j < block; ++j) {
        const float* k = weights + j * weights_per_output + ic * 9 + ky * 3;
        left[j] = k[0];
        center[j] = k[1];
        right[j] = k[2];
      }
      // x = 0: the left tap reads padding.
      for (int j = 0; j < block; ++j) row[j][0] += center[j] * src[0] + (w > 1 ? right[j] * src[1] : 0.0f);
      for (int x = 1; x < w - 1; ++x) {
        for (int j = 0; j < block; ++j) {
          row[j][x] += left[j] * src[x - 1] + center[j] * src[x] + right[j] * src[x + 1];
        }
      }
      // x = w - 1: the right tap reads padding.
      if (w > 1) {
        for (int j = 0; j < block; ++j) row[j][w - 1] += left[j] * src[w - 2] + center[j] * src[w - 1];
      }
    }
  }
  for (int j = 0; j < block; ++j) {
    for (int x = 0; x < w; ++x) row[j][x] = std::min(std::max(row[j][x], out_min), out_max);
  }
}

}  // namespace

void f32_conv3x3s1p1__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                              const float* bias, float* out, float out_min, float out_max, int row_begin,
                              int row_end) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(0 <= row_begin && row_begin <= row_end && row_end <= h);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  // Row offsets are int: the largest XFeat tensor (4 x 352 x 480) is far below INT_MAX.
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  // out accumulates in place, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(out_c) * h * w <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  const size_t plane = static_cast<size_t>(h) * w;
  const size_t weights_per_output = static_cast<size_t>(in_c) * 9;
  int oc = 0;
  for (; oc + kOutputBlock <= out_c; oc += kOutputBlock) {
    for (int y = row_begin; y < row_end; ++y) {
      conv_row_block<kOutputBlock>(in_c, h, w, in, weights + oc * weights_per_output, bias + oc, out + oc * plane,
                                   y, out_min, out_max);
    }
  }
  for (; oc < out_c; ++oc) {
    for (int y = row_begin; y < row_end; ++y) {
      conv_row_block<1>(in_c, h, w, in, weights + oc * weights_per_output, bias + oc, out + oc * plane, y, out_min,
                        out_max);
    }
  }
}

}  // namespace xfeat::kernels
