// Bilinear resize, F.interpolate(mode="bilinear", align_corners=False) with an output size. The
// specification for every optimised resize_bilinear kernel.
//
// Layout: in is c x in_h x in_w, out is c x out_h x out_w. Follows ATen's CPU upsample_bilinear2d
// (UpSample.h compute_source_index_and_lambda):
//   scale = float(in) / out                       (float)
//   src   = max(double(scale) * (dst + 0.5) - 0.5, 0)   (double: ATen's acc_type)
//   i0 = int(src), i1 = min(i0 + 1, in - 1), l1 = float(src - i0), l0 = 1 - l1
//   out = l0_y * (l0_x * x00 + l1_x * x01) + l1_y * (l0_x * x10 + l1_x * x11)   (float)
// Computing src in float instead moves 360->352 rows by up to 6e-5. ATen's AVX2 build fuses
// multiply-adds and, for one channel, accumulates in double; those differ from this by ~1 ulp.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>

namespace xfeat::kernels {
namespace {

// Where one output coordinate reads: two source indices and their weights.
struct SourceTap {
  int i0, i1;
  float l0, l1;
};

SourceTap source_tap(int dst, int in_size, float scale) {
  double src = static_cast<double>(scale) * (dst + 0.5) - 0.5;
  if (src < 0.0) src = 0.0;
  SourceTap tap;
  tap.i0 = std::min(static_cast<int>(src), in_size - 1);
  tap.i1 = std::min(tap.i0 + 1, in_size - 1);
  tap.l1 = static_cast<float>(src - tap.i0);
  tap.l0 = 1.0f - tap.l1;
  return tap;
}

// Column taps are computed once per chunk of columns and reused for every row and channel;
// a fixed chunk keeps the table on the stack whatever the width.
constexpr int kColumnChunk = 64;

}  // namespace

void f32_resize_bilinear__generic(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                  float* out) {
  assert(c > 0 && in_h > 0 && in_w > 0 && out_h > 0 && out_w > 0);
  assert(in != nullptr && out != nullptr);
  const float scale_y = static_cast<float>(in_h) / out_h;
  const float scale_x = static_cast<float>(in_w) / out_w;
  const size_t in_plane = static_cast<size_t>(in_h) * in_w;
  const size_t out_plane = static_cast<size_t>(out_h) * out_w;

  SourceTap columns[kColumnChunk];
  for (int x_begin = 0; x_begin < out_w; x_begin += kColumnChunk) {
    const int x_count = std::min(kColumnChunk, out_w - x_begin);
    for (int i = 0; i < x_count; ++i) columns[i] = source_tap(x_begin + i, in_w, scale_x);
    for (int y = 0; y < out_h; ++y) {
      const SourceTap row = source_tap(y, in_h, scale_y);
      for (int ch = 0; ch < c; ++ch) {
        const float* row0 = in + ch * in_plane + static_cast<size_t>(row.i0) * in_w;
        const float* row1 = in + ch * in_plane + static_cast<size_t>(row.i1) * in_w;
        float* dst = out + ch * out_plane + static_cast<size_t>(y) * out_w + x_begin;
        for (int i = 0; i < x_count; ++i) {
          const SourceTap& col = columns[i];
          const float top = col.l0 * row0[col.i0] + col.l1 * row0[col.i1];
          const float bottom = col.l0 * row1[col.i0] + col.l1 * row1[col.i1];
          dst[i] = row.l0 * top + row.l1 * bottom;
        }
      }
    }
  }
}

}  // namespace xfeat::kernels
