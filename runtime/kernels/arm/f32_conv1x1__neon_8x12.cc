// 1x1 convolution as a GEMM (out[oc][p] = bias[oc] + sum_ic w[oc][ic] * in[ic][p]), bias and clamp
// fused: NEON fp32 (ARMv8.0 AdvSIMD, fmla by lane), 8 output channels x 12 pixels per register
// tile (8x8, 8x4 and 8x1 for the pixel tails). Mirrors f32_conv1x1__generic, the specification;
// tolerance in kernels_neon.h.
//
// Layout: in is in_c x pixels, out is out_c x pixels (CHW planes, read in place: no packing of
// the activations); weights and bias packed WeightLayout::kOutputBlocked8 (weight_layout.h):
// [ceil(out_c/8)][in_c][8].
//
// Per tile and input channel: one 8-float weight load (a column of the tile), one 12-float load
// of the input row (`pixels` floats apart between channels) and 24 fmla by lane, three channels per
// loop iteration (neon::tile_8xn, inline asm); the tile stays in 24 q registers over all
// input channels, so out is written once, clamped. Pixels run in chunks of kPixelChunk so the
// chunk of the input (in_c x 96 floats, 24 KiB at 64 channels) stays in L1 while every output
// block reads it.
// Tails: pixels past the last multiple of 12 run as one 8x8 tile (8-11 left), one 8x4 tile (4-7
// left) and then 8x1 tiles (a broadcast pixel times the two weight vectors), so no load reads past
// a row; a last block with fewer than 8 output channels has zero weights and aliased stores
// (neon_tile.h).
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_tile.h"

namespace xfeat::kernels {
namespace {

using neon::kMainTileCols;
using neon::kTileCols;
using neon::kTileRows;

constexpr int kPixelChunk = 96;    // a multiple of kMainTileCols: only the last chunk has a tail
static_assert(kPixelChunk % kMainTileCols == 0, "chunks must not split tiles");

struct Block {
  const float* weights;  // packed block: [in_c][8]
  const float* bias;     // 8 floats
  float* c[kTileRows];   // output row of each tile row at pixel 0 (aliased past the valid rows)
  int in_c;
  size_t pixels;         // floats between input (and output) channels
  float out_min, out_max;  // broadcast after each tile's loop, which needs the registers
};

// 8 output channels x NR pixels starting at pixel p: the main tile (NR = 12) and the tails of 8-11
// (8) and 4-7 (4) pixels, neon::tile_8xn.
template <int NR>
void tile_8xNR(const Block& b, const float* in, size_t p) {
  neon::tile_8xn<NR>(neon::consecutive_steps(b.weights, in + p, b.pixels, b.in_c), b.bias, b.c, p, true, b.out_min,
                     b.out_max);
}

// 8 output channels x 1 pixel (the last 1-3): the accumulators run over output channels.
void tile_8x1(const Block& b, const float* in, size_t p) {
  float32x4_t vacc0123 = vld1q_f32(b.bias);
  float32x4_t vacc4567 = vld1q_f32(b.bias + 4);
  const float* w = b.weights;
  const float* x = in + p;
  for (int k = 0; k < b.in_c; ++k) {
    const float32x4x2_t va = vld1q_f32_x2(w);
    const float32x4_t vx = vld1q_dup_f32(x);
    w += kTileRows;
    x += b.pixels;
    vacc0123 = vfmaq_f32(vacc0123, va.val[0], vx);
    vacc4567 = vfmaq_f32(vacc4567, va.val[1], vx);
  }
  const float32x4_t vmin = vdupq_n_f32(b.out_min);
  const float32x4_t vmax = vdupq_n_f32(b.out_max);
  vacc0123 = neon::clamp_f32x4(vacc0123, vmin, vmax);
  vacc4567 = neon::clamp_f32x4(vacc4567, vmin, vmax);
  vst1q_lane_f32(b.c[7] + p, vacc4567, 3);
  vst1q_lane_f32(b.c[6] + p, vacc4567, 2);
  vst1q_lane_f32(b.c[5] + p, vacc4567, 1);
  vst1q_lane_f32(b.c[4] + p, vacc4567, 0);
  vst1q_lane_f32(b.c[3] + p, vacc0123, 3);
  vst1q_lane_f32(b.c[2] + p, vacc0123, 2);
  vst1q_lane_f32(b.c[1] + p, vacc0123, 1);
  vst1q_lane_f32(b.c[0] + p, vacc0123, 0);
}

}  // namespace

void f32_conv1x1__neon_8x12(int in_c, int pixels, const float* in, int out_c, const float* weights,
                           const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                           int pixel_end) {
  assert(in_c > 0 && pixels > 0 && out_c > 0);
  assert(0 <= pixel_begin && pixel_begin <= pixel_end && pixel_end <= pixels);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(out + static_cast<size_t>(out_c) * pixels <= in || in + static_cast<size_t>(in_c) * pixels <= out);

  const int blocks = (out_c + kTileRows - 1) / kTileRows;
  Block b;
  b.in_c = in_c;
  b.pixels = static_cast<size_t>(pixels);
  b.out_min = out_min;
  b.out_max = out_max;
  for (int p0 = pixel_begin; p0 < pixel_end; p0 += kPixelChunk) {
    const int end = std::min(p0 + kPixelChunk, pixel_end);
    for (int ob = 0; ob < blocks; ++ob) {
      const int valid = std::min(kTileRows, out_c - ob * kTileRows);
      b.weights = weights + static_cast<size_t>(ob) * in_c * kTileRows;
      b.bias = bias + ob * kTileRows;
      float* out_block = out + static_cast<size_t>(ob) * kTileRows * pixels;
      for (int j = 0; j < kTileRows; ++j) b.c[j] = neon::tile_row_ptr(out_block, b.pixels, j, valid);
      int p = p0;
      for (; p + kMainTileCols <= end; p += kMainTileCols) tile_8xNR<kMainTileCols>(b, in, p);
      if (end - p >= kTileCols) {
        tile_8xNR<kTileCols>(b, in, p);
        p += kTileCols;
      }
      if (end - p >= 4) {
        tile_8xNR<4>(b, in, p);
        p += 4;
      }
      for (; p < end; ++p) tile_8x1(b, in, p);
    }
  }
}

}  // namespace xfeat::kernels
