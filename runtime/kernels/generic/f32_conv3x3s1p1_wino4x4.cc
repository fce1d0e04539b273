// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused, by Winograd F(4x4, 3x3)
// (winograd_f4x4_3x3.h): the specification of every Winograd conv3x3s1p1 kernel, and itself within
// the Winograd error bound of the direct convolution (f32_conv3x3s1p1__generic).
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW); weights WeightLayout::kWinograd4x4Blocked8
// ([ceil(out_c/8)][36][in_c][8]), bias kOutputBlocked8. Tiles cover the output in 4x4 blocks
// from the top left; the last row and column of tiles may stick out of the image (their input is
// zero padding, their extra outputs are not stored).
// Per tile: V = B^T (d B) for every input channel (into scratch, 36 x in_c floats), then per output
// channel M[p] = sum over ascending ic of U[p] V[p] at each of the 36 positions and
// Y = A^T (M A) + bias, clamped. An output pixel's result does not depend on which call computes it,
// so ranges of output channels or of tiles (the threads' splits) give bit-identical results.
#include <algorithm>
#include <cassert>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::kernels {
namespace {

using winograd::kInputTile;
using winograd::kPositions;
using winograd::kTile;

// The 6x6 input tile of channel `plane` whose top left is image pixel (y0, x0), zero outside.
void load_tile(const float* plane, int h, int w, int y0, int x0, float d[kInputTile][kInputTile]) {
  for (int r = 0; r < kInputTile; ++r)
    for (int c = 0; c < kInputTile; ++c) {
      const int y = y0 + r, x = x0 + c;
      d[r][c] = (y >= 0 && y < h && x >= 0 && x < w) ? plane[static_cast<size_t>(y) * w + x] : 0.0f;
    }
}

// v = B^T (d B): each row transformed, then each column (the NEON kernel's order).
void input_transform(const float d[kInputTile][kInputTile], float* v) {
  float t[kInputTile][kInputTile];
  for (int r = 0; r < kInputTile; ++r) winograd::input_transform_1d(d[r], t[r]);
  for (int c = 0; c < kInputTile; ++c) {
    float col[kInputTile], o[kInputTile];
    for (int r = 0; r < kInputTile; ++r) col[r] = t[r][c];
    winograd::input_transform_1d(col, o);
    for (int r = 0; r < kInputTile; ++r) v[r * kInputTile + c] = o[r];
  }
}

// y = A^T (m A): each row, then each column.
void output_transform(const float* m, float y[kTile][kTile]) {
  float t[kInputTile][kTile];
  for (int r = 0; r < kInputTile; ++r) winograd::output_transform_1d(m + r * kInputTile, t[r]);
  for (int c = 0; c < kTile; ++c) {
    float col[kInputTile], o[kTile];
    for (int r = 0; r < kInputTile; ++r) col[r] = t[r][c];
    winograd::output_transform_1d(col, o);
    for (int r = 0; r < kTile; ++r) y[r][c] = o[r];
  }
}

}  // namespace

void f32_conv3x3s1p1_wino4x4__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                      const float* bias, float* out, float out_min, float out_max, int tile_begin,
                                      int tile_end, float* scratch) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(0 <= tile_begin && tile_begin <= tile_end && tile_end <= winograd::tile_count(h, w));
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr && scratch != nullptr);
  assert(!(out_min > out_max));
  constexpr int kBlock = winograd::kBlockChannels;
  const size_t plane = static_cast<size_t>(h) * w;
  float* v = scratch;  // [in_c][36]: one tile, every input channel (scratch_floats(in_c) holds it)
  for (int t = tile_begin; t < tile_end; ++t) {
    const int ty = t / winograd::tiles_x(w), tx = t % winograd::tiles_x(w);
    for (int ic = 0; ic < in_c; ++ic) {
      float d[kInputTile][kInputTile];
      load_tile(in + ic * plane, h, w, ty * kTile - 1, tx * kTile - 1, d);
      input_transform(d, v + static_cast<size_t>(ic) * kPositions);
    }
    for (int oc = 0; oc < out_c; ++oc) {
      const float* u = weights + static_cast<size_t>(oc / kBlock) * kPositions * in_c * kBlock + oc % kBlock;
      float m[kPositions];
      for (int p = 0; p < kPositions; ++p) {
        float acc = 0.0f;
        for (int ic = 0; ic < in_c; ++ic)
          acc += u[(static_cast<size_t>(p) * in_c + ic) * kBlock] * v[static_cast<size_t>(ic) * kPositions + p];
        m[p] = acc;
      }
      float y[kTile][kTile];
      output_transform(m, y);
      for (int r = 0; r < kTile && ty * kTile + r < h; ++r)
        for (int c = 0; c < kTile && tx * kTile + c < w; ++c)
          out[oc * plane + static_cast<size_t>(ty * kTile + r) * w + tx * kTile + c] =
              std::min(std::max(y[r][c] + bias[oc], out_min), out_max);
    }
  }
}

}  // namespace xfeat::kernels
