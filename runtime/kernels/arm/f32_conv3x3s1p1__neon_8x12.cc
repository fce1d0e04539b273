// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused: NEON fp32 (ARMv8.0 AdvSIMD,
// fmla by lane), 8 output channels x 12 pixels per register tile. Mirrors
// f32_conv3x3s1p1__generic, the specification; tolerance in kernels_neon.h.
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW planes); weights and bias packed
// WeightLayout::kOutputBlocked8 (weight_layout.h): [ceil(out_c/8)][in_c][3][3][8].
//
// Per output row y and segment of at most kSegmentCols output columns, the three input rows
// y-1..y+1 of a chunk of input channels are copied into a zero-padded stack panel (row i of the
// panel holds input columns xs-1 .. xs-1+span-1, zeros outside the image), so every tile reads its
// 9 taps without border tests: tap kx of the tile at column x is panel row + x + kx. Each tile then
// accumulates over the chunk's channels and 9 taps in 24 q registers (neon_conv3x3_panel.h: per
// tap one 8-float weight load, three 4-float input loads, 24 fmla by lane). Chunks after the
// first reload the partial sums from out; only the last clamps. The copy is ~1/(3 * out_c) of the
// multiply-adds.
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
// Output columns per segment: a panel row is at most kSegmentCols + 2 floats, so even one segment
// leaves room for 44 input channels per chunk.
constexpr int kSegmentCols = 120;  // a multiple of the 12-column tile

// dst[i] = input column x0 + i of `src` for i < span, zero outside 0..w-1; src == nullptr is a
// padding row.
void pack_row(const float* src, int w, int x0, int span, float* dst) {
  if (src == nullptr) {
    std::fill(dst, dst + span, 0.0f);
    return;
  }
  const int begin = std::min(std::max(-x0, 0), span);  // first i with x0 + i >= 0
  const int end = std::max(std::min(w - x0, span), begin);  // first i with x0 + i >= w
  int i = 0;
  for (; i < begin; ++i) dst[i] = 0.0f;
  const float* s = src + x0;
  for (; i + 16 <= end; i += 16) vst1q_f32_x4(dst + i, vld1q_f32_x4(s + i));
  for (; i + 4 <= end; i += 4) vst1q_f32(dst + i, vld1q_f32(s + i));
  for (; i < end; ++i) dst[i] = s[i];
  for (; i < span; ++i) dst[i] = 0.0f;
}

}  // namespace

void f32_conv3x3s1p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                               const float* bias, float* out, float out_min, float out_max) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  // Partial sums live in out between chunks, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(out_c) * h * w <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  alignas(16) float panel[kPanelFloats];
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t block_stride = static_cast<size_t>(in_c) * neon::kTaps3x3 * neon::kTileRows;
  for (int y = 0; y < h; ++y) {
    for (int xs = 0; xs < w; xs += kSegmentCols) {
      const int cols = std::min(kSegmentCols, w - xs);
      const int span = neon::panel_tile_cols(cols) + 2;  // the last tile's kx = 2 tap reads 2 columns on
      // Balanced chunks: as few as fit the panel, equal in size.
      const int max_chunk = kPanelFloats / (3 * span);
      assert(max_chunk >= 1);
      const int chunks = (in_c + max_chunk - 1) / max_chunk;
      const int chunk = (in_c + chunks - 1) / chunks;
      for (int ic0 = 0; ic0 < in_c; ic0 += chunk) {
        const int n_ic = std::min(chunk, in_c - ic0);
        for (int ic = 0; ic < n_ic; ++ic) {
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = y + ky - 1;
            const float* src = iy < 0 || iy >= h ? nullptr : in + (ic0 + ic) * plane + static_cast<size_t>(iy) * w;
            pack_row(src, w, xs - 1, span, panel + (ic * 3 + ky) * span);
          }
        }
        neon::PanelTiles p;
        p.panel = panel;
        p.span = span;
        p.off1 = 1;
        p.off2 = 2;
        p.rows = n_ic * 3;
        p.weights = weights + static_cast<size_t>(ic0) * neon::kTaps3x3 * neon::kTileRows;
        p.block_stride = block_stride;
        p.bias = bias;
        p.out_c = out_c;
        p.out = out + static_cast<size_t>(y) * w + xs;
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
