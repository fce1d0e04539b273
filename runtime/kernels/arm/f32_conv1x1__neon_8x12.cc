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
// of the input row (`pixels` floats apart between channels) and 24 fmla by lane, two channels per
// loop iteration (58 instructions per 48 fmla with GCC 12); the tile stays in 24 q registers over
// all input channels, so out is written once, clamped. Pixels run in chunks of kPixelChunk so the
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

using neon::kTileCols;
using neon::kTileRows;

constexpr int kMainTileCols = 12;  // NR of the main tile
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

// 8 output channels x 12 pixels starting at pixel p: the main tile, 24 accumulators; per input
// channel one 8-float weight load, one 12-float input load (3 q registers), 24 fmla by lane.
// Not inlined: inside the pixel loop GCC's allocator runs out of registers and adds moves to the
// channel loop (62 instructions per 48 fmla instead of 58).
__attribute__((noinline)) void tile_8x12(const Block& b, const float* in, size_t p) {
  const float32x4_t vb0123 = vld1q_f32(b.bias);
  const float32x4_t vb4567 = vld1q_f32(b.bias + 4);
  float32x4_t vacc0x0123 = vdupq_laneq_f32(vb0123, 0), vacc0x4567 = vacc0x0123, vacc0x89AB = vacc0x0123;
  float32x4_t vacc1x0123 = vdupq_laneq_f32(vb0123, 1), vacc1x4567 = vacc1x0123, vacc1x89AB = vacc1x0123;
  float32x4_t vacc2x0123 = vdupq_laneq_f32(vb0123, 2), vacc2x4567 = vacc2x0123, vacc2x89AB = vacc2x0123;
  float32x4_t vacc3x0123 = vdupq_laneq_f32(vb0123, 3), vacc3x4567 = vacc3x0123, vacc3x89AB = vacc3x0123;
  float32x4_t vacc4x0123 = vdupq_laneq_f32(vb4567, 0), vacc4x4567 = vacc4x0123, vacc4x89AB = vacc4x0123;
  float32x4_t vacc5x0123 = vdupq_laneq_f32(vb4567, 1), vacc5x4567 = vacc5x0123, vacc5x89AB = vacc5x0123;
  float32x4_t vacc6x0123 = vdupq_laneq_f32(vb4567, 2), vacc6x4567 = vacc6x0123, vacc6x89AB = vacc6x0123;
  float32x4_t vacc7x0123 = vdupq_laneq_f32(vb4567, 3), vacc7x4567 = vacc7x0123, vacc7x89AB = vacc7x0123;
  // One input channel: 8 weights (a column of the tile) times 12 pixels (a row), fmla by lane.
  auto fma = [&](const float* w, const float* x) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t va4567 = vld1q_f32(w + 4);
    const float32x4_t vx0123 = vld1q_f32(x);
    const float32x4_t vx4567 = vld1q_f32(x + 4);
    const float32x4_t vx89AB = vld1q_f32(x + 8);
    vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, vx0123, va0123, 0);
    vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, vx4567, va0123, 0);
    vacc0x89AB = vfmaq_laneq_f32(vacc0x89AB, vx89AB, va0123, 0);
    vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, vx0123, va0123, 1);
    vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, vx4567, va0123, 1);
    vacc1x89AB = vfmaq_laneq_f32(vacc1x89AB, vx89AB, va0123, 1);
    vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, vx0123, va0123, 2);
    vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, vx4567, va0123, 2);
    vacc2x89AB = vfmaq_laneq_f32(vacc2x89AB, vx89AB, va0123, 2);
    vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, vx0123, va0123, 3);
    vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, vx4567, va0123, 3);
    vacc3x89AB = vfmaq_laneq_f32(vacc3x89AB, vx89AB, va0123, 3);
    vacc4x0123 = vfmaq_laneq_f32(vacc4x0123, vx0123, va4567, 0);
    vacc4x4567 = vfmaq_laneq_f32(vacc4x4567, vx4567, va4567, 0);
    vacc4x89AB = vfmaq_laneq_f32(vacc4x89AB, vx89AB, va4567, 0);
    vacc5x0123 = vfmaq_laneq_f32(vacc5x0123, vx0123, va4567, 1);
    vacc5x4567 = vfmaq_laneq_f32(vacc5x4567, vx4567, va4567, 1);
    vacc5x89AB = vfmaq_laneq_f32(vacc5x89AB, vx89AB, va4567, 1);
    vacc6x0123 = vfmaq_laneq_f32(vacc6x0123, vx0123, va4567, 2);
    vacc6x4567 = vfmaq_laneq_f32(vacc6x4567, vx4567, va4567, 2);
    vacc6x89AB = vfmaq_laneq_f32(vacc6x89AB, vx89AB, va4567, 2);
    vacc7x0123 = vfmaq_laneq_f32(vacc7x0123, vx0123, va4567, 3);
    vacc7x4567 = vfmaq_laneq_f32(vacc7x4567, vx4567, va4567, 3);
    vacc7x89AB = vfmaq_laneq_f32(vacc7x89AB, vx89AB, va4567, 3);
  };
  // Two input channels per iteration, then the odd one.
  const float* w = b.weights;
  const float* x0 = in + p;
  const float* x1 = x0 + b.pixels;
  const size_t step = 2 * b.pixels;
  int k = b.in_c;
  for (; k >= 2; k -= 2) {
    fma(w, x0);
    fma(w + kTileRows, x1);
    w += 2 * kTileRows;
    x0 += step;
    x1 += step;
  }
  if (k != 0) fma(w, x0);
  const float32x4_t vmin = vdupq_n_f32(b.out_min);
  const float32x4_t vmax = vdupq_n_f32(b.out_max);
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(b.c[7] + p, neon::clamp_f32x4(vacc7x0123, vmin, vmax));
  vst1q_f32(b.c[7] + p + 4, neon::clamp_f32x4(vacc7x4567, vmin, vmax));
  vst1q_f32(b.c[7] + p + 8, neon::clamp_f32x4(vacc7x89AB, vmin, vmax));
  vst1q_f32(b.c[6] + p, neon::clamp_f32x4(vacc6x0123, vmin, vmax));
  vst1q_f32(b.c[6] + p + 4, neon::clamp_f32x4(vacc6x4567, vmin, vmax));
  vst1q_f32(b.c[6] + p + 8, neon::clamp_f32x4(vacc6x89AB, vmin, vmax));
  vst1q_f32(b.c[5] + p, neon::clamp_f32x4(vacc5x0123, vmin, vmax));
  vst1q_f32(b.c[5] + p + 4, neon::clamp_f32x4(vacc5x4567, vmin, vmax));
  vst1q_f32(b.c[5] + p + 8, neon::clamp_f32x4(vacc5x89AB, vmin, vmax));
  vst1q_f32(b.c[4] + p, neon::clamp_f32x4(vacc4x0123, vmin, vmax));
  vst1q_f32(b.c[4] + p + 4, neon::clamp_f32x4(vacc4x4567, vmin, vmax));
  vst1q_f32(b.c[4] + p + 8, neon::clamp_f32x4(vacc4x89AB, vmin, vmax));
  vst1q_f32(b.c[3] + p, neon::clamp_f32x4(vacc3x0123, vmin, vmax));
  vst1q_f32(b.c[3] + p + 4, neon::clamp_f32x4(vacc3x4567, vmin, vmax));
  vst1q_f32(b.c[3] + p + 8, neon::clamp_f32x4(vacc3x89AB, vmin, vmax));
  vst1q_f32(b.c[2] + p, neon::clamp_f32x4(vacc2x0123, vmin, vmax));
  vst1q_f32(b.c[2] + p + 4, neon::clamp_f32x4(vacc2x4567, vmin, vmax));
  vst1q_f32(b.c[2] + p + 8, neon::clamp_f32x4(vacc2x89AB, vmin, vmax));
  vst1q_f32(b.c[1] + p, neon::clamp_f32x4(vacc1x0123, vmin, vmax));
  vst1q_f32(b.c[1] + p + 4, neon::clamp_f32x4(vacc1x4567, vmin, vmax));
  vst1q_f32(b.c[1] + p + 8, neon::clamp_f32x4(vacc1x89AB, vmin, vmax));
  vst1q_f32(b.c[0] + p, neon::clamp_f32x4(vacc0x0123, vmin, vmax));
  vst1q_f32(b.c[0] + p + 4, neon::clamp_f32x4(vacc0x4567, vmin, vmax));
  vst1q_f32(b.c[0] + p + 8, neon::clamp_f32x4(vacc0x89AB, vmin, vmax));
}

// 8 output channels x 8 pixels (the tail of 8-11 pixels).
void tile_8x8(const Block& b, const float* in, size_t p) {
  const float32x4_t vb0123 = vld1q_f32(b.bias);
  const float32x4_t vb4567 = vld1q_f32(b.bias + 4);
  float32x4_t vacc0x0123 = vdupq_laneq_f32(vb0123, 0), vacc0x4567 = vacc0x0123;
  float32x4_t vacc1x0123 = vdupq_laneq_f32(vb0123, 1), vacc1x4567 = vacc1x0123;
  float32x4_t vacc2x0123 = vdupq_laneq_f32(vb0123, 2), vacc2x4567 = vacc2x0123;
  float32x4_t vacc3x0123 = vdupq_laneq_f32(vb0123, 3), vacc3x4567 = vacc3x0123;
  float32x4_t vacc4x0123 = vdupq_laneq_f32(vb4567, 0), vacc4x4567 = vacc4x0123;
  float32x4_t vacc5x0123 = vdupq_laneq_f32(vb4567, 1), vacc5x4567 = vacc5x0123;
  float32x4_t vacc6x0123 = vdupq_laneq_f32(vb4567, 2), vacc6x4567 = vacc6x0123;
  float32x4_t vacc7x0123 = vdupq_laneq_f32(vb4567, 3), vacc7x4567 = vacc7x0123;
  // One input channel: 8 weights (a column of the tile) times 8 pixels (a row), fmla by lane.
  auto fma = [&](float32x4_t va0123, float32x4_t va4567, const float* x) {
    const float32x4_t vx0123 = vld1q_f32(x);
    const float32x4_t vx4567 = vld1q_f32(x + 4);
    vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, vx0123, va0123, 0);
    vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, vx4567, va0123, 0);
    vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, vx0123, va0123, 1);
    vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, vx4567, va0123, 1);
    vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, vx0123, va0123, 2);
    vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, vx4567, va0123, 2);
    vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, vx0123, va0123, 3);
    vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, vx4567, va0123, 3);
    vacc4x0123 = vfmaq_laneq_f32(vacc4x0123, vx0123, va4567, 0);
    vacc4x4567 = vfmaq_laneq_f32(vacc4x4567, vx4567, va4567, 0);
    vacc5x0123 = vfmaq_laneq_f32(vacc5x0123, vx0123, va4567, 1);
    vacc5x4567 = vfmaq_laneq_f32(vacc5x4567, vx4567, va4567, 1);
    vacc6x0123 = vfmaq_laneq_f32(vacc6x0123, vx0123, va4567, 2);
    vacc6x4567 = vfmaq_laneq_f32(vacc6x4567, vx4567, va4567, 2);
    vacc7x0123 = vfmaq_laneq_f32(vacc7x0123, vx0123, va4567, 3);
    vacc7x4567 = vfmaq_laneq_f32(vacc7x4567, vx4567, va4567, 3);
  };
  // Two input channels per iteration (one 16-float weight load), then the odd one.
  const float* w = b.weights;
  const float* x0 = in + p;
  const float* x1 = x0 + b.pixels;
  const size_t step = 2 * b.pixels;
  int k = b.in_c;
  for (; k >= 2; k -= 2) {
    const float32x4x4_t va = vld1q_f32_x4(w);
    w += 2 * kTileRows;
    fma(va.val[0], va.val[1], x0);
    fma(va.val[2], va.val[3], x1);
    x0 += step;
    x1 += step;
  }
  if (k != 0) {
    const float32x4x2_t va = vld1q_f32_x2(w);
    fma(va.val[0], va.val[1], x0);
  }
  const float32x4_t vmin = vdupq_n_f32(b.out_min);
  const float32x4_t vmax = vdupq_n_f32(b.out_max);
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  auto store = [&](int j, float32x4_t lo, float32x4_t hi) {
    vst1q_f32(b.c[j] + p, neon::clamp_f32x4(lo, vmin, vmax));
    vst1q_f32(b.c[j] + p + 4, neon::clamp_f32x4(hi, vmin, vmax));
  };
  store(7, vacc7x0123, vacc7x4567);
  store(6, vacc6x0123, vacc6x4567);
  store(5, vacc5x0123, vacc5x4567);
  store(4, vacc4x0123, vacc4x4567);
  store(3, vacc3x0123, vacc3x4567);
  store(2, vacc2x0123, vacc2x4567);
  store(1, vacc1x0123, vacc1x4567);
  store(0, vacc0x0123, vacc0x4567);
}

// 8 output channels x 4 pixels (the tail of 4-7 pixels).
void tile_8x4(const Block& b, const float* in, size_t p) {
  const float32x4_t vb0123 = vld1q_f32(b.bias);
  const float32x4_t vb4567 = vld1q_f32(b.bias + 4);
  float32x4_t vacc0 = vdupq_laneq_f32(vb0123, 0), vacc1 = vdupq_laneq_f32(vb0123, 1);
  float32x4_t vacc2 = vdupq_laneq_f32(vb0123, 2), vacc3 = vdupq_laneq_f32(vb0123, 3);
  float32x4_t vacc4 = vdupq_laneq_f32(vb4567, 0), vacc5 = vdupq_laneq_f32(vb4567, 1);
  float32x4_t vacc6 = vdupq_laneq_f32(vb4567, 2), vacc7 = vdupq_laneq_f32(vb4567, 3);
  const float* w = b.weights;
  const float* x = in + p;
  for (int k = 0; k < b.in_c; ++k) {
    const float32x4x2_t va = vld1q_f32_x2(w);
    const float32x4_t vx = vld1q_f32(x);
    w += kTileRows;
    x += b.pixels;
    vacc0 = vfmaq_laneq_f32(vacc0, vx, va.val[0], 0);
    vacc1 = vfmaq_laneq_f32(vacc1, vx, va.val[0], 1);
    vacc2 = vfmaq_laneq_f32(vacc2, vx, va.val[0], 2);
    vacc3 = vfmaq_laneq_f32(vacc3, vx, va.val[0], 3);
    vacc4 = vfmaq_laneq_f32(vacc4, vx, va.val[1], 0);
    vacc5 = vfmaq_laneq_f32(vacc5, vx, va.val[1], 1);
    vacc6 = vfmaq_laneq_f32(vacc6, vx, va.val[1], 2);
    vacc7 = vfmaq_laneq_f32(vacc7, vx, va.val[1], 3);
  }
  const float32x4_t vmin = vdupq_n_f32(b.out_min);
  const float32x4_t vmax = vdupq_n_f32(b.out_max);
  auto store = [&](int j, float32x4_t v) { vst1q_f32(b.c[j] + p, neon::clamp_f32x4(v, vmin, vmax)); };
  store(7, vacc7);
  store(6, vacc6);
  store(5, vacc5);
  store(4, vacc4);
  store(3, vacc3);
  store(2, vacc2);
  store(1, vacc1);
  store(0, vacc0);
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
                           const float* bias, float* out, float out_min, float out_max) {
  assert(in_c > 0 && pixels > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(out + static_cast<size_t>(out_c) * pixels <= in || in + static_cast<size_t>(in_c) * pixels <= out);

  const int blocks = (out_c + kTileRows - 1) / kTileRows;
  Block b;
  b.in_c = in_c;
  b.pixels = static_cast<size_t>(pixels);
  b.out_min = out_min;
  b.out_max = out_max;
  for (int p0 = 0; p0 < pixels; p0 += kPixelChunk) {
    const int end = std::min(p0 + kPixelChunk, pixels);
    for (int ob = 0; ob < blocks; ++ob) {
      const int valid = std::min(kTileRows, out_c - ob * kTileRows);
      b.weights = weights + static_cast<size_t>(ob) * in_c * kTileRows;
      b.bias = bias + ob * kTileRows;
      float* out_block = out + static_cast<size_t>(ob) * kTileRows * pixels;
      for (int j = 0; j < kTileRows; ++j) b.c[j] = neon::tile_row_ptr(out_block, b.pixels, j, valid);
      int p = p0;
      for (; p + kMainTileCols <= end; p += kMainTileCols) tile_8x12(b, in, p);
      if (end - p >= kTileCols) {
        tile_8x8(b, in, p);
        p += kTileCols;
      }
      if (end - p >= 4) {
        tile_8x4(b, in, p);
        p += 4;
      }
      for (; p < end; ++p) tile_8x1(b, in, p);
    }
  }
}

}  // namespace xfeat::kernels
