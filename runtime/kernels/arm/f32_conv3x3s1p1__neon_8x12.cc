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
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_conv3x3_panel.h"

namespace xfeat::kernels {
namespace {

// The panel of neon::conv3x3p1_panels at stride 1: padded input rows.
struct Stride1Packing {
  static constexpr int kStride = 1;
  // Output columns per segment: a panel row is at most kSegmentCols + 2 floats, so even one
  // segment leaves room for 44 input channels per chunk.
  static constexpr int kSegmentCols = 120;  // a multiple of the 12-column tile

  // Tap kx of output column xs + i is dst[i + kx]; the last tile's kx = 2 tap reads 2 columns on.
  static neon::PanelRow panel_row(int tile_cols) { return {tile_cols + 2, 1, 2}; }

  // dst[i] = input column x0 + i of `src` for i < span, zero outside 0..w-1.
  static void pack_row(const float* src, int w, int x0, const neon::PanelRow& row, float* dst) {
    const int span = row.span;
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
};

}  // namespace

void f32_conv3x3s1p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                               const float* bias, float* out, float out_min, float out_max, int row_begin,
                               int row_end) {
  neon::conv3x3p1_panels<Stride1Packing>(in_c, h, w, in, out_c, weights, bias, out, out_min, out_max, row_begin,
                                          row_end);
}

}  // namespace xfeat::kernels
