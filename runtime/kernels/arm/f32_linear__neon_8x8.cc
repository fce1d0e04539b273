// Fully connected layer over a batch of rows, a GEMM (out[r][o] = bias[o] + sum_i in[r][i] W[o][i])
// with bias and clamp fused: NEON fp32 (ARMv8.0 AdvSIMD, fmla by lane), 8 rows x 8 outputs per
// register tile. Mirrors f32_linear__generic, the specification; tolerance in kernels_neon.h.
//
// Layout: in is rows x in_dim and out rows x out_dim, row-major, read and written in place;
// weights and bias packed WeightLayout::kOutputBlocked8 with one tap (weight_layout.h,
// pack_linear_weights): [ceil(out_dim/8)][in_dim][8], so the weights one tile reads (a panel,
// in_dim x 8: 16 KiB at in_dim 512) are contiguous.
//
// Per tile and group of 4 inputs: one 4-float load from each of the 8 input rows, two 16-float
// weight loads (two inputs' rows of the panel each) and 64 fmla by lane, in ascending input order
// as the generic kernel sums (80 instructions per 64 fmla with GCC 12); the 16 accumulators stay
// in registers over all inputs (16 + 8 input + 4 weight = 28 of the 32 q registers), so out is
// written once, clamped.
// Loop order as the generic kernel's: a block of 8 outputs is finished for all rows before the
// next, so its panel stays in L1 while every row tile reads it (the whole weight matrix, 1 MiB at
// 512 x 512, does not fit a Cortex-A53's L2; a row tile's inputs, 16 KiB, come from L2).
// Tails: the last in_dim % 4 inputs run one at a time (an 8-float weight load, each row's input
// broadcast); rows past the last multiple of 8 alias the last valid row (XNNPACK's a1 = a0;
// c1 = c0), which they compute and store again with the same result, so no branch per row;
// outputs past out_dim have zero weights and are not stored (4, 2 and 1 at a time).
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_tile.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::kernels {
namespace {

constexpr int kTileRows = 8;  // MR: batch rows per tile
constexpr int kTileCols = 8;  // NR: outputs per tile, one block of the packed weights
static_assert(kTileCols == weight_layout_block(WeightLayout::kOutputBlocked8), "a tile reads one weight block");

struct Tile {
  const float* a[kTileRows];  // input row of each tile row (aliased past the valid rows)
  float* c[kTileRows];        // output row of each tile row, at the block's first output
  int cols;                   // outputs of the block that exist (1..8)
};

// Stores one tile row's 8 clamped outputs, or its first `cols`.
inline void store_row(float* c, float32x4_t v0123, float32x4_t v4567, int cols) {
  if (cols == kTileCols) {
    vst1q_f32(c, v0123);
    vst1q_f32(c + 4, v4567);
    return;
  }
  if (cols & 4) {
    vst1q_f32(c, v0123);
    c += 4;
    v0123 = v4567;
  }
  float32x2_t v01 = vget_low_f32(v0123);
  if (cols & 2) {
    vst1_f32(c, v01);
    c += 2;
    v01 = vget_high_f32(v0123);
  }
  if (cols & 1) vst1_lane_f32(c, v01, 0);
}

// 8 rows x 8 outputs over all in_dim inputs: `w` is the block's panel, `bias` its 8 biases.
// Not inlined: inside the block loops GCC parks the row pointers in vector registers and on the
// stack, and moves them back around every input loop.
__attribute__((noinline)) void tile_8x8(const Tile& t, int in_dim, const float* w, const float* bias, float out_min,
                                        float out_max) {
  const float32x4_t vb0123 = vld1q_f32(bias);
  const float32x4_t vb4567 = vld1q_f32(bias + 4);
  float32x4_t vacc0x0123 = vb0123, vacc0x4567 = vb4567;
  float32x4_t vacc1x0123 = vb0123, vacc1x4567 = vb4567;
  float32x4_t vacc2x0123 = vb0123, vacc2x4567 = vb4567;
  float32x4_t vacc3x0123 = vb0123, vacc3x4567 = vb4567;
  float32x4_t vacc4x0123 = vb0123, vacc4x4567 = vb4567;
  float32x4_t vacc5x0123 = vb0123, vacc5x4567 = vb4567;
  float32x4_t vacc6x0123 = vb0123, vacc6x4567 = vb4567;
  float32x4_t vacc7x0123 = vb0123, vacc7x4567 = vb4567;
  // One input of all 8 rows (lane `lane` of each row's 4-input vector) times its 8 weights.
  // Lanes are fixed at compile time: vfmaq_laneq_f32 takes a constant.
#define XFEAT_LINEAR_INPUT(lane, w0123, w4567)                      \
  vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, w0123, va0, lane);      \
  vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, w4567, va0, lane);      \
  vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, w0123, va1, lane);      \
  vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, w4567, va1, lane);      \
  vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, w0123, va2, lane);      \
  vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, w4567, va2, lane);      \
  vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, w0123, va3, lane);      \
  vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, w4567, va3, lane);      \
  vacc4x0123 = vfmaq_laneq_f32(vacc4x0123, w0123, va4, lane);      \
  vacc4x4567 = vfmaq_laneq_f32(vacc4x4567, w4567, va4, lane);      \
  vacc5x0123 = vfmaq_laneq_f32(vacc5x0123, w0123, va5, lane);      \
  vacc5x4567 = vfmaq_laneq_f32(vacc5x4567, w4567, va5, lane);      \
  vacc6x0123 = vfmaq_laneq_f32(vacc6x0123, w0123, va6, lane);      \
  vacc6x4567 = vfmaq_laneq_f32(vacc6x4567, w4567, va6, lane);      \
  vacc7x0123 = vfmaq_laneq_f32(vacc7x0123, w0123, va7, lane);      \
  vacc7x4567 = vfmaq_laneq_f32(vacc7x4567, w4567, va7, lane)
  const float* a0 = t.a[0];
  const float* a1 = t.a[1];
  const float* a2 = t.a[2];
  const float* a3 = t.a[3];
  const float* a4 = t.a[4];
  const float* a5 = t.a[5];
  const float* a6 = t.a[6];
  const float* a7 = t.a[7];
  int k = in_dim;
  for (; k >= 4; k -= 4) {
    const float32x4_t va0 = vld1q_f32(a0);
    const float32x4_t va1 = vld1q_f32(a1);
    const float32x4_t va2 = vld1q_f32(a2);
    const float32x4_t va3 = vld1q_f32(a3);
    const float32x4_t va4 = vld1q_f32(a4);
    const float32x4_t va5 = vld1q_f32(a5);
    const float32x4_t va6 = vld1q_f32(a6);
    const float32x4_t va7 = vld1q_f32(a7);
    a0 += 4, a1 += 4, a2 += 4, a3 += 4, a4 += 4, a5 += 4, a6 += 4, a7 += 4;
    // Two inputs' weights per load (16 floats), so 4 q registers hold the weights.
    const float32x4x4_t vw01 = vld1q_f32_x4(w);
    XFEAT_LINEAR_INPUT(0, vw01.val[0], vw01.val[1]);
    XFEAT_LINEAR_INPUT(1, vw01.val[2], vw01.val[3]);
    const float32x4x4_t vw23 = vld1q_f32_x4(w + 4 * kTileCols / 2);
    XFEAT_LINEAR_INPUT(2, vw23.val[0], vw23.val[1]);
    XFEAT_LINEAR_INPUT(3, vw23.val[2], vw23.val[3]);
    w += 4 * kTileCols;
  }
  // The last 1-3 inputs: each row's input broadcast.
  for (; k != 0; --k) {
    const float32x4x2_t vw = vld1q_f32_x2(w);
    w += kTileCols;
    const float32x4_t va0 = vld1q_dup_f32(a0++);
    const float32x4_t va1 = vld1q_dup_f32(a1++);
    const float32x4_t va2 = vld1q_dup_f32(a2++);
    const float32x4_t va3 = vld1q_dup_f32(a3++);
    const float32x4_t va4 = vld1q_dup_f32(a4++);
    const float32x4_t va5 = vld1q_dup_f32(a5++);
    const float32x4_t va6 = vld1q_dup_f32(a6++);
    const float32x4_t va7 = vld1q_dup_f32(a7++);
    XFEAT_LINEAR_INPUT(0, vw.val[0], vw.val[1]);
  }
#undef XFEAT_LINEAR_INPUT
  // Broadcast after the loop, which needs the registers.
  const float32x4_t vmin = vdupq_n_f32(out_min);
  const float32x4_t vmax = vdupq_n_f32(out_max);
  auto store = [&](int j, float32x4_t v0123, float32x4_t v4567) {
    store_row(t.c[j], neon::clamp_f32x4(v0123, vmin, vmax), neon::clamp_f32x4(v4567, vmin, vmax), t.cols);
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

}  // namespace

void f32_linear__neon_8x8(int rows, int in_dim, const float* in, int out_dim, const float* weights, const float* bias,
                          float* out, float out_min, float out_max) {
  assert(rows > 0 && in_dim > 0 && out_dim > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(out + static_cast<size_t>(rows) * out_dim <= in || in + static_cast<size_t>(rows) * in_dim <= out);

  const int blocks = (out_dim + kTileCols - 1) / kTileCols;
  Tile t;
  for (int ob = 0; ob < blocks; ++ob) {
    const float* panel = weights + static_cast<size_t>(ob) * in_dim * kTileCols;
    t.cols = std::min(kTileCols, out_dim - ob * kTileCols);
    for (int r0 = 0; r0 < rows; r0 += kTileRows) {
      const int valid = std::min(kTileRows, rows - r0);
      for (int j = 0; j < kTileRows; ++j) {
        const size_t r = static_cast<size_t>(r0 + std::min(j, valid - 1));
        t.a[j] = in + r * in_dim;
        t.c[j] = out + r * out_dim + static_cast<size_t>(ob) * kTileCols;
      }
      tile_8x8(t, in_dim, panel, bias + ob * kTileCols, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
