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
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_conv3x3_panel.h"

namespace xfeat::kernels {
namespace {

// The panel of neon::conv3x3p1_panels at stride 2: padded input rows split into E then O.
struct Stride2Packing {
  static constexpr int kStride = 2;
  // Output columns per segment: a panel row is 2 * (kSegmentCols + 1) floats, so even one segment
  // leaves room for 44 input channels per chunk.
  static constexpr int kSegmentCols = 60;  // a multiple of the 12-column tile

  // E then O, `half` floats each: the last tile's kx = 2 tap reads E one column on.
  static neon::PanelRow panel_row(int tile_cols) {
    const int half = tile_cols + 1;
    return {2 * half, half, 1};  // taps E[i], O[i], E[i + 1]
  }

  // even[i] = input column x0 + 2i, odd[i] = column x0 + 2i + 1 of `src` for i < half, zero
  // outside 0..w-1.
  static void pack_row(const float* src, int w, int x0, const neon::PanelRow& row, float* dst) {
    const int half = static_cast<int>(row.off1);
    float* even = dst;
    float* odd = dst + half;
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
    // Columns x0 + 2i and x0 + 2i + 1 are both inside for i < inside. 8 pairs a step, one counter
    // (two vld2q, an stp each for even and odd): 15 estimated cycles, where 4 pairs a step under
    // two bound tests cost 22.
    const int inside = std::min(half, (w - x0) / 2);
    if (const int steps = (inside - i) / 8; steps > 0) {
      const float* s = src + x0 + 2 * i;
      const float* s8 = s + 8;
      float* e = even + i;
      float* o = odd + i;
      int k = steps;
      asm volatile(
          "1:\n"
          "ld2 {v0.4s, v1.4s}, [%[s]]\n ld2 {v2.4s, v3.4s}, [%[s8]]\n"
          "add %[s], %[s], #64\n add %[s8], %[s8], #64\n subs %w[k], %w[k], #1\n"
          "stp q0, q2, [%[e]]\n stp q1, q3, [%[o]]\n add %[e], %[e], #32\n add %[o], %[o], #32\n"
          "b.ne 1b\n"
          : [s] "+r"(s), [s8] "+r"(s8), [e] "+r"(e), [o] "+r"(o), [k] "+r"(k)
          :
          : "cc", "memory", "v0", "v1", "v2", "v3");
      i += 8 * steps;
    }
    for (; i + 4 <= inside; i += 4) {
      const float32x4x2_t v = vld2q_f32(src + x0 + 2 * i);
      vst1q_f32(even + i, v.val[0]);
      vst1q_f32(odd + i, v.val[1]);
    }
    for (; i < half; ++i) {
      even[i] = at(x0 + 2 * i);
      odd[i] = at(x0 + 2 * i + 1);
    }
  }
};

}  // namespace

void f32_conv3x3s2p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                               const float* bias, float* out, float out_min, float out_max, int row_begin,
                               int row_end) {
  neon::conv3x3p1_panels<Stride2Packing>(in_c, h, w, in, out_c, weights, bias, out, out_min, out_max, row_begin,
                                          row_end);
}

}  // namespace xfeat::kernels
