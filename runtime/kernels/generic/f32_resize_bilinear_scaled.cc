// Bilinear resize with an explicit source-per-destination ratio: F.interpolate(mode="bilinear",
// align_corners=False) given a scale_factor s, which ATen turns into ratio = float(1.0 / s)
// (UpSample.h compute_scales_value) instead of in/out, with the output size floor(in * s). The
// size-given resize (f32_resize_bilinear) is the special case ratio = float(in) / out. The
// specification for every optimised resize kernel.
//
// Layout: in is c x in_h x in_w, out is c x out_h x out_w. Per output coordinate, as ATen's CPU
// upsample_bilinear2d (UpSample.h compute_source_index_and_lambda):
//   src = max(double(ratio) * (dst + 0.5) - 0.5, 0)   (double: ATen's acc_type)
//   i0 = min(int(src), in - 1), i1 = min(i0 + 1, in - 1), l1 = float(src - i0), l0 = 1 - l1
//   out = l0_y * (l0_x * x00 + l1_x * x01) + l1_y * (l0_x * x10 + l1_x * x11)   (float)
// A ratio with ratio * out > in (an upscale by a factor that is not out/in) reads the last
// row/column for the final outputs, as ATen does: i0 clamps, and i1 = i0 there.
#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/resize_bilinear_taps.h"

#include <algorithm>
#include <cassert>

namespace xfeat::kernels {
namespace {

// Column taps are computed once per chunk of columns and reused for every row and channel;
// a fixed chunk keeps the table on the stack whatever the width.
constexpr int kColumnChunk = 64;

}  // namespace

void f32_resize_bilinear_scaled__generic(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                         float ratio_y, float ratio_x, float* out, int row_begin, int row_end) {
  assert(resize_bilinear_args_valid(c, in_h, in_w, in, out_h, out_w, ratio_y, ratio_x, out));
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  const size_t in_plane = static_cast<size_t>(in_h) * in_w;
  const size_t out_plane = static_cast<size_t>(out_h) * out_w;

  ResizeTap columns[kColumnChunk];
  for (int x_begin = 0; x_begin < out_w; x_begin += kColumnChunk) {
    const int x_count = std::min(kColumnChunk, out_w - x_begin);
    for (int i = 0; i < x_count; ++i) columns[i] = resize_bilinear_tap(x_begin + i, in_w, ratio_x);
    for (int y = row_begin; y < row_end; ++y) {
      const ResizeTap row = resize_bilinear_tap(y, in_h, ratio_y);
      for (int ch = 0; ch < c; ++ch) {
        const float* row0 = in + ch * in_plane + static_cast<size_t>(row.i0) * in_w;
        const float* row1 = in + ch * in_plane + static_cast<size_t>(row.i1) * in_w;
        float* dst = out + ch * out_plane + static_cast<size_t>(y) * out_w + x_begin;
        for (int i = 0; i < x_count; ++i) {
          const ResizeTap& col = columns[i];
          const float top = col.l0 * row0[col.i0] + col.l1 * row0[col.i1];
          const float bottom = col.l0 * row1[col.i0] + col.l1 * row1[col.i1];
          dst[i] = row.l0 * top + row.l1 * bottom;
        }
      }
    }
  }
}

}  // namespace xfeat::kernels
