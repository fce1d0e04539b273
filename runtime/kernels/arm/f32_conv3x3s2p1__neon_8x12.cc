// 3x3 convolution, stride 2, zero padding 1, bias and clamp fused: NEON fp32 (ARMv8.0 AdvSIMD,
// fmla by lane), 8 output channels x 12 pixels per register tile. Mirrors
// f32_conv3x3s2p1__generic, the specification; tolerance in kernels_neon.h.
//
// Layout: in is in_c x h x w, out is out_c x ((h+1)/2) x ((w+1)/2) (CHW planes); weights and bias
// packed WeightLayout::kOutputBlocked8 (weight_layout.h): [ceil(out_c/8)][in_c][3][3][8].
//
// Output (y, x) reads input rows 2y-1..2y+1 and columns 2x-1..2x+1. Per output row and segment of
// at most kSegmentCols output columns, each of the three input rows of a chunk of input channels
// is copied into a zero-padded stack panel split by column parity (vld2q deinterleaves): with
// x0 = 2*xs - 1, E[i] = column x0 + 2i and O[i] = column x0 + 2i + 1. Then the taps of output
// column xs + i are E[i], O[i], E[i + 1]: contiguous loads, so the stride-1 tile loop
// (neon_conv3x3_panel.h) runs unchanged with tap offsets {0, half, 1}. Chunks after the first
// reload the partial sums from out; only the last clamps.
// Tails: a segment's last 1-11 columns run as one tile 4, 8 or 12 wide (the narrowest that covers
// them), through a stack tile unless exactly 4 or 8, reading panel zeros past the row. A last
// block with fewer than 8 output channels has zero weights and aliased stores (neon_tile.h);
// with at most 4 it runs 4-row tiles (4x12, 4x8, 4x4), half the multiply-adds.
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <climits>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_conv3x3_panel.h"

namespace xfeat::kernels {
namespace {


// Stack panel: 64 KiB, enough for every XFeat layer in one chunk (the largest, 64 channels at 60
// columns, needs 46.5 KiB), so no tile reloads partial sums there. It exceeds the A53's 32 KiB L1,
// but each tile reads it as 3 * in_c short sequential runs, and the block's weights stay in L1.
constexpr int kPanelFloats = 16384;
// Output columns per segment: a panel row is 2 * (kSegmentCols + 1) floats, so even one segment
// leaves room for 44 input channels per chunk.
constexpr int kSegmentCols = 60;  // a multiple of the 12-column tile

// even[i] = input column x0 + 2i, odd[i] = column x0 + 2i + 1 of `src` for i < half, zero outside
// 0..w-1; src == nullptr is a padding row.
void pack_row(const float* src, int w, int x0, int half, float* even, float* odd) {
  if (src == nullptr) {
    std::fill(even, even + half, 0.0f);
    std::fill(odd, odd + half, 0.0f);
    return;
  }
  auto at = [&](int x) { return x >= 0 && x < w ? src[x] : 0.0f; };
  int i = 0;
  for (; i < half && x0 + 2 * i < 0; ++i) {
    even[i] = at(x0 + 2 * i);
    odd[i] = at(x0 + 2 * i + 1);
  }
  for (; i + 4 <= half && x0 + 2 * i + 8 <= w; i += 4) {
    const float32x4x2_t v = vld2q_f32(src + x0 + 2 * i);
    vst1q_f32(even + i, v.val[0]);
    vst1q_f32(odd + i, v.val[1]);
  }
  for (; i < half; ++i) {
    even[i] = at(x0 + 2 * i);
    odd[i] = at(x0 + 2 * i + 1);
  }
}

}  // namespace

void f32_conv3x3s2p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                               const float* bias, float* out, float out_min, float out_max) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  // Partial sums live in out between chunks, so it must not overlap the input it reads.
  const int out_h = (h + 1) / 2;
  const int out_w = (w + 1) / 2;
  assert(out + static_cast<size_t>(out_c) * out_h * out_w <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  alignas(16) float panel[kPanelFloats];
  const size_t in_plane = static_cast<size_t>(h) * w;
  const size_t plane = static_cast<size_t>(out_h) * out_w;
  const size_t block_stride = static_cast<size_t>(in_c) * neon::kTaps3x3 * neon::kTileRows;
  for (int y = 0; y < out_h; ++y) {
    for (int xs = 0; xs < out_w; xs += kSegmentCols) {
      const int cols = std::min(kSegmentCols, out_w - xs);
      const int half = neon::panel_tile_cols(cols) + 1;  // the last tile's kx = 2 tap reads E one column on
      const int span = 2 * half;               // E then O
      // Balanced chunks: as few as fit the panel, equal in size.
      const int max_chunk = kPanelFloats / (3 * span);
      assert(max_chunk >= 1);
      const int chunks = (in_c + max_chunk - 1) / max_chunk;
      const int chunk = (in_c + chunks - 1) / chunks;
      for (int ic0 = 0; ic0 < in_c; ic0 += chunk) {
        const int n_ic = std::min(chunk, in_c - ic0);
        for (int ic = 0; ic < n_ic; ++ic) {
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = 2 * y + ky - 1;
            const float* src = iy < 0 || iy >= h ? nullptr : in + (ic0 + ic) * in_plane + static_cast<size_t>(iy) * w;
            float* row = panel + (ic * 3 + ky) * span;
            pack_row(src, w, 2 * xs - 1, half, row, row + half);
          }
        }
        neon::PanelTiles p;
        p.panel = panel;
        p.span = span;
        p.off1 = half;  // O[i]
        p.off2 = 1;     // E[i + 1]
        p.rows = n_ic * 3;
        p.weights = weights + static_cast<size_t>(ic0) * neon::kTaps3x3 * neon::kTileRows;
        p.block_stride = block_stride;
        p.bias = bias;
        p.out_c = out_c;
        p.out = out + static_cast<size_t>(y) * out_w + xs;
        p.plane = plane;
        p.cols = cols;
        p.first = ic0 == 0;
        p.last = ic0 + n_ic == in_c;
        p.out_min = out_min;
        p.out_max = out_max;
        neon::conv3x3_panel_tiles(p);
      }
    }
  }
}

}  // namespace xfeat::kernels
